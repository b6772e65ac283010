// Amplifier frame decoding and the forwarded datagram (docs/protocols/force.md), checked against
// values computed here from the text of docs/protocols/force.md, not from the encoder under test.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "aramis/hal/force_amplifier.hpp"
#include "aramis/hal/force_datagram.hpp"
#include "aramis/model/config_error.hpp"
#include "device_test_support.hpp"
#include "test_support.hpp"

namespace aramis::hal {
namespace {

// A measurement frame built byte by byte as docs/protocols/force.md states it: 4 x uint16, high byte first.
can_frame handBuilt(std::uint32_t id, std::uint16_t x, std::uint16_t y, std::uint16_t z, std::uint16_t spare,
                    std::uint8_t dlc = 8) {
  can_frame f{};
  f.can_id = id;
  f.len = dlc;
  const std::uint16_t v[4] = {x, y, z, spare};
  for (int c = 0; c < 4; ++c) {
    f.data[2 * c] = static_cast<std::uint8_t>(v[c] / 256);
    f.data[2 * c + 1] = static_cast<std::uint8_t>(v[c] % 256);
  }
  return f;
}

// value = (raw - 32768) / 32768 of full scale.
double specValue(int raw, double full_scale) { return (raw - 32768) / 32768.0 * full_scale; }

TEST(ForceDecoder, DefaultIdsAndScaleMatchTheSpecOverRandomFrames) {
  AmplifierDecoder decoder(AmplifierConfig::defaults());
  test::Random rng(51);
  for (int i = 0; i < test::kPropertyCases; ++i) {
    const int k = 1 + static_cast<int>(rng.uniform(0, 3));
    int raw[4];
    for (int& r : raw) r = static_cast<int>(rng.uniform(0, 65536));
    const auto id = static_cast<std::uint32_t>(0x600 + 0x10 * k);
    ForceMeasurement m;
    ASSERT_EQ(decoder.decode(handBuilt(id, static_cast<std::uint16_t>(raw[0]), static_cast<std::uint16_t>(raw[1]),
                                       static_cast<std::uint16_t>(raw[2]), static_cast<std::uint16_t>(raw[3])),
                             m),
              FrameVerdict::Measurement);
    EXPECT_EQ(m.instrument, k);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(m.force_n[c], specValue(raw[c], 10.0)) << "channel " << c;
  }
  EXPECT_EQ(decoder.counts().measurements, static_cast<std::uint64_t>(test::kPropertyCases));
}

TEST(ForceDecoder, ExtremesOfTheRawRange) {
  AmplifierDecoder decoder(AmplifierConfig::defaults());
  ForceMeasurement m;
  ASSERT_EQ(decoder.decode(handBuilt(0x610, 0, 32768, 65535, 0), m), FrameVerdict::Measurement);
  EXPECT_DOUBLE_EQ(m.force_n[0], -10.0);
  EXPECT_DOUBLE_EQ(m.force_n[1], 0.0);
  EXPECT_DOUBLE_EQ(m.force_n[2], 10.0 * 32767.0 / 32768.0);
}

TEST(ForceDecoder, MalformedFramesAreClassifiedAndCounted) {
  AmplifierDecoder decoder(AmplifierConfig::defaults());
  ForceMeasurement m;
  EXPECT_EQ(decoder.decode(handBuilt(0x610, 1, 2, 3, 4, 6), m), FrameVerdict::WrongLength);
  EXPECT_EQ(decoder.decode(handBuilt(0x610, 1, 2, 3, 4, 0), m), FrameVerdict::WrongLength);
  EXPECT_EQ(decoder.decode(handBuilt(0x640, 1, 2, 3, 4), m), FrameVerdict::UnknownId);
  EXPECT_EQ(decoder.decode(handBuilt(0x611, 1, 2, 3, 4), m), FrameVerdict::UnknownId);  // GSV-4 response ID
  EXPECT_EQ(decoder.decode(handBuilt(0x610 | CAN_RTR_FLAG, 1, 2, 3, 4), m), FrameVerdict::NotData);
  EXPECT_EQ(decoder.decode(handBuilt(0x610 | CAN_EFF_FLAG, 1, 2, 3, 4), m), FrameVerdict::NotData);
  EXPECT_EQ(decoder.decode(handBuilt(CAN_ERR_FLAG | 0x4, 1, 2, 3, 4), m), FrameVerdict::NotData);
  EXPECT_EQ(decoder.counts().wrong_length, 2U);
  EXPECT_EQ(decoder.counts().unknown_id, 2U);
  EXPECT_EQ(decoder.counts().not_data, 3U);
  EXPECT_EQ(decoder.counts().measurements, 0U);
}

TEST(ForceDecoder, OffsetResetZeroesTheCurrentReadingsOnly) {
  AmplifierDecoder decoder(AmplifierConfig::defaults());
  ForceMeasurement m;
  ASSERT_EQ(decoder.decode(handBuilt(0x610, 40000, 30000, 32768, 0), m), FrameVerdict::Measurement);
  EXPECT_EQ(decoder.resetOffsets(), 1);  // instruments 2 and 3 sent nothing yet
  ASSERT_EQ(decoder.decode(handBuilt(0x610, 40000, 30000, 32768, 0), m), FrameVerdict::Measurement);
  for (double f : m.force_n) EXPECT_NEAR(f, 0.0, 1e-12);
  ASSERT_EQ(decoder.decode(handBuilt(0x610, 41000, 30000, 33768, 0), m), FrameVerdict::Measurement);
  EXPECT_NEAR(m.force_n[0], specValue(41000, 10) - specValue(40000, 10), 1e-12);
  EXPECT_NEAR(m.force_n[2], specValue(33768, 10), 1e-12);
  ASSERT_EQ(decoder.decode(handBuilt(0x620, 40000, 30000, 32768, 0), m), FrameVerdict::Measurement);
  EXPECT_DOUBLE_EQ(m.force_n[0], specValue(40000, 10));  // instrument 2 keeps offset 0
}

TEST(ForceDecoder, ConfiguredIdsFullScalesAndOffsets) {
  const auto dir = test::makeTempDir("amp");
  const auto file = dir / "amplifiers.json";
  std::ofstream(file) << R"({"schema": "aramis.amplifiers/1", "instruments": [
      {"instrument": 1, "can_id": "0x123", "full_scale_n": [5, 20, 2.5], "offset_n": [0.5, -1, 0]},
      {"instrument": 3, "can_id": 801, "full_scale_n": 50}]})";
  AmplifierDecoder decoder(AmplifierConfig::load(file));
  ForceMeasurement m;
  ASSERT_EQ(decoder.decode(handBuilt(0x123, 49152, 16384, 0, 0), m), FrameVerdict::Measurement);
  EXPECT_EQ(m.instrument, 1);
  EXPECT_DOUBLE_EQ(m.force_n[0], 2.5 - 0.5);
  EXPECT_DOUBLE_EQ(m.force_n[1], -10.0 + 1.0);
  EXPECT_DOUBLE_EQ(m.force_n[2], -2.5);
  ASSERT_EQ(decoder.decode(handBuilt(801, 65535, 32768, 32768, 0), m), FrameVerdict::Measurement);
  EXPECT_EQ(m.instrument, 3);
  EXPECT_DOUBLE_EQ(m.force_n[0], specValue(65535, 50));
  EXPECT_EQ(decoder.decode(handBuilt(0x610, 0, 0, 0, 0), m), FrameVerdict::UnknownId);  // default ID not configured
  std::filesystem::remove_all(dir);
}

TEST(ForceDecoder, BadAmplifierFilesNameTheKey) {
  const auto dir = test::makeTempDir("amp");
  const auto expectError = [&](const std::string& json, const std::string& needle) {
    const auto file = dir / "bad.json";
    std::ofstream(file) << json;
    try {
      AmplifierConfig::load(file);
      ADD_FAILURE() << "accepted " << json;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    }
  };
  expectError(R"({"schema": "aramis.amplifiers/1", "instruments": [{"instrument": 1, "can_id": "0x800"}]})", "can_id");
  expectError(R"({"schema": "aramis.amplifiers/1", "instruments": [{"instrument": 1, "can_id": 16},
              {"instrument": 2, "can_id": 16}]})",
              "twice");
  expectError(R"({"schema": "aramis.amplifiers/1", "instruments": [{"instrument": 9}]})", "instrument");
  expectError(R"({"schema": "aramis.amplifiers/1", "instruments": [{"instrument": 1, "full_scale_n": 0}]})",
              "full_scale_n");
  expectError(R"({"schema": "aramis.robot/1", "instruments": []})", "schema");
  std::filesystem::remove_all(dir);
}

// Independent little-endian reader of the datagram of docs/protocols/force.md.
struct SpecDatagram {
  std::uint32_t magic = 0, seq = 0;
  double t = 0;
  std::uint16_t count = 0;
  struct Entry {
    std::uint16_t instrument;
    float f[3];
  };
  std::vector<Entry> entries;
};

std::uint64_t le(const std::vector<std::uint8_t>& b, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8U) | b.at(at + static_cast<std::size_t>(i));
  return v;
}

SpecDatagram parseSpec(const std::vector<std::uint8_t>& b) {
  SpecDatagram d;
  d.magic = static_cast<std::uint32_t>(le(b, 0, 4));
  d.seq = static_cast<std::uint32_t>(le(b, 4, 4));
  const std::uint64_t tbits = le(b, 8, 8);
  std::memcpy(&d.t, &tbits, 8);
  d.count = static_cast<std::uint16_t>(le(b, 16, 2));
  for (std::size_t i = 0; i < d.count; ++i) {
    const std::size_t o = 18 + 14 * i;
    SpecDatagram::Entry e{static_cast<std::uint16_t>(le(b, o, 2)), {}};
    for (std::size_t c = 0; c < 3; ++c) {
      const auto bits = static_cast<std::uint32_t>(le(b, o + 2 + 4 * c, 4));
      std::memcpy(&e.f[c], &bits, 4);
    }
    d.entries.push_back(e);
  }
  return d;
}

TEST(ForceDatagram, EncodingMatchesAnIndependentReaderAndRoundTrips) {
  test::Random rng(52);
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 1000; ++i) {
    std::vector<ForceDatagramEntry> entries(static_cast<std::size_t>(rng.uniform(0, 4)));
    for (auto& e : entries)
      e = {static_cast<std::uint16_t>(rng.uniform(1, 4)), static_cast<float>(rng.uniform(-10, 10)),
           static_cast<float>(rng.uniform(-10, 10)), static_cast<float>(rng.uniform(-10, 10))};
    const auto seq = static_cast<std::uint32_t>(rng.uniform(0, 4e9));
    const double t = rng.uniform(0, 1e6);
    encodeForceDatagram(seq, t, entries, bytes);
    ASSERT_EQ(bytes.size(), 18 + 14 * entries.size());
    const SpecDatagram d = parseSpec(bytes);
    EXPECT_EQ(d.magic, 0x46465241U);
    EXPECT_EQ(d.seq, seq);
    EXPECT_EQ(d.t, t);
    ASSERT_EQ(d.count, entries.size());
    for (std::size_t k = 0; k < entries.size(); ++k) {
      EXPECT_EQ(d.entries[k].instrument, entries[k].instrument);
      EXPECT_EQ(d.entries[k].f[0], entries[k].fx);
      EXPECT_EQ(d.entries[k].f[2], entries[k].fz);
    }
    const auto back = decodeForceDatagram(bytes);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->seq, seq);
    EXPECT_EQ(back->entries.size(), entries.size());
  }
}

TEST(ForceDatagram, TruncatedForeignOrPaddedPacketsAreRejected) {
  std::vector<std::uint8_t> bytes;
  const ForceDatagramEntry e{1, 1.f, 2.f, 3.f};
  encodeForceDatagram(7, 1.0, std::span<const ForceDatagramEntry>(&e, 1), bytes);
  auto truncated = bytes;
  truncated.pop_back();
  EXPECT_FALSE(decodeForceDatagram(truncated));
  auto padded = bytes;
  padded.push_back(0);
  EXPECT_FALSE(decodeForceDatagram(padded));
  auto foreign = bytes;
  foreign[0] ^= 0xFFU;
  EXPECT_FALSE(decodeForceDatagram(foreign));
  EXPECT_FALSE(decodeForceDatagram(std::vector<std::uint8_t>(5, 0)));
  EXPECT_EQ(decodeForceControl(encodeForceControl(kForceControlResetOffsets)), kForceControlResetOffsets);
  EXPECT_FALSE(decodeForceControl(bytes));
}

}  // namespace
}  // namespace aramis::hal
