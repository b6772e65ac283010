// Set-points on the controller's clock (docs/control.md): a constant-speed joint motion played through the
// ControlUnit against a real aramis-simrobot process (7.11 ms cycle) moves the same step in every controller cycle,
// measured from what the controller reported per CCount; the latest-value path of command() does not. The
// TrajectoryPlayer refuses a start away from the measured posture, reports progress, holds on cancel and reports an
// emergency stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <thread>

#include "aramis/control/trajectory_player.hpp"
#include "aramis/hal/melfa/mitsubishi_6sl.hpp"
#include "clock_test_support.hpp"

namespace aramis::test {
namespace {

constexpr int kTrack = 1;
constexpr int kJoint = 5;  // J6: far from its limits, moving it collides with nothing

TEST(ControllerClock, PlayedTrajectoryStepsEvenlyPerControllerCycle) {
  SimTrack rig;
  const double speed = 30.0 * kDeg;  // rad/s, well within J6's 660 deg/s
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, speed, 1.5, rig.cycle_s);
  ControllerTrace trace(rig.unit, kTrack);
  control::TrajectoryPlayer player(rig.unit, ramp);
  player.start();
  const control::PlaybackResult r = player.wait();
  trace.stop();
  ASSERT_TRUE(r.completed) << r.stop_reason;
  const StepFigures f = trace.steps(kJoint, rig.start[kJoint], rig.start[kJoint] + speed * 1.5);
  f.print("controller clock");
  ASSERT_GE(f.count, 50U) << "too few consecutive controller cycles observed";
  EXPECT_NEAR(f.mean, speed * rig.cycle_s, 0.01 * speed * rig.cycle_s) << "one plan step per controller cycle";
  EXPECT_LT(f.ripplePct(), 1.0);
}

// The latest-value path of command(): another thread writes the trajectory at its own clock's time, every 0.5 ms
// (as teleoperation does); the robot thread sends the latest value on its 3 ms grid, so each set-point is the
// trajectory at the time the packet leaves, 6 or 9 ms after the previous one. The controller sees uneven steps.
TEST(ControllerClock, LatestValuePathGivesALargeRipple) {
  SimTrack rig;
  const double speed = 30.0 * kDeg;
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, speed, 1.5, rig.cycle_s);
  ControllerTrace trace(rig.unit, kTrack);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rig.unit.command(kTrack, ramp->at(kTrack, t).robot);
    if (t > ramp->duration() + 0.1) break;
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  trace.stop();
  const StepFigures f = trace.steps(kJoint, rig.start[kJoint], rig.start[kJoint] + speed * 1.5);
  f.print("latest value");
  ASSERT_GE(f.count, 50U);
  EXPECT_GT(f.ripplePct(), 10.0) << "the latest-value path should show the 3 ms grid";
}

// For the figures of docs/control.md only (no assertion on them): today's keyframes --execute loop
// (src/cli/keyframes_command.cpp) writes the set-point of each plan cycle at start + k x cycle with command(). Its
// clock and the controller's run at the same rate here, so the ripple is 0 or 100 % depending on their phase.
TEST(ControllerClock, PlanCycleWriterFigures) {
  SimTrack rig;
  const double speed = 30.0 * kDeg;
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, speed, 1.5, rig.cycle_s);
  ControllerTrace trace(rig.unit, kTrack);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < ramp->cycles(); ++k) {
    std::this_thread::sleep_until(t0 + std::chrono::duration<double>(static_cast<double>(k) * ramp->cycleSeconds()));
    rig.unit.command(kTrack, ramp->joints(kTrack)[k].robot);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  trace.stop();
  const StepFigures f = trace.steps(kJoint, rig.start[kJoint], rig.start[kJoint] + speed * 1.5);
  f.print("plan-cycle writer");
  EXPECT_GT(f.count, 0U);
}

TEST(TrajectoryPlayer, RefusesAStartAwayFromTheMeasuredPostureAndNothingMoves) {
  SimTrack rig;
  kinematics::Joints off = rig.start;
  off[1] += 2.0 * kDeg;
  const auto ramp = jointRamp(rig.setup, kTrack, off, kJoint, 20.0 * kDeg, 0.5, rig.cycle_s);
  control::TrajectoryPlayer player(rig.unit, ramp);
  try {
    player.start();
    FAIL() << "a start 2 deg away was accepted";
  } catch (const control::PlaybackRefused& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("track 1"), std::string::npos) << what;
    EXPECT_NE(what.find(rig.setup.track(kTrack).robot.joint_names[1]), std::string::npos) << what;
    EXPECT_NE(what.find("2.0"), std::string::npos) << what;
  }
  const std::uint64_t c0 = rig.unit.robot(kTrack).controller_cycle;
  ASSERT_TRUE(waitFor([&] { return rig.unit.robot(kTrack).controller_cycle > c0 + 20; }));
  const control::RobotSample s = rig.unit.robot(kTrack);
  EXPECT_EQ(s.playback, 0U);
  for (int j = 0; j < kinematics::kRobotDof; ++j) {
    EXPECT_NEAR(s.measured[static_cast<std::size_t>(j)], rig.start[j], 1e-5) << "joint " << j;
    EXPECT_NEAR(s.commanded[static_cast<std::size_t>(j)], rig.start[j], 1e-9) << "joint " << j;
  }
  EXPECT_FALSE(player.finished());
  EXPECT_EQ(player.progress(), 0.0);
}

TEST(TrajectoryPlayer, ProgressRunsToOneAndTheFinalErrorIsSmall) {
  SimTrack rig;
  const double speed = 25.0 * kDeg;
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, speed, 0.8, rig.cycle_s);
  control::TrajectoryPlayer player(rig.unit, ramp);
  EXPECT_EQ(player.progress(), 0.0);
  player.start();
  std::vector<double> seen;
  std::atomic<bool> done{false};
  std::thread gui([&] {
    while (!done.load()) {
      seen.push_back(player.progress());
      std::this_thread::sleep_for(std::chrono::milliseconds(3));
    }
  });
  const control::PlaybackResult r = player.wait();
  done.store(true);
  gui.join();
  ASSERT_TRUE(r.completed) << r.stop_reason;
  EXPECT_FALSE(r.cancelled);
  EXPECT_TRUE(r.stop_reason.empty());
  EXPECT_TRUE(player.finished());
  EXPECT_EQ(player.progress(), 1.0);
  ASSERT_FALSE(seen.empty());
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end())) << "progress never goes back";
  EXPECT_TRUE(std::any_of(seen.begin(), seen.end(), [](double p) { return p > 0.05 && p < 0.95; }));
  EXPECT_GE(r.cycles, ramp->cycles() - 1) << "every set-point played";
  ASSERT_EQ(r.final_error.size(), 1U);
  EXPECT_EQ(r.final_error[0].track, kTrack);
  EXPECT_LT(r.final_error[0].error_deg, 0.01);
  const control::RobotSample s = rig.unit.robot(kTrack);
  EXPECT_NEAR(s.measured[kJoint], ramp->joints(kTrack).back().robot[kJoint], 0.01 * kDeg);
}

TEST(TrajectoryPlayer, CancelHoldsWhereItIs) {
  SimTrack rig;
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, 20.0 * kDeg, 3.0, rig.cycle_s);
  control::TrajectoryPlayer player(rig.unit, ramp);
  player.start();
  ASSERT_TRUE(waitFor([&] { return player.progress() > 0.2; }));
  player.cancel();
  EXPECT_TRUE(player.finished());
  const control::PlaybackResult r = player.wait();
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.completed);
  const double held_progress = player.progress();
  EXPECT_GT(held_progress, 0.2);
  EXPECT_LT(held_progress, 1.0);
  // Left by the robot thread at its next tick; from then the command holds and the controller follows it.
  ASSERT_TRUE(waitFor([&] { return rig.unit.robot(kTrack).playback == 0; }));
  const control::RobotSample a = rig.unit.robot(kTrack);
  ASSERT_TRUE(waitFor([&] { return rig.unit.robot(kTrack).controller_cycle > a.controller_cycle + 30; }));
  const control::RobotSample b = rig.unit.robot(kTrack);
  EXPECT_EQ(a.commanded, b.commanded) << "holds";
  EXPECT_NEAR(b.measured[kJoint], b.commanded[kJoint], 1e-5);
  EXPECT_LT(b.commanded[kJoint], ramp->joints(kTrack).back().robot[kJoint] - 10.0 * kDeg) << "stopped on the way";
  EXPECT_GT(b.commanded[kJoint], rig.start[kJoint] + 5.0 * kDeg);
  EXPECT_EQ(player.progress(), held_progress);
}

TEST(TrajectoryPlayer, EmergencyStopDuringPlaybackIsReported) {
  SimTrack rig;
  const auto ramp = jointRamp(rig.setup, kTrack, rig.start, kJoint, 20.0 * kDeg, 3.0, rig.cycle_s);
  control::TrajectoryPlayer player(rig.unit, ramp);
  player.start();
  ASSERT_TRUE(waitFor([&] { return player.progress() > 0.1; }));
  rig.unit.emergencyStop("test: pedal");
  const control::PlaybackResult r = player.wait();
  EXPECT_FALSE(r.completed);
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(r.stop_reason, "test: pedal");
  EXPECT_LT(player.progress(), 1.0);
  rig.unit.waitRobotsHalted();
  EXPECT_FALSE(rig.unit.robot(kTrack).running);
  const std::string log = rig.sim.stopAndLog();
  EXPECT_NE(log.find("END packet received"), std::string::npos) << log;
}

// The robot thread's sampling: the set-points themselves at whole plan cycles, linear between them, held at the ends.
TEST(ControllerClock, JointTrajectorySamplesBetweenSetPoints) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const kinematics::Joints home = setup.track(kTrack).home;
  const auto ramp = jointRamp(setup, kTrack, home, kJoint, 10.0 * kDeg, 0.1, 0.005);
  const auto& q = ramp->joints(kTrack);
  ASSERT_GE(q.size(), 3U);
  EXPECT_NEAR(ramp->at(kTrack, 0.005 * 2).robot[kJoint], q[2].robot[kJoint], 1e-12);
  EXPECT_NEAR(ramp->at(kTrack, 0.005 * 1.5).robot[kJoint], 0.5 * (q[1].robot[kJoint] + q[2].robot[kJoint]), 1e-12);
  EXPECT_EQ(ramp->at(kTrack, -1.0).robot, q.front().robot);
  EXPECT_EQ(ramp->at(kTrack, ramp->duration() + 1.0).robot, q.back().robot);
  EXPECT_FALSE(ramp->drives(2));
}

TEST(ControllerClock, PlayNeedsARobotOnEveryDrivenTrack) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  LogSink sink;
  control::ControlUnit unit(setup, clockTestOptions(sink));
  const auto ramp = jointRamp(setup, kTrack, setup.track(kTrack).home, kJoint, 10.0 * kDeg, 0.2, 0.00711);
  EXPECT_THROW(unit.play(ramp), std::invalid_argument) << "no robot on the track";
  EXPECT_THROW(unit.play(nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace aramis::test
