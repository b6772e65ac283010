// KukaKR6 and the simulated Kuka server (thesis 3.1.1, docs/protocols/kuka.md), over a
// real pseudo-terminal. The server is also checked against a small client written here
// from the protocol document (own framing and checksum), not from the link code.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <termios.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "aramis/hal/kuka/kuka_kr6.hpp"
#include "aramis/model/config_error.hpp"
#include "aramis/sim/kuka_server.hpp"
#include "device_test_support.hpp"

namespace aramis::test {
namespace {

using namespace std::chrono_literals;

// ---- the independent client -------------------------------------------------------
class DocClient {
 public:
  explicit DocClient(const std::string& path) {
    fd_ = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
    termios t{};
    ::tcgetattr(fd_, &t);
    ::cfmakeraw(&t);
    ::tcsetattr(fd_, TCSANOW, &t);
  }
  ~DocClient() { ::close(fd_); }
  DocClient(const DocClient&) = delete;
  DocClient& operator=(const DocClient&) = delete;

  void sendRaw(const std::string& bytes) const { ASSERT_EQ(::write(fd_, bytes.data(), bytes.size()), bytes.size()); }
  // '$' BODY '*' HH CR LF, HH the XOR of the body bytes in upper-case hex.
  void send(const std::string& body) const {
    unsigned x = 0;
    for (unsigned char c : body) x ^= c;
    char hh[3];
    std::snprintf(hh, sizeof hh, "%02X", x);
    sendRaw("$" + body + "*" + hh + "\r\n");
  }
  // The next reply body (checksum verified), or "" after `timeout`.
  std::string receive(std::chrono::milliseconds timeout = 500ms) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto nl = pending_.find('\n');
      if (nl != std::string::npos) {
        std::string line = pending_.substr(0, nl);
        pending_.erase(0, nl + 1);
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const auto dollar = line.find('$');
        const auto star = line.rfind('*');
        if (dollar == std::string::npos || star == std::string::npos || star < dollar) continue;
        const std::string body = line.substr(dollar + 1, star - dollar - 1);
        unsigned x = 0;
        for (unsigned char c : body) x ^= c;
        EXPECT_EQ(std::stoul(line.substr(star + 1), nullptr, 16), x) << line;
        return body;
      }
      if (std::chrono::steady_clock::now() > end) return "";
      char b[256];
      const ssize_t n = ::read(fd_, b, sizeof b);
      if (n > 0)
        pending_.append(b, static_cast<std::size_t>(n));
      else
        std::this_thread::sleep_for(1ms);
    }
  }
  // The next reply that starts with `prefix`, skipping others.
  std::string receiveStarting(const std::string& prefix, std::chrono::milliseconds timeout = 500ms) {
    const auto end = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < end) {
      std::string r =
          receive(end - std::chrono::steady_clock::now() > 0ms
                      ? std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now())
                      : 1ms);
      if (r.rfind(prefix, 0) == 0) return r;
    }
    return "";
  }

 private:
  int fd_ = -1;
  std::string pending_;
};

std::vector<double> numbers(const std::string& body, std::size_t skip) {
  std::stringstream in(body);
  std::string t;
  std::vector<double> out;
  for (std::size_t i = 0; in >> t; ++i)
    if (i >= skip) out.push_back(std::stod(t));
  return out;
}

// The protocol tests run the server at its nominal 20 ms. The link tests use a 60 ms cycle (a
// setting of the server and of the robot description alike) so that a test thread descheduled
// for 20 ms on a loaded 2-core machine does not count as a missed cycle; the missed-cycle test
// then sleeps for several cycles on purpose.
struct ServerFixture : ::testing::Test {
  void SetUp() override { startServer(20ms); }
  void startServer(std::chrono::milliseconds cycle) {
    if (server) server->stop();
    robot = model::RobotDescription::loadNamed("kr6");
    robot.controller_cycle_s = std::chrono::duration<double>(cycle).count();
    auto pty = sim::PseudoTerminal::open();
    path = pty.slave_path;
    hold = std::move(pty.slave_hold);
    server = std::make_unique<sim::KukaServer>(robot, std::move(pty.master), cycle);
    server->start();
  }
  void TearDown() override { server->stop(); }
  hal::KukaLinkConfig linkConfig() const {
    hal::KukaLinkConfig c;
    c.device = path;
    return c;
  }
  model::RobotDescription robot;
  std::string path;
  hal::UniqueFd hold;
  std::unique_ptr<sim::KukaServer> server;
};

// KR6 data (models/robots/kr6.json): A1 152 deg/s, limits A2 -155..35 deg; home (0, -90, 90, 0, 45, 0) deg.
TEST_F(ServerFixture, ServerAgainstAnIndependentClient) {
  DocClient c(path);
  c.send("HELLO 1");
  EXPECT_EQ(c.receive(), "OK HELLO KR6 20");
  c.send("STATE");
  const auto state = numbers(c.receive(), 1);
  ASSERT_EQ(state.size(), 8U);
  EXPECT_EQ(state[0], 0);  // not real-time
  EXPECT_EQ(state[1], 0);  // servos off
  const double home[6] = {0, -90, 90, 0, 45, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(state[2 + i], home[i], 1e-4);
  c.send("POS 1 0 -90 90 0 45 0");
  EXPECT_EQ(c.receive(), "ERR POS NOT_RT");
  c.send("RT 1");
  EXPECT_EQ(c.receive(), "ERR RT SERVO_OFF");
  c.send("FLY");
  EXPECT_EQ(c.receive(), "ERR FLY UNKNOWN");
  c.send("SRV 1");
  EXPECT_EQ(c.receive(), "OK SRV 1");
  c.send("RT 1");
  EXPECT_EQ(c.receive(), "OK RT 1");

  // Command A1 = 30 deg at once: the model follows at <= 152 deg/s, i.e. 3.04 deg per 20 ms poll. The client
  // sends a position about every 5 ms. A DROP while it kept that pace is the server's fault and fails the test; a
  // DROP after the client itself stalled for 10 ms or more (a loaded machine, a sanitizer build) is the client's
  // miss, which the server must answer exactly so: the client then re-enters real-time mode and polls again (at
  // most 3 tries).
  std::vector<std::vector<double>> acks;
  int seq = 0;
  for (int attempt = 0; attempt < 3; ++attempt) {
    acks.clear();
    bool client_stalled = false;
    auto last = std::chrono::steady_clock::now();
    const auto end = last + 400ms;
    std::chrono::steady_clock::duration worst_gap{};
    while (std::chrono::steady_clock::now() < end) {
      const auto now = std::chrono::steady_clock::now();
      worst_gap = std::max(worst_gap, now - last);
      last = now;
      c.send("POS " + std::to_string(++seq) + " 30 -90 90 0 45 0");
      std::string r = c.receive(5ms);
      if (r.rfind("ACK", 0) == 0) acks.push_back(numbers(r, 1));
      if (r.rfind("DROP", 0) == 0) {
        ASSERT_GE(worst_gap, 10ms) << r << " although the client sent a position at least every "
                                   << std::chrono::duration<double, std::milli>(worst_gap).count() << " ms";
        client_stalled = true;
        break;
      }
    }
    if (!client_stalled) break;
    c.send("RT 1");
    ASSERT_EQ(c.receiveStarting("OK RT"), "OK RT 1");
  }
  ASSERT_GE(acks.size(), 5U);
  for (std::size_t i = 1; i < acks.size(); ++i) {
    EXPECT_EQ(acks[i][0], acks[i - 1][0] + 1) << "consecutive poll cycles";
    EXPECT_GT(acks[i][1], acks[i - 1][1]) << "the newest position sequence number";
    const double step = acks[i][2] - acks[i - 1][2];
    EXPECT_GE(step, -1e-4);
    EXPECT_LE(step, 152.0 * 0.020 + 2e-4) << "speed limit of A1";
  }
  // Stop sending: the next poll finds no new position and the server leaves real-time mode.
  const std::string drop = c.receiveStarting("DROP", 500ms);
  EXPECT_NE(drop.find("MISSED"), std::string::npos) << drop;
  c.send("STATE");
  const auto after = numbers(c.receiveStarting("STATE"), 1);
  ASSERT_EQ(after.size(), 8U);
  EXPECT_EQ(after[0], 0) << "left real-time mode";
  EXPECT_EQ(after[1], 1) << "servos stay on";
  EXPECT_GE(server->counts().drops, 1U);
}

TEST_F(ServerFixture, ServerLeavesRealTimeOnALimitAndSurvivesGarbage) {
  DocClient c(path);
  c.sendRaw("\x01\x02 noise $HELLO 1*00\r\n$UNTERMINATED");  // noise, a bad checksum, a frame cut short
  c.send("HELLO 1");
  EXPECT_EQ(c.receiveStarting("OK"), "OK HELLO KR6 20");
  EXPECT_GE(server->counts().bad_frames, 2U);
  c.send("SRV 1");
  EXPECT_EQ(c.receive(), "OK SRV 1");
  c.send("RT 1");
  EXPECT_EQ(c.receive(), "OK RT 1");
  c.send("POS 1 0 40 90 0 45 0");  // A2 above +35 deg
  const std::string drop = c.receiveStarting("DROP");
  EXPECT_NE(drop.find("LIMIT A2"), std::string::npos) << drop;
  EXPECT_FALSE(server->realTime());
}

TEST_F(ServerFixture, LinkStreamsAgainstTheSimulatedServer) {
  startServer(60ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  EXPECT_EQ(link.state(), hal::LinkState::Connected);
  EXPECT_FALSE(link.servosAreOn());
  link.servosOn();
  EXPECT_TRUE(link.servosAreOn());
  const kinematics::Joints start = link.readJoints();
  EXPECT_LT((start - robot.home).norm(), 1e-5);
  link.startRealTime();
  EXPECT_EQ(link.state(), hal::LinkState::RealTime);
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t replies = 0, last_cycle = 0;
  kinematics::Joints cmd = start;
  hal::CycleResult r;
  while (std::chrono::steady_clock::now() - t0 < 1000ms) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cmd = start;
    cmd[0] += 0.05 * std::sin(2 * kinematics::kPi * t);  // 0.31 rad/s peak, well within A1's speed
    r = link.tick(cmd);
    if (r.reply) {
      ++replies;
      EXPECT_GT(r.controller_cycle, last_cycle);
      last_cycle = r.controller_cycle;
    }
    std::this_thread::sleep_for(4ms);
  }
  EXPECT_GE(replies, 8U);
  EXPECT_LT(std::abs(r.measured[0] - cmd[0]), 0.05) << "the model follows the command";
  EXPECT_EQ(r.late, 0U);
  link.stopRealTime();
  EXPECT_EQ(link.state(), hal::LinkState::Connected);
  link.servosOff();
  EXPECT_FALSE(link.servosAreOn());
  EXPECT_FALSE(server->servosOn());
  link.disconnect();
  EXPECT_EQ(link.state(), hal::LinkState::Disconnected);
}

// commandCycle() names the server poll that takes the POS sent next (docs/protocols/kuka.md): every command carries
// its predicted poll in A6 (0.01 deg per poll), and each ACK reports the joints the poll moved to, so its A6 tells
// which prediction that poll took. A test thread descheduled between the prediction and the send on a loaded machine
// can miss a poll by one: most polls must match exactly and none may be further off (an off-by-one of the
// numbering would match none).
TEST_F(ServerFixture, CommandCycleNamesThePollThatTakesThePosition) {
  startServer(60ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  link.servosOn();
  const kinematics::Joints start = link.readJoints();
  link.startRealTime();
  const double unit = 0.01 * kinematics::kPi / 180.0;
  std::uint64_t acks = 0, matched = 0, far = 0, last_cycle = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 1500ms) {
    kinematics::Joints cmd = start;
    cmd[5] += unit * static_cast<double>(link.commandCycle());
    const hal::CycleResult r = link.tick(cmd);
    if (r.reply && r.controller_cycle != last_cycle) {
      last_cycle = r.controller_cycle;
      ++acks;
      const long long off =
          std::llround((r.measured[5] - start[5]) / unit) - static_cast<long long>(r.controller_cycle);
      if (off == 0) ++matched;
      if (off < -1 || off > 1) ++far;
    }
    std::this_thread::sleep_for(4ms);
  }
  link.stopRealTime();
  EXPECT_GE(acks, 15U);
  EXPECT_GE(matched * 5, acks * 4) << matched << " of " << acks << " polls took the position predicted for them";
  EXPECT_EQ(far, 0U) << "no poll took a position predicted for another more than one poll away";
}

// Runs ticks every 4 ms until one throws; returns the message ("" if none within 2 s).
std::string tickUntilFault(hal::KukaKR6& link, const kinematics::Joints& q) {
  const auto end = std::chrono::steady_clock::now() + 2s;
  while (std::chrono::steady_clock::now() < end) {
    try {
      link.tick(q);
    } catch (const hal::LinkError& e) {
      return e.what();
    }
    std::this_thread::sleep_for(4ms);
  }
  return "";
}

TEST_F(ServerFixture, MissedCycleEndsInTheSafeState) {
  startServer(60ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  link.servosOn();
  const kinematics::Joints q = link.readJoints();
  link.startRealTime();
  for (int i = 0; i < 20; ++i) {
    link.tick(q);
    std::this_thread::sleep_for(4ms);
  }
  std::this_thread::sleep_for(300ms);  // the robot thread misses several 60 ms polls
  EXPECT_TRUE(eventually([&] { return !server->realTime(); }, 1000ms));
  const std::string error = tickUntilFault(link, q);
  EXPECT_NE(error.find("left real-time mode"), std::string::npos) << error;
  EXPECT_EQ(link.state(), hal::LinkState::Fault);
  EXPECT_NE(link.lastFault().find("no new position within one cycle"), std::string::npos) << link.lastFault();
  EXPECT_TRUE(eventually([&] { return !server->servosOn(); }, 1000ms)) << "safe stop switched the servos off";
  EXPECT_THROW(link.tick(q), hal::LinkError) << "a fault is sticky";
}

TEST_F(ServerFixture, ServerThatStopsAnsweringTripsTheWatchdog) {
  startServer(60ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  link.servosOn();
  const kinematics::Joints q = link.readJoints();
  link.startRealTime();
  for (int i = 0; i < 10; ++i) {
    link.tick(q);
    std::this_thread::sleep_for(4ms);
  }
  server->mute(true);
  const std::string error = tickUntilFault(link, q);
  EXPECT_NE(error.find("no reply from the server"), std::string::npos) << error;
  EXPECT_EQ(link.state(), hal::LinkState::Fault);
  // A connect to a silent server fails within the reply timeout, naming the device.
  hal::KukaKR6 second(robot, linkConfig());
  try {
    second.connect();
    ADD_FAILURE() << "connected to a silent server";
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no reply to HELLO"), std::string::npos) << e.what();
  }
}

// A 200 ms server cycle: this test is about the garbage, not the deadline, and a 60 ms one was missed once by a
// test thread that TSan on a loaded 2-core machine held back longer than that.
TEST_F(ServerFixture, GarbageOnTheLineIsCountedAndIgnored) {
  startServer(200ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  link.servosOn();
  const kinematics::Joints q = link.readJoints();
  link.startRealTime();
  std::uint64_t replies = 0;
  for (int i = 0; i < 400; ++i) {
    if (i % 10 == 0) server->injectNoise("\xff\xfe junk $ACK 1 2*7F\r\n$ACK x y z*00\r\n");
    if (link.tick(q).reply) ++replies;
    std::this_thread::sleep_for(4ms);
  }
  EXPECT_EQ(link.state(), hal::LinkState::RealTime);
  EXPECT_GE(replies, 5U);
  EXPECT_GE(link.counts().bad_frames, 5U);
  link.stopRealTime();
}

TEST_F(ServerFixture, CommandsBeyondJointOrSpeedLimitsAreRefused) {
  startServer(60ms);
  hal::KukaKR6 link(robot, linkConfig());
  link.connect();
  link.servosOn();
  kinematics::Joints q = link.readJoints();
  link.startRealTime();
  link.tick(q);
  kinematics::Joints beyond = q;
  beyond[1] = kinematics::deg2rad(36.0);  // A2 max 35 deg
  try {
    link.tick(beyond);
    ADD_FAILURE() << "sent a command outside the limits";
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("A2"), std::string::npos) << e.what();
  }
  EXPECT_EQ(link.state(), hal::LinkState::Fault);
  EXPECT_TRUE(eventually([&] { return !server->realTime() && !server->servosOn(); }, 1000ms));

  link.connect();  // a fault is cleared by the next connect
  link.servosOn();
  q = link.readJoints();
  link.startRealTime();
  link.tick(q);
  kinematics::Joints jump = q;
  jump[0] += 0.5;  // 0.5 rad within one tick: far above 152 deg/s
  EXPECT_THROW(link.tick(jump), hal::LinkError);
  EXPECT_NE(link.lastFault().find("speed limit of A1"), std::string::npos) << link.lastFault();
}

TEST(KukaLink, AbsentDeviceAndBadSettingsAreClearErrors) {
  hal::KukaLinkConfig c;
  c.device = "/dev/aramis-no-such-tty";
  hal::KukaKR6 link(model::RobotDescription::loadNamed("kr6"), c);
  try {
    link.connect();
    ADD_FAILURE();
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/aramis-no-such-tty"), std::string::npos) << e.what();
  }
  const auto dir = makeTempDir("kuka");
  std::ofstream(dir / "link.json") << R"({"schema": "aramis.kuka-link/1", "device": "/dev/ttyUSB0", "baud": 38400,
      "reply_timeout_ms": 50, "watchdog_cycles": 2})";
  const auto loaded = hal::KukaLinkConfig::load(dir / "link.json");
  EXPECT_EQ(loaded.device, "/dev/ttyUSB0");
  EXPECT_EQ(loaded.baud, 38400);
  EXPECT_EQ(loaded.reply_timeout.count(), 50);
  EXPECT_EQ(loaded.watchdog_cycles, 2);
  std::ofstream(dir / "bad.json") << R"({"schema": "aramis.kuka-link/1", "device": "/dev/ttyS0", "baud": 12345})";
  try {
    hal::KukaLinkConfig::load(dir / "bad.json");
    ADD_FAILURE();
  } catch (const model::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("baud"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(KukaLink, AgainstTheSimkukaTool) {
  const auto dir = makeTempDir("simkuka");
  ChildProcess sim({ARAMIS_SIMKUKA, "--pty", "--cycle-ms", "60"}, dir, "simkuka");
  ASSERT_TRUE(eventually([&] { return sim.out().find("\"pty\":\"") != std::string::npos; }, 5000ms)) << sim.err();
  const std::string out = sim.out();
  const auto at = out.find("\"pty\":\"") + 7;
  hal::KukaLinkConfig c;
  c.device = out.substr(at, out.find('"', at) - at);
  auto kr6 = model::RobotDescription::loadNamed("kr6");
  kr6.controller_cycle_s = 0.060;
  hal::KukaKR6 link(kr6, c);
  link.connect();
  link.servosOn();
  const kinematics::Joints q = link.readJoints();
  link.startRealTime();
  int replies = 0;
  for (int i = 0; i < 100; ++i) {
    if (link.tick(q).reply) ++replies;
    std::this_thread::sleep_for(4ms);
  }
  EXPECT_GE(replies, 3);
  link.stopRealTime();
  link.disconnect();
  EXPECT_EQ(sim.stop(), 0);
  EXPECT_NE(sim.out().find("\"drops\":0"), std::string::npos) << sim.out();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace aramis::test
