// The online cycle of thesis 3.4.1 and snap mode of 3.4.2 driven headless at 1 kHz
// on the default set-up: tips follow the scaled stylus, the tremor is removed,
// nothing moves while declutched, clutch-in only within the threshold, the
// emergency stop freezes every command, collisions are never commanded, and
// measured forces come back with the chosen amplification.
#include "aramis/teleop/teleop_session.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>

#include "signal_fit.hpp"
#include "teleop_test_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;
using kinematics::Transform;
using kinematics::Vector3;

namespace {

using test::defaultSetup;
using test::kRate;

// Runs the session from t0 to t1 at 1 kHz; `input` fills the console state of each cycle.
struct Driver {
  TeleopSession& session;
  double t = 0.0;
  std::function<void(ConsoleInput&)> input = [](ConsoleInput&) {};
  std::function<void(const TeleopOutput&)> observe = [](const TeleopOutput&) {};
  void runUntil(double t1) {
    for (; t < t1 - 1e-12; t += 1.0 / kRate) {
      ConsoleInput in;
      in.t_s = t;
      input(in);
      observe(session.step(in));
    }
  }
};

Transform stylusAt(const Vector3& p) { return kinematics::translation(p); }

// Moves in, then presses startstop; `connected_at` (if given) is set to the time of the press.
void moveInAndConnect(TeleopSession& s, Driver& d, double* connected_at = nullptr) {
  s.start(d.t);
  d.runUntil(d.t + s.program().move_in_s + 0.01);
  ASSERT_EQ(s.phase(), SessionPhase::Ready);
  if (connected_at) *connected_at = d.t;
  auto previous = d.input;
  d.input = [previous](ConsoleInput& in) {
    previous(in);
    in.pedals[kStartStop] = true;
  };
  d.runUntil(d.t + 0.002);
  d.input = previous;
  ASSERT_EQ(s.phase(), SessionPhase::Operating);
}

}  // namespace

TEST(TeleopSession, MovesInThenTipsFollowTheScaledStylus) {
  const Program program = Program::loadNamed("two-arms-manual");
  TeleopSession s(defaultSetup(), program, kRate);
  for (int id = 1; id <= 4; ++id) {
    const Transform r = s.retractedTip(id);
    const Vector3 port = defaultSetup().track(id).port_mm;
    EXPECT_NEAR((r.translation() - port).norm(), s.retractDepthMm(), 1e-9);
  }
  Driver d{s};
  double t_connect = 1e9;  // the stylus rests at the origin of P until the masters are connected
  auto stylus = [&](double t) {
    const double u = std::max(0.0, t - t_connect);
    return Vector3(20.0 * std::sin(2 * kinematics::kPi * 0.5 * u), 10.0 * std::sin(2 * kinematics::kPi * 0.3 * u),
                   5.0 * u);
  };
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylusAt(stylus(in.t_s)), false};
    in.masters[1] = {true, stylusAt(-stylus(in.t_s)), false};
  };
  moveInAndConnect(s, d, &t_connect);
  for (int id = 1; id <= 4; ++id)
    EXPECT_LT(
        (s.last().tracks[static_cast<std::size_t>(id - 1)].basis_T_tip.translation() - s.initialTip(id).translation())
            .norm(),
        1e-6);
  const Vector3 tip0 = s.initialTip(1).translation();
  const Vector3 stylus0 = Vector3::Zero();
  std::vector<double> errors;
  d.observe = [&](const TeleopOutput& out) {
    if (out.t_s < t_connect + 0.5) return;  // steady state
    const Vector3 expected =
        tip0 + program.mapping.motion_scale * program.mapping.basis_R_phantom * (stylus(out.t_s) - stylus0);
    errors.push_back((out.tracks[0].basis_T_tip.translation() - expected).norm());
    const kinematics::ArmKinematics k = defaultSetup().track(1).kinematics();
    ASSERT_LT((k.tipPose(out.tracks[0].joints).translation() - out.tracks[0].basis_T_tip.translation()).norm(), 1e-6)
        << "the joints reach the commanded tip";
    ASSERT_TRUE(out.tracks[0].driven);
  };
  const double t_start = d.t;
  d.runUntil(t_start + 4.0);
  ASSERT_FALSE(errors.empty());
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() * 99 / 100], 0.5) << "p99 tracking error (mm)";
}

TEST(TeleopSession, TremorOfTheStylusDoesNotReachTheTip) {
  TeleopSession s(defaultSetup(), Program::loadNamed("two-arms-manual"), kRate);
  Driver d{s};
  auto motion = [](double t) { return 20.0 * std::sin(2 * kinematics::kPi * 1.0 * t); };
  auto tremor = [](double t) { return 0.4 * std::sin(2 * kinematics::kPi * 10.0 * t + 0.3); };
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylusAt(Vector3(0, 0, motion(in.t_s) + tremor(in.t_s))), false};
  };
  moveInAndConnect(s, d);
  std::vector<double> t, z;
  const double t0 = d.t;
  d.observe = [&](const TeleopOutput& out) {
    if (out.t_s < t0 + 3.0) return;
    t.push_back(out.t_s);
    z.push_back(out.tracks[0].basis_T_tip.translation().x());  // z_P maps to -x_0
  };
  d.runUntil(t0 + 7.0);
  const auto c = aramis::test::fitSinusoids(t, z, {1.0, 10.0});
  const double scale = 0.5;
  EXPECT_LT(aramis::test::decibels(c[1].amplitude / (0.4 * scale)), -20.0);
  EXPECT_GT(aramis::test::decibels(c[0].amplitude / (20.0 * scale)), -1.0);
}

TEST(TeleopSession, NoInstrumentMotionWhileDeclutched) {
  TeleopSession s(defaultSetup(), Program::loadNamed("two-arms-manual"), kRate);
  Driver d{s};
  bool clutch = false;
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylusAt(Vector3(15.0 * std::sin(3.0 * in.t_s), 0, 0)), false};
    in.pedals[kClutch] = clutch;
  };
  moveInAndConnect(s, d);
  d.runUntil(d.t + 0.5);
  clutch = true;
  d.runUntil(d.t + 0.01);
  ASSERT_EQ(s.last().snap[0], SnapState::Declutched);
  const Transform held = s.last().tracks[0].basis_T_tip;
  d.observe = [&](const TeleopOutput& out) {
    ASSERT_LT((out.tracks[0].basis_T_tip.translation() - held.translation()).norm(), 1e-9);
    ASSERT_FALSE(out.tracks[0].driven);
  };
  d.runUntil(d.t + 1.5);
}

TEST(TeleopSession, SnapSwitchReturnsTheManipulatorAndClutchesInOnlyWhenAligned) {
  Program program = Program::loadNamed("four-arms-snap");
  program.snap.align_speed_rad_s = 0.0;  // the thesis' snap mode: the operator alone aligns
  TeleopSession s(defaultSetup(), program, kRate);
  Driver d{s};
  bool clutch = false;
  Transform stylus = Transform::Identity();
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylus, false};
    in.pedals[kClutch] = clutch;
  };
  moveInAndConnect(s, d);
  for (bool level : {true, false, true, false}) {  // declutch, then select the next manipulator
    clutch = level;
    d.runUntil(d.t + 0.01);
  }
  ASSERT_EQ(s.last().snap[0], SnapState::Returning);
  d.runUntil(d.t + program.move_in_s + 0.05);
  ASSERT_EQ(s.last().snap[0], SnapState::Aligning);
  EXPECT_LT((s.last().tracks[2].basis_T_tip.translation() - s.initialTip(3).translation()).norm(), 1e-6);
  // The stylus is far from the instrument's orientation: no clutch-in, however long.
  const double error = s.last().alignment_error_rad[0];
  ASSERT_GT(error, program.snap.align_threshold_rad);
  d.runUntil(d.t + 0.5);
  EXPECT_EQ(s.last().snap[0], SnapState::Aligning);
  // Turn the stylus onto the instrument's orientation step by step: clutch-in exactly below the threshold.
  // The cue compares the stylus as held (R_P R Ry, whatever reset the connection made) with the instrument.
  const kinematics::Matrix3 rp = program.mapping.basis_R_phantom, ry = stylusToInstrumentRotation();
  const kinematics::Matrix3 target = rp.transpose() * s.initialTip(3).linear() * ry.transpose();
  const double expected_error = kinematics::Quaternion(rp * stylus.linear() * ry)
                                    .angularDistance(kinematics::Quaternion(s.initialTip(3).linear()));
  EXPECT_NEAR(error, expected_error, 1e-9);
  const kinematics::Quaternion q0(stylus.linear()), q1(target);
  bool engaged = false;
  for (int i = 0; i <= 100 && !engaged; ++i) {
    stylus.linear() = q0.slerp(i / 100.0, q1).toRotationMatrix();
    d.runUntil(d.t + 0.002);
    engaged = s.last().snap[0] == SnapState::Engaged;
    if (engaged) {
      EXPECT_LT(s.last().alignment_error_rad[0], program.snap.align_threshold_rad);
    }
  }
  ASSERT_TRUE(engaged);
  stylus.translation() = Vector3(10, 0, 0);
  d.runUntil(d.t + 0.5);
  EXPECT_TRUE(s.last().tracks[2].driven) << "the right master now drives the assistant";
  EXPECT_FALSE(s.last().tracks[0].driven);
}

TEST(TeleopSession, EmergencyStopFreezesEveryCommand) {
  TeleopSession s(defaultSetup(), Program::loadNamed("two-arms-manual"), kRate);
  Driver d{s};
  bool estop = false;
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylusAt(Vector3(10.0 * std::sin(5.0 * in.t_s), 0, 0)), false};
    in.pedals[kEstop] = estop;
  };
  moveInAndConnect(s, d);
  d.runUntil(d.t + 0.3);
  estop = true;
  d.runUntil(d.t + 0.001);
  ASSERT_TRUE(s.last().flags.estop);
  ASSERT_EQ(s.phase(), SessionPhase::Stopped);
  const auto frozen = s.last().tracks;
  estop = false;
  d.observe = [&](const TeleopOutput& out) {
    for (std::size_t i = 0; i < frozen.size(); ++i) ASSERT_EQ(out.tracks[i].joints.robot, frozen[i].joints.robot);
    ASSERT_EQ(out.phase, SessionPhase::Stopped);
  };
  d.runUntil(d.t + 0.5);
}

TEST(TeleopSession, NeverCommandsACollision) {
  TeleopSession s(defaultSetup(), Program::loadNamed("two-arms-manual"), kRate);
  collision::SetUpCollisionModel reference(defaultSetup());
  Driver d{s};
  // Drive the right tip towards the left one and beyond: the stylus moves along +z_P = -x_0.
  d.input = [&](ConsoleInput& in) { in.masters[0] = {true, stylusAt(Vector3(0, 0, 40.0 * in.t_s)), false}; };
  moveInAndConnect(s, d);
  bool blocked = false;
  d.observe = [&](const TeleopOutput& out) {
    collision::TrackJoints j{};
    for (std::size_t i = 0; i < j.size(); ++i) j[i] = out.tracks[i].joints;
    ASSERT_FALSE(reference.collides(j)) << "at t = " << out.t_s;
    blocked = blocked || out.flags.collision_blocked;
  };
  d.runUntil(d.t + 6.0);
  EXPECT_TRUE(blocked) << "the drive does reach the other instrument";
}

TEST(TeleopSession, MeasuredForcesComeBackAmplified) {
  Program program = Program::loadNamed("two-arms-camera-follow");
  ASSERT_EQ(program.force_feedback.amplification, 2.0);
  TeleopSession s(defaultSetup(), program, kRate);
  Driver d{s};
  const Vector3 gauge(0.4, -0.3, 0.2);
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, Transform::Identity(), false};
    in.gauge_force_n[0] = gauge;
  };
  moveInAndConnect(s, d);
  d.runUntil(d.t + program.force_feedback.fade_in_s + 0.1);
  EXPECT_NEAR(s.last().master_force_n[0].norm(), 2.0 * gauge.norm(), 1e-9);
  s.setForceFeedback(false);
  d.runUntil(d.t + 0.01);
  EXPECT_EQ(s.last().master_force_n[0], Vector3::Zero());
}

TEST(TeleopSession, StartStopRetractsAlongTheShafts) {
  TeleopSession s(defaultSetup(), Program::loadNamed("two-arms-manual"), kRate);
  Driver d{s};
  bool startstop = false;
  d.input = [&](ConsoleInput& in) {
    in.masters[0] = {true, stylusAt(Vector3(5, 5, 5)), false};
    in.pedals[kStartStop] = startstop;
  };
  moveInAndConnect(s, d);
  d.runUntil(d.t + 0.3);
  const Transform before = s.last().tracks[0].basis_T_tip;
  startstop = true;
  d.runUntil(d.t + 0.002);
  ASSERT_EQ(s.phase(), SessionPhase::Retracting);
  startstop = false;
  d.runUntil(d.t + s.program().move_in_s + 0.05);
  ASSERT_EQ(s.phase(), SessionPhase::Idle);
  const Vector3 port = defaultSetup().track(1).port_mm;
  const Vector3 after = s.last().tracks[0].basis_T_tip.translation();
  EXPECT_NEAR((after - port).norm(), s.retractDepthMm(), 1e-6);
  EXPECT_LT(((after - port).normalized() - (before.translation() - port).normalized()).norm(), 1e-9)
      << "out along the same shaft line";
}
