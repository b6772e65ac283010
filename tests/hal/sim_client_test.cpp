// aramis-simrobot against a small client written here from docs/protocols/melfa.md alone: its own byte-level MXT packet
// builder (little-endian writes at the stated offsets) and raw R3 strings. Nothing of src/hal is used.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCycleS = 0.00711;
// docs/protocols/melfa.md: J1 speed limit 250 deg/s; home (the robot file's) is 0, 0, 90, 0, 90, 0 deg.
const double kHome[6] = {0, 0, 90 * kDeg, 0, 90 * kDeg, 0};

struct Wire {
  unsigned char b[196] = {};
  void u16(std::size_t off, unsigned v) {
    b[off] = static_cast<unsigned char>(v & 0xFF);
    b[off + 1] = static_cast<unsigned char>((v >> 8) & 0xFF);
  }
  void u32(std::size_t off, std::uint32_t v) {
    for (int i = 0; i < 4; ++i)
      b[off + static_cast<std::size_t>(i)] = static_cast<unsigned char>((v >> (8 * i)) & 0xFF);
  }
  void f32(std::size_t off, float f) {
    std::uint32_t v = 0;
    std::memcpy(&v, &f, 4);
    u32(off, v);
  }
  unsigned g16(std::size_t off) const { return b[off] | (b[off + 1] << 8); }
  std::uint32_t g32(std::size_t off) const {
    return static_cast<std::uint32_t>(b[off]) | (static_cast<std::uint32_t>(b[off + 1]) << 8) |
           (static_cast<std::uint32_t>(b[off + 2]) << 16) | (static_cast<std::uint32_t>(b[off + 3]) << 24);
  }
  float gf(std::size_t off) const {
    const std::uint32_t v = g32(off);
    float f = 0;
    std::memcpy(&f, &v, 4);
    return f;
  }
};

// command 0 NULL / 1 MOVE / 255 END; SendType 2 JOINT; RecvType 2; monitor 1 joint command (2), monitor 2 encoder (8).
Wire packet(unsigned command, std::uint32_t ccount, const double* q) {
  Wire w;
  w.u16(0, command);
  w.u16(2, q ? 2 : 0);
  w.u16(4, 2);
  if (q)
    for (int i = 0; i < 6; ++i) w.f32(8 + 4 * static_cast<std::size_t>(i), static_cast<float>(q[i]));
  w.u32(60, ccount);
  w.u16(64, 2);
  w.u16(108, 8);
  return w;
}

class RawUdp {
 public:
  explicit RawUdp(std::uint16_t port) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    to_.sin_family = AF_INET;
    to_.sin_port = htons(port);
    to_.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  }
  ~RawUdp() { ::close(fd_); }
  RawUdp(const RawUdp&) = delete;
  RawUdp& operator=(const RawUdp&) = delete;
  void send(const Wire& w) {
    ::sendto(fd_, w.b, sizeof w.b, 0, reinterpret_cast<sockaddr*>(&to_), sizeof to_);
  }  // NOLINT
  // The next datagram within `ms`, or false.
  bool receive(Wire& w, int ms, long* size = nullptr) {
    if (!hal::waitReadable(fd_, std::chrono::milliseconds(ms))) return false;
    unsigned char buf[512];
    const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
    if (size) *size = static_cast<long>(n);
    if (n != 196) return false;
    std::memcpy(w.b, buf, 196);
    return true;
  }

 private:
  int fd_ = -1;
  sockaddr_in to_{};
};

bool startProgram(RawR3& r3) {
  // The start sequence of docs/protocols/melfa.md with the program upload.
  for (const char* c : {"OPEN=TEST", "NEW", "LOAD=MXTT", "ECLR"}) EXPECT_EQ(r3.ask(c).substr(0, 3), "QoK") << c;
  EXPECT_EQ(r3.ask("EMDAT1 OPEN \"ENET:2\" AS #1\x0b"
                   "2 MXT 1,1,0\x0b"
                   "3 HLT"),
            "QoK");
  EXPECT_EQ(r3.ask("SAVE"), "QoK");
  for (const char* c : {"CNTLON", "SRVON", "CNTLOFF"}) EXPECT_EQ(r3.ask(c), "QoK") << c;
  bool on = false;
  for (int i = 0; i < 200 && !on; ++i) {
    on = (r3.runStatus() & 0x20) != 0;
    if (!on) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  EXPECT_TRUE(on) << "servo on bit 0x20 never set";
  for (const char* c : {"CNTLON", "SLOTINIT", "RUNMXTT;1", "CNTLOFF"}) EXPECT_EQ(r3.ask(c), "QoK") << c;
  return on;
}

TEST(SimRobotClient, StartSequenceStreamingAndEnd) {
  Sim sim;
  RawR3 r3(sim.tcp());
  ASSERT_TRUE(r3.connected());
  EXPECT_EQ(r3.ask("RUNMXTT;1").substr(0, 3), "QeR");  // no operation right, no program yet
  ASSERT_TRUE(startProgram(r3));
  RawUdp udp(sim.udp());
  udp.send(packet(0, 0, nullptr));
  Wire reply;
  ASSERT_TRUE(udp.receive(reply, 500));
  EXPECT_EQ(reply.g16(0), 0U);
  EXPECT_EQ(reply.g32(60), 0U);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(reply.gf(8 + 4 * static_cast<std::size_t>(i)), kHome[i], 1e-6);
  // A slow sine on J1 (10 deg/s peak), one packet per reply: every reply echoes its CCount, its monitor block 1
  // holds the joint command and block 2 the encoders, which reach the command one cycle later.
  double prev[6] = {kHome[0], kHome[1], kHome[2], kHome[3], kHome[4], kHome[5]};
  int replies = 0;
  for (std::uint32_t c = 1; c <= 120; ++c) {
    double q[6];
    std::memcpy(q, kHome, sizeof q);
    q[0] = 2 * kDeg * std::sin(2 * kPi * 0.8 * c * kCycleS);
    udp.send(packet(1, c, q));
    if (!udp.receive(reply, 1000)) continue;
    ++replies;
    EXPECT_EQ(reply.g16(0), 1U);
    EXPECT_EQ(reply.g32(60), c);
    EXPECT_EQ(reply.g16(64), 2U);
    EXPECT_EQ(reply.g16(108), 8U);
    EXPECT_NEAR(reply.gf(68), q[0], 1e-6);          // joint command, J1
    EXPECT_NEAR(reply.gf(108 + 4), prev[0], 1e-6);  // encoder, J1: last cycle's command
    std::memcpy(prev, q, sizeof q);
  }
  EXPECT_EQ(replies, 120);
  udp.send(packet(255, 121, nullptr));
  EXPECT_TRUE(udp.receive(reply, 200));
  EXPECT_EQ(reply.g16(0), 255U);
  // After END nothing answers MXT any more.
  udp.send(packet(1, 122, prev));
  EXPECT_FALSE(udp.receive(reply, 100));
  EXPECT_NE(sim.stopAndLog().find("END packet received"), std::string::npos);
}

TEST(SimRobotClient, PacketsFasterThanTheCycleUseOnlyTheLatest) {
  Sim sim({"--cycle-ms", "20"});
  RawR3 r3(sim.tcp());
  ASSERT_TRUE(startProgram(r3));
  RawUdp udp(sim.udp());
  udp.send(packet(0, 0, nullptr));
  Wire reply;
  ASSERT_TRUE(udp.receive(reply, 500));
  int got = 0;
  std::uint32_t last = 0;
  for (int burst = 0; burst < 10; ++burst) {
    for (std::uint32_t k = 1; k <= 5; ++k) udp.send(packet(1, static_cast<std::uint32_t>(burst) * 5 + k, kHome));
    // A burst of five inside one 20 ms cycle: at most two are used (one on each side of a cycle boundary).
    int in_burst = 0;
    for (int wait_ms = 1000; udp.receive(reply, wait_ms); wait_ms = 45) {
      ++in_burst;
      last = reply.g32(60);
    }
    EXPECT_LE(in_burst, 2);
    EXPECT_EQ(last, static_cast<std::uint32_t>(burst) * 5 + 5) << "the latest packet of the burst is the one used";
    got += in_burst;
  }
  EXPECT_LT(got, 25);
  EXPECT_NE(sim.stopAndLog().find("dropped (faster than the cycle)"), std::string::npos);
}

TEST(SimRobotClient, OverSpeedCommandIsAnErrorWithServosOff) {
  Sim sim;
  RawR3 r3(sim.tcp());
  ASSERT_TRUE(startProgram(r3));
  RawUdp udp(sim.udp());
  udp.send(packet(0, 0, nullptr));
  Wire reply;
  ASSERT_TRUE(udp.receive(reply, 500));
  double q[6];
  std::memcpy(q, kHome, sizeof q);
  q[0] += 260 * kDeg * kCycleS;  // 260 deg/s on J1 (limit 250)
  udp.send(packet(1, 1, q));
  EXPECT_FALSE(udp.receive(reply, 100)) << "a refused command gets no reply";
  const int status = r3.runStatus();
  EXPECT_EQ(status & 0x20, 0) << "servos off after the error";
  EXPECT_EQ(r3.ask("ERROR"), "Qok7010");  // lower-case while the error is active
  EXPECT_EQ(r3.ask("CNTLON"), "Qok");
  EXPECT_EQ(r3.ask("SRVON").substr(0, 3), "QeR");
  EXPECT_EQ(r3.ask("RSTALRM"), "QoK");
  EXPECT_EQ(r3.ask("ERROR"), "QoK0");
  EXPECT_NE(sim.stopAndLog().find("speed limit: J1"), std::string::npos);
}

TEST(SimRobotClient, OutOfLimitCommandIsAnError) {
  Sim sim({"--initial-deg", "169.9,0,90,0,90,0"});
  RawR3 r3(sim.tcp());
  ASSERT_TRUE(startProgram(r3));
  RawUdp udp(sim.udp());
  udp.send(packet(0, 0, nullptr));
  Wire reply;
  ASSERT_TRUE(udp.receive(reply, 500));
  EXPECT_NEAR(reply.gf(8), 169.9 * kDeg, 1e-5);
  double q[6];
  std::memcpy(q, kHome, sizeof q);
  q[0] = 170.5 * kDeg;  // J1 limit +-170 deg, a step well within the speed limit
  udp.send(packet(1, 1, q));
  EXPECT_FALSE(udp.receive(reply, 100));
  EXPECT_EQ(r3.ask("ERROR"), "Qok7020");
  EXPECT_EQ(r3.runStatus() & 0x20, 0);
}

TEST(SimRobotClient, DataLinkAnswersJointsAndRefusesUnknownCommands) {
  Sim sim({"--initial-deg", "10,-20,80,5,60,-30"});
  RawR3 r3(sim.tcp());
  const std::string j = r3.ask("JPOSF");
  ASSERT_EQ(j.substr(0, 3), "QoK");
  EXPECT_NE(j.find("J1;10.0"), std::string::npos) << j;
  EXPECT_NE(j.find("J2;-20.0"), std::string::npos) << j;
  EXPECT_NE(j.find("J6;-30.0"), std::string::npos) << j;
  EXPECT_EQ(r3.ask("FLY").substr(0, 3), "QeR");
  EXPECT_EQ(r3.ask("OVRD=0").substr(0, 3), "QeR");
  EXPECT_EQ(r3.ask("OVRD=50"), "QoK");
  EXPECT_EQ(r3.ask("SRVON").substr(0, 3), "QeR") << "SRVON needs the operation right (CNTLON)";
}

TEST(SimRobotClient, GoesSilentWhenTold) {
  Sim sim({"--silent-after", "0.2"});
  RawR3 r3(sim.tcp());
  ASSERT_TRUE(startProgram(r3));
  RawUdp udp(sim.udp());
  udp.send(packet(0, 0, nullptr));
  Wire reply;
  ASSERT_TRUE(udp.receive(reply, 500));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  udp.send(packet(1, 1, kHome));
  EXPECT_FALSE(udp.receive(reply, 100));
  EXPECT_EQ(r3.ask("DSTATE"), "");
}

}  // namespace
}  // namespace aramis::test
