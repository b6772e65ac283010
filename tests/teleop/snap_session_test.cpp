// Snap mode in the running session (thesis 3.4.2, docs/teleop.md "Snap mode"): over random stylus poses, held
// still or turning, every switch to the next manipulator completes within a bound (return, then the instrument's
// wrist turns towards the stylus at the program's align speed), clutches in only below the program's threshold,
// and the cue is the true angle between the stylus as held and the instrument as the robots' joints place it.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "aramis/teleop/teleop_session.hpp"
#include "teleop_test_support.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::teleop;

namespace {

using test::defaultSetup;
using test::kRate;

// The stylus of the right master over time, and the pedals.
struct SnapConsole {
  std::function<kinematics::Transform(double)> stylus = [](double) { return kinematics::Transform::Identity(); };
  bool clutch = false, snap = false, startstop = false;
};

class SnapRun {
 public:
  SnapRun(const Program& program) : program_(program), session_(defaultSetup(), program_, kRate) {}

  void moveInAndConnect() {
    session_.start(t_);
    run(program_.move_in_s + 0.01);
    ASSERT_EQ(session_.phase(), SessionPhase::Ready);
    console.startstop = true;
    run(0.002);
    console.startstop = false;
    ASSERT_EQ(session_.phase(), SessionPhase::Operating);
  }
  // Runs for `seconds`; `each` sees every cycle's output with the stylus of that cycle.
  void run(double seconds, const std::function<bool(const TeleopOutput&, const kinematics::Transform&)>& each = {}) {
    const double end = t_ + seconds;
    for (; t_ < end - 1e-12; t_ += 1.0 / kRate) {
      ConsoleInput in;
      in.t_s = t_;
      const kinematics::Transform stylus = console.stylus(t_);
      in.masters[0] = {true, stylus, false};
      in.pedals[kClutch] = console.clutch;
      in.pedals[kSnap] = console.snap;
      in.pedals[kStartStop] = console.startstop;
      const TeleopOutput& out = session_.step(in);
      if (each && !each(out, stylus)) return;
    }
  }
  double time() const { return t_; }
  TeleopSession& session() { return session_; }
  SnapConsole console;

 private:
  Program program_;
  TeleopSession session_;
  double t_ = 0.0;
};

// The angle between the stylus as held (0_P R * R * Ry(-90)) and track `id`'s instrument where its joints put it.
double trueError(const Program& p, const kinematics::Transform& stylus, const TeleopOutput& out, int id) {
  const kinematics::ArmKinematics k = defaultSetup().track(id).kinematics();
  const kinematics::Matrix3 held = p.mapping.basis_R_phantom * stylus.linear() * stylusToInstrumentRotation();
  const kinematics::Matrix3 tip = k.tipPose(out.tracks[static_cast<std::size_t>(id - 1)].joints).linear();
  return kinematics::Quaternion(held).angularDistance(kinematics::Quaternion(tip));
}

// A stylus orientation whose held orientation lies `angle` from the instrument orientation `tip`.
kinematics::Matrix3 stylusNear(const Program& p, const kinematics::Matrix3& tip, const kinematics::Vector3& axis,
                               double angle) {
  const kinematics::Matrix3 held = tip * Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return p.mapping.basis_R_phantom.transpose() * held * stylusToInstrumentRotation().transpose();
}

struct SwitchCase {
  kinematics::Matrix3 rest;        // stylus orientation at the switch
  kinematics::Vector3 turn_axis;   // stylus axis of turning (frame P)
  double turn_rad_s = 0.0;         // 0: at rest
  kinematics::Vector3 drift_mm_s;  // stylus translation speed
  bool snap_pedal = false;         // the snap pedal, else declutch + clutch
};

}  // namespace

TEST(SnapSession, EverySwitchCompletesInBoundedTimeAndClutchesInBelowTheThreshold) {
  const Program program = Program::loadNamed("four-arms-snap");
  ASSERT_GT(program.snap.align_speed_rad_s, 0.0);
  aramis::test::Random rnd(1903);
  const kinematics::Matrix3 tip3 = TeleopSession(defaultSetup(), program, kRate).initialTip(3).linear();
  const double bound_s = program.move_in_s + kinematics::kPi / program.snap.align_speed_rad_s + 0.5;
  for (int c = 0; c < 24; ++c) {
    SwitchCase sc;
    sc.rest = stylusNear(program, tip3, rnd.unitVector(), rnd.uniform(0.0, kinematics::deg2rad(60.0)));
    sc.turn_axis = rnd.unitVector();
    sc.turn_rad_s = c % 2 == 0 ? 0.0 : rnd.uniform(0.05, 0.3);  // in motion: slower than the align speed
    sc.drift_mm_s =
        c % 2 == 0 ? kinematics::Vector3::Zero() : kinematics::Vector3(rnd.uniform(-5, 5), rnd.uniform(-5, 5), 0.0);
    sc.snap_pedal = c % 3 == 0;
    SCOPED_TRACE("case " + std::to_string(c) + (sc.turn_rad_s > 0 ? " (stylus moving)" : " (stylus at rest)"));
    SnapRun r(program);
    r.moveInAndConnect();
    const double t_switch = r.time();
    r.console.stylus = [&](double t) {
      const double u = std::max(0.0, t - t_switch);
      kinematics::Transform s = kinematics::translation(sc.drift_mm_s * u);
      s.linear() = Eigen::AngleAxisd(sc.turn_rad_s * u, sc.turn_axis).toRotationMatrix() * sc.rest;
      return s;
    };
    if (sc.snap_pedal) {
      r.console.snap = true;
      r.run(0.01);
      r.console.snap = false;
    } else {
      for (bool level : {true, false, true, false}) {
        r.console.clutch = level;
        r.run(0.01);
      }
    }
    ASSERT_EQ(r.session().last().master_track[0], 3);
    double engaged_at = -1.0;
    r.run(bound_s, [&](const TeleopOutput& out, const kinematics::Transform& stylus) {
      EXPECT_NEAR(out.alignment_error_rad[0], trueError(program, stylus, out, 3), 1e-6) << "the cue is the truth";
      if (out.snap[0] != SnapState::Engaged) return true;
      EXPECT_LT(out.alignment_error_rad[0], program.snap.align_threshold_rad);
      engaged_at = out.t_s;
      return false;
    });
    const TeleopOutput& last = r.session().last();
    ASSERT_GE(engaged_at, 0.0) << "no clutch-in within " << bound_s << " s: " << toString(last.snap[0]) << ", error "
                               << kinematics::rad2deg(last.alignment_error_rad[0]) << " deg, instrument joints "
                               << kinematics::rad2deg(last.tracks[2].joints.instrument.yaw_rad) << "/"
                               << kinematics::rad2deg(last.tracks[2].joints.instrument.pitch_rad) << "/"
                               << kinematics::rad2deg(last.tracks[2].joints.instrument.roll_rad) << ", blocked "
                               << last.flags.collision_blocked;
    r.console.stylus = [&](double t) {
      return kinematics::translation(kinematics::Vector3(0, 0, 10.0 * (t - engaged_at)));
    };
    r.run(0.3);
    EXPECT_TRUE(r.session().last().tracks[2].driven) << "the master drives the assistant after the switch";
    EXPECT_FALSE(r.session().last().tracks[0].driven);
  }
}

TEST(SnapSession, NoClutchInWhileTheErrorIsAboveTheThreshold) {
  Program program = Program::loadNamed("four-arms-snap");
  program.snap.align_speed_rad_s = kinematics::deg2rad(20.0);
  const kinematics::Matrix3 tip3 = TeleopSession(defaultSetup(), program, kRate).initialTip(3).linear();
  SnapRun r(program);
  r.console.stylus = [&](double) {
    kinematics::Transform s = kinematics::Transform::Identity();
    s.linear() = stylusNear(program, tip3, kinematics::Vector3::UnitY(), kinematics::deg2rad(45.0));
    return s;
  };
  r.moveInAndConnect();
  r.console.snap = true;
  r.run(0.01);
  r.console.snap = false;
  bool engaged = false;
  double last_error = kinematics::kPi;
  r.run(program.move_in_s + 3.0, [&](const TeleopOutput& out, const kinematics::Transform&) {
    if (out.snap[0] == SnapState::Aligning) {
      EXPECT_LE(out.alignment_error_rad[0], last_error + 1e-9) << "the instrument turns towards the stylus";
      last_error = out.alignment_error_rad[0];
    }
    if (out.snap[0] == SnapState::Engaged) {
      engaged = true;
      EXPECT_LT(last_error, program.snap.align_threshold_rad + kinematics::deg2rad(20.0) / kRate + 1e-9);
      return false;
    }
    return true;
  });
  EXPECT_TRUE(engaged);
}

TEST(SnapSession, TheSnapPedalIsAProgramRole) {
  const Program program = Program::loadNamed("four-arms-snap");
  EXPECT_EQ(program.pedal("snap"), "snap");
  for (int r = 0; r < kPedalRoles; ++r) EXPECT_EQ(pedalRole(toString(static_cast<PedalRole>(r))), r);
  EXPECT_FALSE(pedalRole("brake"));
}
