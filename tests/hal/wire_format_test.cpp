// The MXT packet and the R3 strings against docs/protocols/melfa.md: offsets checked byte by byte with a reader written
// here, round trips over many random packets, and the 255-byte limit.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "aramis/hal/melfa/mxt_packet.hpp"
#include "aramis/hal/melfa/r3_protocol.hpp"
#include "test_support.hpp"

namespace aramis::hal {
namespace {

// Little-endian reads from the offsets of docs/protocols/melfa.md, independent of mxt_packet.cpp.
std::uint32_t le(const mxt::Bytes& b, std::size_t off, int bytes) {
  std::uint32_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8U) | b[off + static_cast<std::size_t>(i)];
  return v;
}

mxt::Packet randomPacket(std::mt19937_64& g) {
  auto u16 = [&] { return static_cast<std::uint16_t>(g()); };
  mxt::Packet p;
  p.command = u16();
  p.send_type = u16();
  p.recv_type = u16();
  p.reserve = u16();
  for (auto& w : p.data) w = static_cast<std::uint32_t>(g());
  p.send_io_type = u16();
  p.recv_io_type = u16();
  p.bit_top = u16();
  p.bit_mask = u16();
  p.io_data = u16();
  p.tcount = u16();
  p.ccount = static_cast<std::uint32_t>(g());
  for (auto& m : p.monitor) {
    m.type = u16();
    for (auto& w : m.data) w = static_cast<std::uint32_t>(g());
  }
  return p;
}

TEST(MxtPacket, FieldsSitAtTheOffsetsOfHardwareMd) {
  std::mt19937_64 g(test::testSeed());
  for (int n = 0; n < 2000; ++n) {
    const mxt::Packet p = randomPacket(g);
    const mxt::Bytes b = mxt::encode(p);
    ASSERT_EQ(b.size(), 196U);
    EXPECT_EQ(le(b, 0, 2), p.command);
    EXPECT_EQ(le(b, 2, 2), p.send_type);
    EXPECT_EQ(le(b, 4, 2), p.recv_type);
    for (std::size_t w = 0; w < 10; ++w) EXPECT_EQ(le(b, 8 + 4 * w, 4), p.data[w]);
    EXPECT_EQ(le(b, 48, 2), p.send_io_type);
    EXPECT_EQ(le(b, 50, 2), p.recv_io_type);
    EXPECT_EQ(le(b, 52, 2), p.bit_top);
    EXPECT_EQ(le(b, 54, 2), p.bit_mask);
    EXPECT_EQ(le(b, 56, 2), p.io_data);
    EXPECT_EQ(le(b, 58, 2), p.tcount);
    EXPECT_EQ(le(b, 60, 4), p.ccount);
    const std::size_t blocks[3] = {64, 108, 152};
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(le(b, blocks[k], 2), p.monitor[k].type);
      EXPECT_EQ(le(b, blocks[k] + 2, 2), 0U);  // reserve
      for (std::size_t w = 0; w < 10; ++w) EXPECT_EQ(le(b, blocks[k] + 4 + 4 * w, 4), p.monitor[k].data[w]);
    }
    // The last block ends at the end of the packet.
    EXPECT_EQ(152U + 4U + 40U, b.size());
  }
}

TEST(MxtPacket, RoundTripsEveryField) {
  std::mt19937_64 g(test::testSeed() + 1);
  for (int n = 0; n < 5000; ++n) {
    const mxt::Packet p = randomPacket(g);
    const mxt::Bytes b = mxt::encode(p);
    const auto d = mxt::decode(b);
    ASSERT_TRUE(d.has_value());
    EXPECT_EQ(mxt::encode(*d), b);
    EXPECT_EQ(d->ccount, p.ccount);
    EXPECT_EQ(d->monitor[2].data, p.monitor[2].data);
  }
}

TEST(MxtPacket, JointsAreFloat32InTheUnion) {
  test::Random r(7);
  for (int n = 0; n < 1000; ++n) {
    mxt::JointValues j{};
    for (auto& v : j) v = static_cast<float>(r.uniform(-7, 7));
    mxt::Packet p;
    p.data = mxt::jointData(j);
    const mxt::Bytes b = mxt::encode(p);
    for (std::size_t i = 0; i < 8; ++i) {
      float f = 0;
      const std::uint32_t bits = le(b, 8 + 4 * i, 4);
      std::memcpy(&f, &bits, 4);
      EXPECT_EQ(f, j[i]);
    }
    EXPECT_EQ(mxt::jointsOf(mxt::decode(b)->data), j);
  }
}

TEST(MxtPacket, DecodeRejectsAnyOtherSize) {
  std::vector<std::uint8_t> buf(400, 0);
  for (std::size_t n : {0UL, 1UL, 195UL, 197UL, 400UL})
    EXPECT_FALSE(mxt::decode(std::span<const std::uint8_t>(buf.data(), n)).has_value()) << n;
  EXPECT_TRUE(mxt::decode(std::span<const std::uint8_t>(buf.data(), 196)).has_value());
}

TEST(R3Protocol, RequestsCarryRobotSlotAndCommand) {
  EXPECT_EQ(r3::formatRequest({1, 1, "CNTLON"}), "1;1;CNTLON");
  EXPECT_EQ(r3::formatRequest({2, 3, "RUNMXTJ;1"}), "2;3;RUNMXTJ;1");
  const auto r = r3::parseRequest("1;1;OVRD=50");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->robot, 1);
  EXPECT_EQ(r->slot, 1);
  EXPECT_EQ(r->command, "OVRD=50");
  EXPECT_EQ(r3::argumentsOf(r->command, "OVRD=").value(), "50");
  EXPECT_FALSE(r3::argumentsOf(r->command, "RUN").has_value());
  for (const char* bad : {"", "1;1;", "CNTLON", "x;1;CNTLON", "1;CNTLON", "1;1;A\nB"})
    EXPECT_FALSE(r3::parseRequest(bad).has_value()) << bad;
}

TEST(R3Protocol, TheLimitIs255Bytes) {
  const std::string prefix = "1;1;";
  EXPECT_EQ(r3::formatRequest({1, 1, "EMDAT" + std::string(255 - prefix.size() - 5, 'x')}).size(), 255U);
  EXPECT_THROW(r3::formatRequest({1, 1, "EMDAT" + std::string(255 - prefix.size() - 4, 'x')}), std::invalid_argument);
  EXPECT_FALSE(r3::parseRequest("1;1;" + std::string(252, 'x')).has_value());
  EXPECT_EQ(r3::formatReply({r3::ReplyKind::Ok, std::string(400, 'a')}).size(), 255U);
}

TEST(R3Protocol, RepliesOkErrorActiveAndError) {
  auto a = r3::parseReply("QoKJ1;0.0");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, r3::ReplyKind::Ok);
  EXPECT_EQ(a->answer, "J1;0.0");
  a = r3::parseReply("Qok");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, r3::ReplyKind::OkErrorActive);
  EXPECT_TRUE(a->ok());
  a = r3::parseReply("QeR7010");
  ASSERT_TRUE(a);
  EXPECT_FALSE(a->ok());
  EXPECT_EQ(a->answer, "7010");
  for (const char* bad : {"", "Qo", "QOK1", "qok", "OK"}) EXPECT_FALSE(r3::parseReply(bad).has_value()) << bad;
  std::mt19937_64 g(test::testSeed());
  for (int n = 0; n < 1000; ++n) {
    std::string s(static_cast<std::size_t>(g() % 100), ' ');
    for (char& c : s) c = static_cast<char>(0x20 + g() % 95);
    const r3::Reply r{static_cast<r3::ReplyKind>(g() % 3), s};
    const auto back = r3::parseReply(r3::formatReply(r));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->kind, r.kind);
    EXPECT_EQ(back->answer, r.answer);
  }
}

}  // namespace
}  // namespace aramis::hal
