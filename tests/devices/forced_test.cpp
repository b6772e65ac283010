// aramis-forced end to end (docs/protocols/force.md): aramis-simamp (or a test-side source) ->
// Unix SOCK_SEQPACKET -> aramis-forced -> UDP -> a receiver in this file that parses
// the datagram with its own reader written from the spec. Faults: stall, flood,
// malformed frames, a source that goes away; the UdpForceSensor on the receiving side.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <linux/can.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <thread>

#include "aramis/hal/udp_force_sensor.hpp"
#include "device_test_support.hpp"

namespace aramis::test {
namespace {

using std::chrono::milliseconds;

struct Received {
  std::uint32_t seq;
  double t;
  std::uint16_t instrument;
  float f[3];
};

// Parses a datagram of docs/protocols/force.md with one entry; false on anything else.
bool parseOne(const std::uint8_t* b, std::size_t n, Received& r) {
  auto u = [&](std::size_t at, int bytes) {
    std::uint64_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8U) | b[at + static_cast<std::size_t>(i)];
    return v;
  };
  if (n != 18 + 14 || u(0, 4) != 0x46465241U || u(16, 2) != 1) return false;
  r.seq = static_cast<std::uint32_t>(u(4, 4));
  const std::uint64_t tb = u(8, 8);
  std::memcpy(&r.t, &tb, 8);
  r.instrument = static_cast<std::uint16_t>(u(18, 2));
  for (std::size_t c = 0; c < 3; ++c) {
    const auto bits = static_cast<std::uint32_t>(u(20 + 4 * c, 4));
    std::memcpy(&r.f[c], &bits, 4);
  }
  return true;
}

class UdpReceiver {
 public:
  UdpReceiver() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    timeval tv{0, 200000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  }
  ~UdpReceiver() { ::close(fd_); }
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;
  std::string dest() const { return "127.0.0.1:" + std::to_string(port_); }

  // Receives for `duration`; counts malformed datagrams.
  std::vector<Received> collect(milliseconds duration) {
    std::vector<Received> out;
    const auto end = std::chrono::steady_clock::now() + duration;
    std::uint8_t b[256];
    while (std::chrono::steady_clock::now() < end) {
      socklen_t len = sizeof from_;
      const ssize_t n = ::recvfrom(fd_, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&from_), &len);
      if (n < 0) continue;
      Received r{};
      if (parseOne(b, static_cast<std::size_t>(n), r))
        out.push_back(r);
      else
        ++malformed;
    }
    return out;
  }
  // The reset-offsets control datagram of docs/protocols/force.md, to the last sender.
  void sendReset() {
    const std::uint8_t packet[8] = {0x52, 0x41, 0x46, 0x43, 1, 0, 0, 0};
    ::sendto(fd_, packet, sizeof packet, 0, reinterpret_cast<sockaddr*>(&from_), sizeof from_);
  }
  int malformed = 0;

 private:
  int fd_ = -1;
  std::uint16_t port_ = 0;
  sockaddr_in from_{};
};

class ForcedTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = makeTempDir("forced");
    sock_ = (dir_ / "amp.sock").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<ChildProcess> startAmp(std::vector<std::string> extra, const std::string& name = "simamp") {
    std::vector<std::string> argv{ARAMIS_SIMAMP, "--seqpacket", sock_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    auto p = std::make_unique<ChildProcess>(argv, dir_, name);
    EXPECT_TRUE(eventually([&] { return p->out().find("seqpacket") != std::string::npos; }, milliseconds(5000)))
        << p->err();
    return p;
  }
  std::unique_ptr<ChildProcess> startForced(const UdpReceiver& rx, std::vector<std::string> extra = {}) {
    std::vector<std::string> argv{ARAMIS_FORCED, "--can", "seqpacket:" + sock_, "--udp", rx.dest()};
    argv.insert(argv.end(), extra.begin(), extra.end());
    return std::make_unique<ChildProcess>(argv, dir_, "forced");
  }
  // The value of "key" in aramis-forced's summary JSON.
  static long summary(const std::string& out, const std::string& key) {
    const auto at = out.find("\"" + key + "\":");
    return at == std::string::npos ? -1 : std::stol(out.substr(at + key.size() + 3));
  }

  std::filesystem::path dir_;
  std::string sock_;
};

constexpr double kQuantum = 10.0 / 32768.0;  // one raw step at the default full scale

TEST_F(ForcedTest, ForwardsCalibratedForcesOnePerFrameInSequence) {
  UdpReceiver rx;
  auto amp = startAmp({"--profile", "constant:1.5,-2,0.25", "--rate", "200"});
  auto forced = startForced(rx);
  const auto got = rx.collect(milliseconds(700));
  ASSERT_GT(got.size(), 30U) << forced->err();
  int per_instrument[4] = {};
  for (std::size_t i = 0; i < got.size(); ++i) {
    const Received& r = got[i];
    ASSERT_GE(r.instrument, 1);
    ASSERT_LE(r.instrument, 3);
    ++per_instrument[r.instrument];
    EXPECT_NEAR(r.f[0], 1.5, kQuantum);
    EXPECT_NEAR(r.f[1], -2.0, kQuantum);
    EXPECT_NEAR(r.f[2], 0.25, kQuantum);
    if (i > 0) {
      EXPECT_EQ(r.seq, got[i - 1].seq + 1) << "one datagram per frame, none lost on loopback";
      EXPECT_GE(r.t, got[i - 1].t) << "sender clock";
    }
  }
  for (int k = 1; k <= 3; ++k) EXPECT_GT(per_instrument[k], 5) << "instrument " << k;
  EXPECT_EQ(rx.malformed, 0);
  EXPECT_EQ(forced->stop(), 0);
  EXPECT_EQ(summary(forced->out(), "forwarded"), summary(forced->out(), "records"));
}

TEST_F(ForcedTest, OffsetResetBySignalAndByControlDatagram) {
  UdpReceiver rx;
  auto amp = startAmp({"--profile", "step:0.6,3,-4,5", "--rate", "200"});
  auto forced = startForced(rx);
  auto before = rx.collect(milliseconds(300));
  ASSERT_FALSE(before.empty()) << forced->err();
  for (const auto& r : before) EXPECT_NEAR(r.f[0], 0.0, kQuantum);
  // Reset while the profile is 0: nothing changes; then the step to (3, -4, 5) at 0.6 s.
  forced->signal(SIGUSR1);
  rx.collect(milliseconds(700));
  auto after_step = rx.collect(milliseconds(200));
  ASSERT_FALSE(after_step.empty());
  EXPECT_NEAR(after_step.back().f[0], 3.0, kQuantum);
  EXPECT_NEAR(after_step.back().f[1], -4.0, kQuantum);
  // The pedal: the current readings become the zero.
  rx.sendReset();
  rx.collect(milliseconds(200));
  auto zeroed = rx.collect(milliseconds(200));
  ASSERT_FALSE(zeroed.empty());
  for (const auto& r : zeroed) {
    EXPECT_NEAR(r.f[0], 0.0, kQuantum);
    EXPECT_NEAR(r.f[1], 0.0, kQuantum);
    EXPECT_NEAR(r.f[2], 0.0, kQuantum);
  }
  forced->signal(SIGUSR1);
  EXPECT_EQ(forced->stop(), 0);
  EXPECT_EQ(summary(forced->out(), "offset_resets"), 3);
  EXPECT_NE(forced->err().find("offset reset (control datagram)"), std::string::npos) << forced->err();
  EXPECT_NE(forced->err().find("offset reset (signal)"), std::string::npos) << forced->err();
}

TEST_F(ForcedTest, StallIsReportedAndForwardingResumes) {
  UdpReceiver rx;
  auto amp = startAmp({"--rate", "200", "--stall-after", "0.3", "--stall-for", "0.6"});
  auto forced = startForced(rx, {"--stall-ms", "100"});
  const auto got = rx.collect(milliseconds(1500));
  ASSERT_FALSE(got.empty());
  EXPECT_TRUE(forced->running()) << "keeps running through the stall";
  EXPECT_TRUE(eventually([&] { return forced->err().find("resumed") != std::string::npos; }, milliseconds(2000)))
      << forced->err();
  EXPECT_NE(forced->err().find("stall: no measurement frame"), std::string::npos) << forced->err();
  // A gap of at least the scripted stall in the sender clock, then frames again.
  double largest_gap = 0.0;
  for (std::size_t i = 1; i < got.size(); ++i) largest_gap = std::max(largest_gap, got[i].t - got[i - 1].t);
  EXPECT_GT(largest_gap, 0.4);
  EXPECT_GT(got.back().t - got.front().t, 0.9);
  EXPECT_EQ(forced->stop(), 0);
  EXPECT_GE(summary(forced->out(), "stalls"), 1);
}

TEST_F(ForcedTest, MalformedFramesAreIgnoredAndCounted) {
  UdpReceiver rx;
  auto amp = startAmp({"--rate", "300", "--bad-every", "7"});
  auto forced = startForced(rx);
  const auto got = rx.collect(milliseconds(600));
  ASSERT_GT(got.size(), 20U);
  EXPECT_EQ(rx.malformed, 0) << "only well-formed datagrams go out";
  for (const auto& r : got) EXPECT_TRUE(std::isfinite(r.f[0]) && std::abs(r.f[0]) <= 10.0f);
  EXPECT_EQ(forced->stop(), 0);
  const std::string out = forced->out();
  EXPECT_GT(summary(out, "malformed"), 0) << out;
  EXPECT_GT(summary(out, "unknown_id"), 0) << out;
  EXPECT_GT(summary(out, "wrong_length"), 0) << out;
  EXPECT_EQ(summary(out, "records"), summary(out, "forwarded") + summary(out, "malformed") +
                                         summary(out, "unknown_id") + summary(out, "wrong_length"))
      << out;
}

// A test-side source that writes frames as fast as the socket takes them.
TEST_F(ForcedTest, FloodIsBoundedAndCounted) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  std::strncpy(addr.sun_path, sock_.c_str(), sizeof addr.sun_path - 1);
  const int listener = ::socket(AF_UNIX, SOCK_SEQPACKET, 0);
  ASSERT_EQ(::bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  UdpReceiver rx;
  auto forced = startForced(rx, {"--rate", "100"});
  const int client = ::accept(listener, nullptr, nullptr);
  ASSERT_GE(client, 0);
  can_frame f{};
  f.can_id = 0x610;
  f.len = 8;
  std::memset(f.data, 0x80, 8);
  long written = 0;
  const auto end = std::chrono::steady_clock::now() + milliseconds(800);
  while (std::chrono::steady_clock::now() < end)
    if (::send(client, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL) == sizeof f) ++written;
  ASSERT_GT(written, 2000) << "a flood";
  rx.collect(milliseconds(300));
  EXPECT_TRUE(forced->running());
  EXPECT_EQ(forced->stop(), 0);
  const std::string out = forced->out();
  const long forwarded = summary(out, "forwarded");
  const long dropped = summary(out, "dropped_flood");
  EXPECT_GT(dropped, 0) << out;
  EXPECT_LT(forwarded, written / 2) << out;  // bounded by the frame budget, not by the flood
  EXPECT_EQ(forwarded + dropped, summary(out, "records")) << out;
  EXPECT_NE(forced->err().find("flood:"), std::string::npos) << forced->err();
  ::close(client);
  ::close(listener);
}

TEST_F(ForcedTest, SourceThatGoesAwayIsReconnected) {
  UdpReceiver rx;
  auto amp = startAmp({"--rate", "200", "--seconds", "0.4"}, "simamp1");
  auto forced = startForced(rx);
  ASSERT_FALSE(rx.collect(milliseconds(300)).empty());
  EXPECT_EQ(amp->wait(milliseconds(3000)), 0);
  EXPECT_TRUE(
      eventually([&] { return forced->err().find("closed; reconnecting") != std::string::npos; }, milliseconds(2000)))
      << forced->err();
  auto amp2 = startAmp({"--rate", "200"}, "simamp2");
  EXPECT_TRUE(eventually([&] { return forced->err().find("reconnected") != std::string::npos; }, milliseconds(3000)))
      << forced->err();
  EXPECT_FALSE(rx.collect(milliseconds(300)).empty());
  EXPECT_EQ(forced->stop(), 0);
}

TEST_F(ForcedTest, BadArgumentsAndAbsentSources) {
  UdpReceiver rx;
  ChildProcess no_udp({ARAMIS_FORCED, "--can", "seqpacket:" + sock_}, dir_, "a");
  EXPECT_EQ(no_udp.wait(milliseconds(3000)), 2);
  ChildProcess bad_kind({ARAMIS_FORCED, "--can", "serial:/dev/ttyS0", "--udp", rx.dest()}, dir_, "b");
  EXPECT_EQ(bad_kind.wait(milliseconds(3000)), 2);
  EXPECT_NE(bad_kind.err().find("unknown kind 'serial'"), std::string::npos) << bad_kind.err();
  ChildProcess absent({ARAMIS_FORCED, "--can", "seqpacket:" + sock_, "--udp", rx.dest()}, dir_, "c");
  EXPECT_EQ(absent.wait(milliseconds(3000)), 5);
  EXPECT_NE(absent.err().find(sock_), std::string::npos) << absent.err();
  ChildProcess no_iface({ARAMIS_FORCED, "--can", "socketcan:nosuchcan0", "--udp", rx.dest()}, dir_, "d");
  EXPECT_EQ(no_iface.wait(milliseconds(3000)), 5);
  EXPECT_NE(no_iface.err().find("nosuchcan0"), std::string::npos) << no_iface.err();
}

TEST_F(ForcedTest, VirtualCanBus) {
  if (std::system("ip link add aramisvcan0 type vcan >/dev/null 2>&1 && ip link set up aramisvcan0") != 0)
    GTEST_SKIP() << "no vcan here ('ip link add ... type vcan' failed: needs the vcan module and CAP_NET_ADMIN); "
                    "the seqpacket source covers the same path";
  UdpReceiver rx;
  ChildProcess forced({ARAMIS_FORCED, "--can", "socketcan:aramisvcan0", "--udp", rx.dest()}, dir_, "forced");
  std::this_thread::sleep_for(milliseconds(200));
  EXPECT_EQ(std::system("cansend aramisvcan0 610#9000700080008000"), 0);
  const auto got = rx.collect(milliseconds(500));
  ASSERT_EQ(got.size(), 1U);
  EXPECT_NEAR(got[0].f[0], (0x9000 - 32768) / 32768.0 * 10, 1e-5);
  forced.stop();
  EXPECT_EQ(std::system("ip link delete aramisvcan0"), 0);
}

TEST_F(ForcedTest, UdpForceSensorPublishesLatestReadingsAndResetsRemotely) {
  hal::UdpForceSensor sensor({"127.0.0.1", 0, 0.05});
  sensor.start();
  auto amp = startAmp({"--profile", "constant:2,0,-1", "--rate", "300"});
  ChildProcess forced(
      {ARAMIS_FORCED, "--can", "seqpacket:" + sock_, "--udp", "127.0.0.1:" + std::to_string(sensor.port())}, dir_,
      "forced");
  std::atomic<bool> done{false};
  std::atomic<int> readings{0};
  std::thread reader([&] {  // a PHANToM thread reading concurrently with the receiver thread
    while (!done.load()) {
      if (auto r = sensor.latest(2)) {
        if (std::abs(r->force_N.x() - 2.0) < 1e-3 || std::abs(r->force_N.x()) < 1e-3) readings.fetch_add(1);
      }
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  });
  ASSERT_TRUE(eventually([&] { return sensor.latest(1) && sensor.latest(3); }, milliseconds(3000))) << forced.err();
  EXPECT_NEAR(sensor.latest(1)->force_N.x(), 2.0, kQuantum);
  EXPECT_NEAR(sensor.latest(3)->force_N.z(), -1.0, kQuantum);
  EXPECT_FALSE(sensor.latest(4).has_value()) << "no amplifier for instrument 4";
  sensor.resetOffsets();
  EXPECT_TRUE(eventually(
      [&] {
        auto r = sensor.latest(1);
        return r && std::abs(r->force_N.x()) < kQuantum;
      },
      milliseconds(3000)));
  done.store(true);
  reader.join();
  EXPECT_GT(readings.load(), 0);
  amp->stop();
  EXPECT_TRUE(eventually([&] { return !sensor.latest(1).has_value(); }, milliseconds(2000))) << "stale after 50 ms";
  forced.stop();
  sensor.stop();
  EXPECT_GT(sensor.counts().datagrams, 2U);
  EXPECT_EQ(sensor.counts().malformed, 0U);
}

TEST(UdpForceSensor, CountsGapsReorderingAndForeignPackets) {
  hal::UdpForceSensor sensor({"127.0.0.1", 0, 1.0});
  const int tx = ::socket(AF_INET, SOCK_DGRAM, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(sensor.port());
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  auto send = [&](std::uint32_t seq, std::uint16_t instrument, float fx) {
    std::uint8_t b[32] = {0x41, 0x52, 0x46, 0x46};  // magic 0x46465241, little-endian
    for (int i = 0; i < 4; ++i) b[4 + i] = static_cast<std::uint8_t>(seq >> (8 * i));
    const double t = seq * 0.001;
    std::memcpy(b + 8, &t, 8);
    b[16] = 1;
    b[18] = static_cast<std::uint8_t>(instrument);
    std::memcpy(b + 20, &fx, 4);
    ::sendto(tx, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  };
  for (std::uint32_t seq : {0U, 1U, 2U, 6U, 4U, 6U, 7U}) send(seq, 1, static_cast<float>(seq));
  const std::uint8_t junk[7] = {1, 2, 3, 4, 5, 6, 7};
  ::sendto(tx, junk, sizeof junk, 0, reinterpret_cast<sockaddr*>(&to), sizeof to);
  send(8, 9, 1.0f);  // instrument out of range
  ASSERT_TRUE(eventually(
      [&] {
        sensor.receiveAvailable();
        const auto c = sensor.counts();
        return c.datagrams + c.malformed + c.stale >= 9;
      },
      milliseconds(2000)));
  const auto c = sensor.counts();
  EXPECT_EQ(c.datagrams, 5U);  // 0, 1, 2, 6, 7
  EXPECT_EQ(c.missing, 3U);    // 3, 4, 5 skipped at 6
  EXPECT_EQ(c.stale, 2U);      // the late 4 and the duplicate 6
  EXPECT_EQ(c.malformed, 2U);
  ASSERT_TRUE(sensor.latest(1).has_value());
  EXPECT_EQ(sensor.latest(1)->seq, 7U);
  EXPECT_FLOAT_EQ(static_cast<float>(sensor.latest(1)->force_N.x()), 7.0f);
  ::close(tx);
}

}  // namespace
}  // namespace aramis::test
