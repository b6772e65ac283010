// The checks of thesis 3.4.4 on the default set-up: reachable, slow plans pass and their joint trajectory
// realises the sampled poses (forward kinematics); a too-fast plan is refused naming its segment, and the extra
// time it suggests, once applied, makes it pass; a plan that drives a tip into another track's instrument is
// refused naming the parts; an unreachable plan is refused; the executor refuses every refused plan.
#include "aramis/trajectory/plan_checker.hpp"

#include <gtest/gtest.h>

#include "aramis/trajectory/trajectory_executor.hpp"
#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

const aramis::model::SetUp& defaultSetUp() {
  static const aramis::model::SetUp s = model::SetUp::loadNamed("default");
  return s;
}

PlanChecker makeChecker() { return PlanChecker(defaultSetUp(), PlanningConfig::loadNamed("default")); }

KeyFrameProgram single(const KeyFramePlan& p) { return KeyFrameProgram{{p}}; }

std::string allProblems(const PlanCheck& c) {
  std::string s;
  for (const std::string& p : c.problems()) s += p + "\n";
  return s;
}

// A plan of the track whose segment `fast` covers at least 20 mm in `duration_s`.
KeyFramePlan planWithFastSegment(test::Random& rnd, const model::Track& track, Interpolation in, Mode m,
                                 std::size_t fast, double duration_s) {
  for (;;) {
    KeyFramePlan plan = test::reachablePlan(rnd, track, test::homeTip(track), 4, in, m);
    const auto& kf = plan.keyframes;
    if ((kf[fast + 1].pose.position_mm - kf[fast].pose.position_mm).norm() < 20.0) continue;
    plan.stretchSegment(fast, duration_s - (kf[fast + 1].t - kf[fast].t));
    return plan;
  }
}

}  // namespace

TEST(PlanChecker, ReachableSlowPlansPassAndTheirJointsRealiseThePoses) {
  test::Random rnd(81);
  PlanChecker checker = makeChecker();
  const aramis::model::SetUp& setup = defaultSetUp();
  int cases = 0;
  for (const Interpolation in : test::kInterpolations)
    for (const Mode m : test::kModes)
      for (const model::Track& track : setup.tracks) {
        for (int c = 0; c < 3; ++c, ++cases) {
          // The camera pivots in its port with a long lever to its elbow, which rests 23 mm from the
          // neighbouring elbows at home: it gets small moves only.
          const double radius = track.instrument.has_wrist ? 12.0 : 4.0;
          const KeyFramePlan plan = test::reachablePlan(rnd, track, test::homeTip(track), 3 + c, in, m, radius);
          const PlanCheck check = checker.check(single(plan));
          ASSERT_TRUE(check.ok()) << "track " << track.id << " case " << c << "\n" << allProblems(check);
          ASSERT_EQ(check.segments.size(), plan.segments());
          ASSERT_NEAR(check.cycle_s, track.robot.controller_cycle_s, 1e-15);
          const JointTrajectory joints(check);
          ASSERT_EQ(joints.cycles(), check.times.size());
          const kinematics::ArmKinematics arm = track.kinematics();
          const TrackSamples* ts = check.track(track.id);
          ASSERT_TRUE(ts && ts->planned);
          Setpoints sp;
          for (std::size_t k = 0; k < joints.cycles(); k += 7) {
            ASSERT_TRUE(joints.setpoint(k, sp));
            ASSERT_TRUE(sp.active[static_cast<std::size_t>(track.id - 1)]);
            const kinematics::Transform fk = arm.tipPose(sp.joints[static_cast<std::size_t>(track.id - 1)]);
            const kinematics::PoseError e = kinematics::poseError(fk, ts->poses[k].transform());
            ASSERT_LT(e.position_mm, 1e-6) << "sample " << k;
            ASSERT_LT(e.orientation_rad, 1e-8) << "sample " << k;
            ASSERT_TRUE(setup.track(track.id).robot.chain.withinLimits(
                sp.joints[static_cast<std::size_t>(track.id - 1)].robot));
          }
          ASSERT_FALSE(joints.setpoint(joints.cycles(), sp));
        }
      }
  EXPECT_EQ(cases, 48);
}

TEST(PlanChecker, TooFastPlanIsRefusedNamingItsSegmentAndTheSuggestedTimeMakesItPass) {
  test::Random rnd(82);
  PlanChecker checker = makeChecker();
  const model::Track& track = defaultSetUp().track(1);
  for (const Interpolation in : test::kInterpolations)
    for (const Mode m : test::kModes)
      for (int c = 0; c < 4; ++c) {
        const std::size_t fast = static_cast<std::size_t>(c % 3);
        KeyFramePlan plan = planWithFastSegment(rnd, track, in, m, fast, 0.08);
        const PlanCheck check = checker.check(single(plan));
        ASSERT_FALSE(check.ok());
        const SegmentVerdict& v = check.segments[fast];
        ASSERT_EQ(v.problem(), Problem::TooFast) << allProblems(check);
        ASSERT_TRUE(v.time_helps) << v.message();
        ASSERT_GT(v.extra_time_s, 0.0);
        ASSERT_NEAR(v.required_factor, (v.duration() + v.extra_time_s) / v.duration(), 1e-12);
        const std::string msg = v.message();
        const std::string seg = "segment " + std::to_string(fast) + ".." + std::to_string(fast + 1);
        ASSERT_NE(msg.find(seg), std::string::npos) << msg;
        ASSERT_NE(msg.find("extend the time between key-frame"), std::string::npos) << msg;
        ASSERT_NE(check.problems().front().find("segment"), std::string::npos);
        // Apply the suggestions (in stop mode only the fast segment has one; in non-stop mode its neighbours
        // may have small ones too, since they share its key-frames' tangents): the plan passes.
        for (std::size_t i = 0; i < plan.segments(); ++i) {
          if (m == Mode::Stop && i != fast) {
            ASSERT_EQ(check.segments[i].extra_time_s, 0.0);
          }
          plan.stretchSegment(i, check.segments[i].extra_time_s);
        }
        const PlanCheck again = checker.check(single(plan));
        for (const SegmentVerdict& w : again.segments) {
          ASSERT_FALSE(w.tooFast()) << allProblems(again);
        }
        if (m == Mode::Stop) {
          ASSERT_TRUE(again.ok()) << allProblems(again);
        }
        // The suggestion is not wildly generous: 15 % less extra time is still too fast (peak ratio > 1).
        KeyFramePlan less = plan;
        less.stretchSegment(fast, -0.15 * v.extra_time_s);
        if (m == Mode::Stop) {
          ASSERT_TRUE(checker.check(single(less)).segments[fast].tooFast());
        }
      }
}

TEST(PlanChecker, PlanDrivingATipIntoAnotherInstrumentIsRefusedNamingTheParts) {
  const aramis::model::SetUp& setup = defaultSetUp();
  PlanChecker checker = makeChecker();
  const model::Track& right = setup.track(1);
  const model::Track& left = setup.track(2);
  const kinematics::Vector3 s = setup.situs_center_mm;
  test::Random rnd(83);
  for (int c = 0; c < 8; ++c) {
    // The left instrument holds still with its jaws on its port line; the right tip is driven onto the left
    // shaft, 10 to 25 mm behind the left wrist.
    // Both below and behind the situs centre (z < 0), away from the camera, which looks in from z > 0.
    const kinematics::Vector3 left_tip =
        s + kinematics::Vector3(rnd.uniform(-25, -10), rnd.uniform(-10, 0), rnd.uniform(-15, -5));
    const kinematics::Vector3 dir = (left_tip - left.port_mm).normalized();
    const kinematics::Vector3 target = left_tip - (9.0 + rnd.uniform(10.0, 25.0)) * dir;
    const kinematics::Pose left_pose = test::tipPose(left.port_mm, left_tip, 0.0, 0.0, 0.0);
    KeyFramePlan hold{2, Interpolation::Linear, Mode::Stop, {{0.0, left_pose, 0.0, {}}, {4.0, left_pose, 0.0, {}}}};
    const kinematics::Vector3 start =
        s + kinematics::Vector3(rnd.uniform(20, 35), rnd.uniform(-10, 0), rnd.uniform(-15, -5));
    KeyFramePlan drive{1,
                       c % 2 ? Interpolation::Spline : Interpolation::Linear,
                       c % 2 ? Mode::NonStop : Mode::Stop,
                       {{0.0, test::tipPose(right.port_mm, start, 0.0, 0.0, 0.3), 0.0, {}},
                        {3.0, test::tipPose(right.port_mm, target, 0.0, 0.0, 0.3), 1.0, {}}}};
    // Each plan alone is fine.
    ASSERT_TRUE(checker.check(single(hold)).ok());
    const PlanCheck check = checker.check(KeyFrameProgram{{drive, hold}});
    ASSERT_FALSE(check.ok()) << "case " << c;
    const SegmentVerdict& v = check.segments[0];
    ASSERT_EQ(v.track, 1);
    ASSERT_EQ(v.problem(), Problem::Collision) << allProblems(check);
    ASSERT_NE(v.colliding_parts.find("right."), std::string::npos) << v.colliding_parts;
    ASSERT_NE(v.colliding_parts.find("left."), std::string::npos) << v.colliding_parts;
    ASSERT_GT(v.collision_at_s, 0.0);
    ASSERT_LE(v.collision_at_s, 3.0);
    ASSERT_NE(v.message().find("segment 0..1"), std::string::npos);
    ASSERT_NE(v.message().find("collision at t ="), std::string::npos);
    ASSERT_THROW(JointTrajectory{check}, PlanRefused);
  }
}

TEST(PlanChecker, UnreachablePlanIsRefused) {
  const aramis::model::SetUp& setup = defaultSetUp();
  PlanChecker checker = makeChecker();
  test::Random rnd(84);
  for (int c = 0; c < 6; ++c) {
    const model::Track& track = setup.tracks[static_cast<std::size_t>(c % 3)];
    KeyFramePlan plan = test::reachablePlan(rnd, track, test::homeTip(track), 3, Interpolation::Spline,
                                            c % 2 ? Mode::Stop : Mode::NonStop);
    // The last key-frame 450 mm below the situs centre: deeper than the shaft reaches through the port.
    plan.keyframes[2].pose.position_mm = setup.situs_center_mm - kinematics::Vector3(0.0, 450.0, 0.0);
    const PlanCheck check = checker.check(single(plan));
    ASSERT_FALSE(check.ok());
    ASSERT_EQ(check.segments[1].problem(), Problem::Unreachable) << allProblems(check);
    // In stop mode the segments are independent: the first one is fine. (In non-stop mode its tangent already
    // heads for the unreachable key-frame.)
    if (c % 2) {
      ASSERT_TRUE(check.segments[0].ok()) << allProblems(check);
    }
    ASSERT_NE(check.segments[1].message().find("segment 1..2"), std::string::npos);
    ASSERT_NE(check.segments[1].message().find("unreachable"), std::string::npos);
    ASSERT_THROW(JointTrajectory{check}, PlanRefused);
  }
}

// Four key-frames of the right track: 0 -> 1 a slow move, 1 -> 2 a turn of `turn_deg` about `axis` (frame V) in
// `turn_s`, 2 -> 3 a slow move holding the turned orientation. Positions near the documented example pose.
KeyFramePlan turnPlan(test::Random& rnd, Interpolation in, double turn_deg, const kinematics::Vector3& axis,
                      double turn_s) {
  const kinematics::Quaternion q0 = kinematics::Quaternion(0.254, 0.475, -0.398, -0.743).normalized();
  const kinematics::Quaternion q1 =
      q0 * kinematics::Quaternion(Eigen::AngleAxisd(kinematics::deg2rad(turn_deg), axis.normalized()));
  const auto at = [&](double x, double y, double z) {
    return kinematics::Vector3(x + rnd.uniform(-3, 3), y + rnd.uniform(-3, 3), z + rnd.uniform(-3, 3));
  };
  KeyFramePlan plan;
  plan.track = 1;
  plan.interpolation = in;
  plan.mode = Mode::NonStop;
  plan.keyframes = {{0.0, {at(20, 1050, 0), q0}, 0.0, {}},
                    {1.5, {at(30, 1040, 20), q0}, 0.0, {}},
                    {1.5 + turn_s, {at(32, 1040, 20), q1}, 0.0, {}},
                    {3.0 + turn_s, {at(40, 1045, 10), q1}, 0.0, {}}};
  return plan;
}

// A segment that turns the jaws too fast for its time bends its neighbours through the spline's shared tangents:
// the neighbours then fail too (here: unreachable, or a jump of the roll), though each passes between its own
// key-frames. The first problem reported is the segment that fails even alone, and the neighbours' messages say
// where their problem comes from. Straight segments are never induced, and an induced problem always points at a
// failing neighbour.
TEST(PlanChecker, AProblemTheNeighboursSplineTangentsCauseIsBlamedOnTheNeighbour) {
  PlanChecker checker = makeChecker();
  test::Random rnd(85);
  int induced = 0;
  for (int c = 0; c < 8; ++c) {
    const kinematics::Vector3 axis = c % 2 ? kinematics::Vector3::UnitX() : kinematics::Vector3::UnitZ();
    const double deg = c % 2 ? 180.0 : 90.0;
    const double turn_s = rnd.uniform(0.03, 0.08);
    const PlanCheck check = checker.check(single(turnPlan(rnd, Interpolation::Spline, deg, axis, turn_s)));
    ASSERT_FALSE(check.ok());
    ASSERT_FALSE(check.segments[1].ok()) << allProblems(check);
    EXPECT_FALSE(check.segments[1].induced);
    EXPECT_NE(check.problems().front().find("segment 1..2"), std::string::npos) << allProblems(check);
    for (const std::size_t s : {std::size_t{0}, std::size_t{2}}) {
      const SegmentVerdict& v = check.segments[s];
      if (v.ok()) continue;
      EXPECT_TRUE(v.induced) << allProblems(check);
      EXPECT_EQ(v.induced_by, 1U);
      EXPECT_NE(v.message().find("come from segment 1..2"), std::string::npos) << v.message();
      ++induced;
    }
    // Straight lines and slerp: every segment stands alone, nothing is induced.
    const PlanCheck linear = checker.check(single(turnPlan(rnd, Interpolation::Linear, deg, axis, turn_s)));
    for (const SegmentVerdict& v : linear.segments) EXPECT_FALSE(v.induced) << allProblems(linear);
    // Three seconds for the turn: whatever is still wrong, an induced problem always points at a neighbour that
    // fails and is not itself induced.
    const PlanCheck slow = checker.check(single(turnPlan(rnd, Interpolation::Spline, deg, axis, 3.0)));
    for (std::size_t s = 0; s < slow.segments.size(); ++s) {
      const SegmentVerdict& v = slow.segments[s];
      if (!v.induced) continue;
      ASSERT_LT(v.induced_by, slow.segments.size());
      EXPECT_EQ(std::max(s, v.induced_by) - std::min(s, v.induced_by), 1U);
      EXPECT_FALSE(slow.segments[v.induced_by].ok()) << allProblems(slow);
      EXPECT_FALSE(slow.segments[v.induced_by].induced) << allProblems(slow);
    }
  }
  EXPECT_GT(induced, 0) << "no case made a neighbour fail: the test does not exercise the rule";
}

TEST(PlanChecker, CycleAndTracksAreChecked) {
  const aramis::model::SetUp& setup = defaultSetUp();
  PlanChecker checker = makeChecker();
  test::Random rnd(85);
  const KeyFramePlan plan =
      test::reachablePlan(rnd, setup.track(1), test::homeTip(setup.track(1)), 2, Interpolation::Linear, Mode::Stop);
  EXPECT_NEAR(checker.robotCycle(single(plan)), 0.00711, 1e-12);
  EXPECT_THROW(checker.check(single(plan), 0.02), model::ConfigError);  // coarser than the robot cycle
  const PlanCheck fine = checker.check(single(plan), 0.005);
  EXPECT_TRUE(fine.ok());
  EXPECT_NEAR(fine.times[1] - fine.times[0], 0.005, 1e-12);
  // Tracks without a plan stay at their home posture.
  for (const TrackSamples& t : fine.tracks)
    if (!t.planned) {
      EXPECT_EQ(t.joints.front().robot, setup.track(t.track).home);
    }
  EXPECT_EQ(fine.tracks.size(), setup.tracks.size());
}
