// Mitsubishi6SL against the real aramis-simrobot process over loopback, and its fault cases: a
// controller that stops answering, answers late, drops, reorders or duplicates replies, sends malformed or foreign
// datagrams. Each ends in the safe state with a log line naming robot, cause and cycle, or keeps working.
#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "aramis/control/loop_timing.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "hal_test_support.hpp"

namespace aramis::test {
namespace {

struct Rig {
  // max_lost: generous (1.4 s of silence) where a test expects the link to keep working, so that a starved
  // simulator on a loaded machine (or under ThreadSanitizer) is not mistaken for a dead one; 10 (the default) where
  // a test expects the fault.
  explicit Rig(std::vector<std::string> faults = {}, double reply_timeout_ms = 3000, std::uint32_t max_lost = 100)
      : sim(std::move(faults)) {
    hal::Mitsubishi6SLConfig cfg;
    cfg.name = "test-arm";
    cfg.tcp_port = sim.tcp();
    cfg.udp_port = sim.udp();
    cfg.reply_timeout = std::chrono::milliseconds(static_cast<int>(reply_timeout_ms));
    cfg.max_consecutive_lost = max_lost;
    cfg.realtime_timeout = std::chrono::milliseconds(3000);
    cfg.log = sink.fn();
    link = std::make_unique<hal::Mitsubishi6SL>(model::RobotDescription::loadNamed("melfa6sl"), cfg);
  }
  void start() {
    link->connect();
    link->servosOn();
    q0 = link->readJoints();
    link->startRealTime();
  }
  // Ticks a slow sine (J1, 5 deg/s peak) every 3 ms for `seconds` or until the link throws; returns the error text.
  std::string stream(double seconds) {
    control::PeriodicTimer timer(std::chrono::milliseconds(3));
    const std::int64_t t0 = control::monotonicNs();
    try {
      for (;;) {
        timer.wait();
        const double t = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
        if (t > seconds) return {};
        kinematics::Joints q = q0;
        q[0] += 1.0 * kDeg * std::sin(2 * kinematics::kPi * 0.8 * t);
        last = link->tick(q);
        ++ticks;
        if (last.sent) commanded = q;
      }
    } catch (const hal::LinkError& e) {
      return e.what();
    }
  }
  LogSink sink;
  Sim sim;
  std::unique_ptr<hal::Mitsubishi6SL> link;
  kinematics::Joints q0 = kinematics::Joints::Zero(), commanded = kinematics::Joints::Zero();
  hal::CycleResult last;
  int ticks = 0;
};

TEST(MelfaLink, StreamsOneCommandPerControllerCycleAndStops) {
  Rig rig;
  rig.start();
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
  EXPECT_TRUE(rig.link->servosAreOn());
  const model::RobotDescription d = model::RobotDescription::loadNamed("melfa6sl");
  EXPECT_LT((rig.q0 - d.home).norm(), 1e-4);
  const std::int64_t t0 = control::monotonicNs();
  ASSERT_EQ(rig.stream(1.0), "");
  const double elapsed_s = static_cast<double>(control::monotonicNs() - t0) * 1e-9;
  const auto& s = rig.link->stats();
  // At most one command per 7.11 ms controller cycle although it ticks every 3 ms (about 140 in one second on an
  // idle machine; fewer when the machine is loaded, never more).
  EXPECT_GT(s.sent, 30U);
  EXPECT_LE(static_cast<double>(s.sent), elapsed_s / 0.00711 + 2.0);
  EXPECT_LE(s.sent, static_cast<std::uint64_t>(rig.ticks));
  EXPECT_GE(s.replies + s.lost + 1, s.sent);
  EXPECT_EQ(s.foreign, 0U);
  EXPECT_EQ(s.malformed, 0U);
  // The encoders report the command of one cycle before: within one cycle's motion of the last command.
  EXPECT_LT(std::abs(rig.last.measured[0] - rig.commanded[0]),
            2 * 1.0 * kDeg * 2 * kinematics::kPi * 0.8 * 0.00711 + 1e-5);
  rig.link->stopRealTime();
  EXPECT_EQ(rig.link->state(), hal::LinkState::Connected);
  EXPECT_EQ(rig.link->stats().end_sent, 1U);
  rig.link->servosOff();
  EXPECT_FALSE(rig.link->servosAreOn());
  rig.link->disconnect();
  const std::string log = rig.sim.stopAndLog();
  EXPECT_NE(log.find("END packet received"), std::string::npos) << log;
  EXPECT_NE(log.find("program MXTJ saved"), std::string::npos) << "uploaded over the data link";
}

void expectSafeState(Rig& rig, const std::string& error, const std::string& cause) {
  EXPECT_NE(error.find(cause), std::string::npos) << error;
  EXPECT_NE(error.find("robot test-arm"), std::string::npos) << error;
  EXPECT_NE(error.find("controller cycle"), std::string::npos) << error;
  EXPECT_EQ(rig.link->state(), hal::LinkState::Fault);
  EXPECT_NE(rig.sink.all().find(cause), std::string::npos) << rig.sink.all();
  EXPECT_EQ(rig.link->lastFault(), error);
}

TEST(MelfaLinkFaults, ControllerThatStopsAnsweringEndsInTheSafeState) {
  Rig rig({"--silent-after", "0.3"}, 1000, 10);
  rig.start();
  const std::string e = rig.stream(5.0);
  expectSafeState(rig, e, "stopped answering");
  EXPECT_NE(e.find("servos-off attempted"), std::string::npos) << "a silent controller cannot confirm: " << e;
  EXPECT_GE(rig.link->stats().end_sent, 1U);
  EXPECT_GE(rig.link->stats().lost, 10U);
}

TEST(MelfaLinkFaults, LateRepliesWithinTheBudgetKeepWorking) {
  Rig rig({"--delay-ms", "4"});
  rig.start();
  EXPECT_EQ(rig.stream(0.8), "");
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
  EXPECT_GT(rig.link->stats().replies, 30U);
}

TEST(MelfaLinkFaults, RepliesLaterThanTheBudgetAreLostAndEndInTheSafeState) {
  Rig rig({"--delay-ms", "40"});
  rig.link.reset();
  hal::Mitsubishi6SLConfig cfg;
  cfg.name = "test-arm";
  cfg.tcp_port = rig.sim.tcp();
  cfg.udp_port = rig.sim.udp();
  cfg.reply_timeout = std::chrono::milliseconds(3000);
  cfg.realtime_timeout = std::chrono::milliseconds(3000);
  cfg.log = rig.sink.fn();
  rig.link = std::make_unique<hal::Mitsubishi6SL>(model::RobotDescription::loadNamed("melfa6sl"), cfg);
  rig.start();  // the first reply comes 40 ms late, within realtime_timeout
  const std::string e = rig.stream(5.0);
  expectSafeState(rig, e, "stopped answering");
  EXPECT_NE(e.find("servos off"), std::string::npos) << "the data link still answers: " << e;
  EXPECT_GT(rig.link->stats().stale, 0U) << "late replies are recognised by their CCount";
}

TEST(MelfaLinkFaults, FivePercentDroppedRepliesKeepWorking) {
  Rig rig({"--drop-pct", "5", "--seed", "11"});
  rig.start();
  EXPECT_EQ(rig.stream(1.5), "");
  const auto& s = rig.link->stats();
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
  EXPECT_GT(s.lost, 0U);
  EXPECT_LT(static_cast<double>(s.lost), 0.15 * static_cast<double>(s.sent));
  EXPECT_GT(s.late, 0U) << "a lost reply delays the next command by a cycle";
}

TEST(MelfaLinkFaults, ReorderedAndDuplicatedRepliesAreIgnoredByCCount) {
  Rig rig({"--reorder-pct", "10", "--duplicate-pct", "10", "--seed", "5"});
  rig.start();
  EXPECT_EQ(rig.stream(1.5), "");
  const auto& s = rig.link->stats();
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
  EXPECT_GT(s.stale, 0U);
  EXPECT_GT(s.replies, 50U);
}

TEST(MelfaLinkFaults, OccasionalMalformedDatagramsAreCountedAndIgnored) {
  Rig rig({"--garbage-pct", "5", "--seed", "3"});
  rig.start();
  EXPECT_EQ(rig.stream(1.5), "");
  EXPECT_GT(rig.link->stats().malformed, 0U);
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
}

TEST(MelfaLinkFaults, MalformedStormEndsInTheSafeState) {
  Rig storm({"--garbage-pct", "100"});
  storm.link->connect();
  storm.link->servosOn();
  EXPECT_THROW(storm.link->startRealTime(), hal::LinkError);  // the NULL packet is resent each cycle
  const std::string f = storm.link->lastFault();
  expectSafeState(storm, f, "malformed datagrams in a row");
  EXPECT_GE(storm.link->stats().malformed, 20U);
  EXPECT_NE(f.find("END sent"), std::string::npos) << f;
  RawR3 check(storm.sim.tcp());
  EXPECT_EQ(check.runStatus() & 0x20, 0) << "servos off at the controller";
}

TEST(MelfaLinkFaults, ForeignDatagramsAreIgnoredAndCounted) {
  Rig rig({"--foreign-pct", "100"});
  rig.start();
  EXPECT_EQ(rig.stream(1.0), "");
  const auto& s = rig.link->stats();
  EXPECT_GT(s.foreign, 50U);
  EXPECT_GT(s.replies, 50U);
  EXPECT_EQ(rig.link->state(), hal::LinkState::RealTime);
}

TEST(MelfaLinkFaults, ForeignRepliesAloneAreNoReplies) {
  Rig rig({"--silent-after", "0.3", "--foreign-pct", "100"}, 1000, 10);
  rig.start();
  const std::string e = rig.stream(5.0);
  expectSafeState(rig, e, "stopped answering");
  EXPECT_GT(rig.link->stats().foreign, 0U);
}

TEST(MelfaLinkFaults, JointLimitViolationIsRefusedWithTheSafeState) {
  Rig rig({"--initial-deg", "169.5,0,90,0,90,0"});
  rig.start();
  kinematics::Joints q = rig.q0;
  q[0] = 170.2 * kDeg;
  std::string e;
  try {
    for (int i = 0; i < 20; ++i) {
      rig.link->tick(q);
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
  } catch (const hal::LinkError& err) {
    e = err.what();
  }
  expectSafeState(rig, e, "joint limit: J1");
  EXPECT_NE(e.find("servos off"), std::string::npos) << e;
  RawR3 check(rig.sim.tcp());
  EXPECT_EQ(check.runStatus() & 0x20, 0) << "servos off at the controller";
  const std::string log = rig.sim.stopAndLog();
  EXPECT_EQ(log.find("error 7020"), std::string::npos) << "the link refused it before the controller saw it";
  EXPECT_NE(log.find("END packet received"), std::string::npos) << log;
}

TEST(MelfaLinkFaults, SpeedLimitViolationIsRefusedWithTheSafeState) {
  Rig rig;
  rig.start();
  kinematics::Joints q = rig.q0;
  q[3] += 360 * kDeg * 0.00711;  // J4 at 360 deg/s, limit 352
  std::string e;
  try {
    rig.link->tick(q);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    rig.link->tick(q);
  } catch (const hal::LinkError& err) {
    e = err.what();
  }
  expectSafeState(rig, e, "speed limit: J4");
}

TEST(MelfaLinkFaults, ConnectToNothingFailsCleanly) {
  hal::Mitsubishi6SLConfig cfg;
  LogSink sink;
  cfg.log = sink.fn();
  // A bound socket that never listens holds a port nobody else gets and that refuses connections.
  const int holder = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(holder, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);  // NOLINT
  socklen_t len = sizeof a;
  ::getsockname(holder, reinterpret_cast<sockaddr*>(&a), &len);  // NOLINT
  cfg.tcp_port = ntohs(a.sin_port);
  hal::Mitsubishi6SL link(model::RobotDescription::loadNamed("melfa6sl"), cfg);
  EXPECT_THROW(link.connect(), hal::LinkError);
  EXPECT_EQ(link.state(), hal::LinkState::Disconnected);
  EXPECT_NE(sink.all().find("cannot open the link"), std::string::npos);
  ::close(holder);
}

TEST(MelfaLinkFaults, DataLinkThatNeverAnswersTimesOut) {
  Sim sim({"--silent-after", "0"});
  // A silent simulator still accepts TCP connections but answers nothing once it has seen a UDP packet.
  {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(sim.udp());
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    const unsigned char b[196] = {};
    ::sendto(fd, b, sizeof b, 0, reinterpret_cast<sockaddr*>(&a), sizeof a);  // NOLINT
    ::close(fd);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  hal::Mitsubishi6SLConfig cfg;
  LogSink sink;
  cfg.log = sink.fn();
  cfg.tcp_port = sim.tcp();
  cfg.udp_port = sim.udp();
  cfg.reply_timeout = std::chrono::milliseconds(150);
  hal::Mitsubishi6SL link(model::RobotDescription::loadNamed("melfa6sl"), cfg);
  try {
    link.connect();
    FAIL() << "OPEN was answered by a silent controller";
  } catch (const hal::LinkError& e) {
    EXPECT_NE(std::string(e.what()).find("no reply to OPEN"), std::string::npos) << e.what();
  }
  EXPECT_EQ(link.state(), hal::LinkState::Fault);
}

}  // namespace
}  // namespace aramis::test
