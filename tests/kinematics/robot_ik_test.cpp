// Property tests of the closed-form robot IK (thesis A.3/A.4) over random cases,
// against FK and against Orocos KDL (independent FK and numeric LMA IK).
#include "aramis/kinematics/robot_ik.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "aramis/model/robot_description.hpp"
#include "kdl_reference.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;
using aramis::test::kAngleTolRad;
using aramis::test::kPositionTolMm;
using aramis::test::kPropertyCases;

namespace {

class RobotIk : public ::testing::TestWithParam<std::string> {
 protected:
  model::RobotDescription robot = model::RobotDescription::loadNamed(GetParam());
  SphericalWristIk ik{robot.chain};
};

double jointDistance(const Joints& a, const Joints& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_P(RobotIk, EveryBranchReproducesThePoseAndTheTrueJointsAreAmongThem) {
  aramis::test::Random rnd(10);
  IkSolutions all;
  int total_solutions = 0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const Joints q = rnd.jointsWithin(robot.chain);
    const Transform pose = robot.chain.forward(q);
    ASSERT_EQ(ik.solveAll(pose, all), IkStatus::Ok) << "case " << i << " q=" << q.transpose();
    double nearest = 1e9;
    for (const IkSolution& s : all) {
      ASSERT_TRUE(robot.chain.withinLimits(s.q, 1e-9)) << s.q.transpose();
      const PoseError e = poseError(robot.chain.forward(s.q), pose);
      ASSERT_LT(e.position_mm, kPositionTolMm) << "case " << i;
      ASSERT_LT(e.orientation_rad, kAngleTolRad) << "case " << i;
      nearest = std::min(nearest, jointDistance(s.q, q));
    }
    total_solutions += all.size();
    // The joints that produced the pose are one of the returned solutions (away
    // from the measure-zero wrist singularity where only q4+q6 is determined).
    ASSERT_LT(nearest, 1e-6) << "case " << i << " q=" << q.transpose();
  }
  RecordProperty("mean_solutions", std::to_string(total_solutions / kPropertyCases));
}

TEST_P(RobotIk, NearestBranchFollowsAContinuousPath) {
  aramis::test::Random rnd(11);
  int tracked = 0;
  for (int path = 0; path < 400; ++path) {
    Joints q = rnd.jointsWithin(robot.chain, 0.3);
    // Steps of a control cycle: at most ~0.03 rad per joint (4.6 rad/s x 7 ms).
    Joints dir;
    for (int j = 0; j < kRobotDof; ++j) dir[j] = rnd.uniform(-0.6, 0.6) / 400.0;
    bool near_singular = false;
    for (int step = 0; step <= 400 && !near_singular; ++step) {
      const Joints p = q + step * dir;
      near_singular = ik.singularityDistance(p) < 0.02 || !robot.chain.withinLimits(p);
    }
    if (near_singular) continue;  // two branches meet there (or a limit ends the path)
    ++tracked;
    Joints current = q;
    for (int step = 0; step < 400; ++step) {
      q += dir;
      const IkResult r = ik.solveNearest(robot.chain.forward(q), current);
      ASSERT_TRUE(r.ok()) << r.message;
      ASSERT_LT(jointDistance(r.q, q), 1e-6) << "path " << path << " step " << step;
      ASSERT_TRUE(r.branch == ik.classify(q));
      current = r.q;
    }
  }
  EXPECT_GT(tracked, 200);
}

TEST_P(RobotIk, UnreachablePoseIsAnErrorWithAMessage) {
  const Transform far = translation(Vector3(5000.0, 0.0, 0.0));
  const IkResult r = ik.solveNearest(far, robot.home);
  EXPECT_EQ(r.status, IkStatus::Unreachable);
  EXPECT_NE(r.message.find("reaches"), std::string::npos) << r.message;
  EXPECT_TRUE(r.q.allFinite());
}

TEST_P(RobotIk, NonFinitePoseIsRejected) {
  Transform bad = robot.chain.forward(robot.home);
  bad(0, 3) = std::nan("");
  EXPECT_EQ(ik.solveNearest(bad, robot.home).status, IkStatus::InvalidInput);
  Transform skew = robot.chain.forward(robot.home);
  skew.linear() *= 1.1;
  EXPECT_EQ(ik.solveNearest(skew, robot.home).status, IkStatus::InvalidInput);
}

TEST_P(RobotIk, OutOfLimitRequestsNeverReturnAnOutOfLimitBranch) {
  aramis::test::Random rnd(12);
  int refused = 0;
  IkSolutions all;
  for (int i = 0; i < kPropertyCases; ++i) {
    // Joints drawn beyond the limits: any answer must still be within limits.
    Joints q = rnd.jointsWithin(robot.chain);
    const int j = static_cast<int>(rnd.uniform(0.0, 5.999));
    q[j] = robot.chain.limits(j).max_rad + rnd.uniform(0.05, 0.5);
    const Transform pose = robot.chain.forward(q);
    const IkStatus s = ik.solveAll(pose, all);
    if (s == IkStatus::OutOfLimits) {
      ++refused;
      const IkResult r = ik.solveNearest(pose, q);
      EXPECT_NE(r.message.find("limits"), std::string::npos) << r.message;
    }
    for (const IkSolution& sol : all) {
      ASSERT_TRUE(robot.chain.withinLimits(sol.q, 1e-9));
      ASSERT_LT(poseError(robot.chain.forward(sol.q), pose).position_mm, kPositionTolMm);
    }
  }
  EXPECT_GT(refused, 0);
}

TEST_P(RobotIk, ForwardKinematicsAgreesWithKdl) {
  const KDL::Chain chain = aramis::test::kdlChain(robot.chain);
  KDL::ChainFkSolverPos_recursive fk(chain);
  aramis::test::Random rnd(13);
  for (int i = 0; i < kPropertyCases; ++i) {
    const Joints q = rnd.jointsWithin(robot.chain);
    KDL::Frame f;
    ASSERT_GE(fk.JntToCart(aramis::test::toKdl(q), f), 0);
    const PoseError e = poseError(aramis::test::fromKdl(f), robot.chain.forward(q));
    ASSERT_LT(e.position_mm, 1e-9);
    ASSERT_LT(e.orientation_rad, 1e-12);
  }
}

TEST_P(RobotIk, ClosedFormAgreesWithKdlNumericSolver) {
  const KDL::Chain chain = aramis::test::kdlChain(robot.chain);
  KDL::ChainIkSolverPos_LMA lma(chain, 1e-12, 1000, 1e-15);
  aramis::test::Random rnd(14);
  int compared = 0;
  double worst = 0.0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const Joints q = rnd.jointsWithin(robot.chain, 0.05);
    Joints seed = q;
    for (int j = 0; j < kRobotDof; ++j) seed[j] += rnd.uniform(-0.15, 0.15);
    const Transform pose = robot.chain.forward(q);
    KDL::JntArray out(kRobotDof);
    // The return code reports "increment too small" even after convergence: judge by the residual.
    lma.CartToJnt(aramis::test::toKdl(seed), aramis::test::toKdl(pose), out);
    Joints numeric = aramis::test::fromKdl(out);
    const PoseError residual = poseError(robot.chain.forward(numeric), pose);
    // LMA stops near 1e-7 rad in orientation; accept what it calls converged.
    if (residual.position_mm > 1e-6 || residual.orientation_rad > 1e-6) continue;
    ++compared;
    // Bring the numeric answer into the controller's range, then the closed form
    // must contain it.
    for (int j = 0; j < kRobotDof; ++j) {
      numeric[j] = wrapAngle(numeric[j]);
      if (!robot.chain.limits(j).contains(numeric[j])) numeric[j] += numeric[j] < 0 ? 2 * kPi : -2 * kPi;
    }
    if (!robot.chain.withinLimits(numeric)) continue;
    // Within 0.01 of a singularity the numeric joints drift along the null space.
    if (ik.singularityDistance(numeric) < 0.01) continue;
    const IkResult r = ik.solveNearest(pose, numeric);
    ASSERT_TRUE(r.ok()) << r.message;
    // The same branch: KDL's joints are only as exact as its residual allows
    // (amplified near singularities), branches lie at least ~0.1 rad apart.
    ASSERT_LT(jointDistance(r.q, numeric), 1e-3) << "case " << i;
    worst = std::max(worst, jointDistance(r.q, numeric));
  }
  EXPECT_GT(compared, kPropertyCases * 9 / 10);
  RecordProperty("worst_joint_difference_rad", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(Robots, RobotIk, ::testing::Values("melfa6sl", "kr6"));

TEST(MelfaTables, ModifiedTableOfThesisEqualsStandardTableOfHardwareNotes) {
  const model::RobotDescription melfa = model::RobotDescription::loadNamed("melfa6sl");
  std::array<DhRow, kRobotDof> standard{};
  const double d[] = {350, 0, 0, 425, 0, 85}, a[] = {85, 380, 100, 0, 0, 0}, alpha[] = {-90, 0, -90, 90, 90, 0},
               off[] = {0, -90, -90, 0, 180, 0};
  for (std::size_t i = 0; i < 6; ++i) {
    standard[i] = {a[i], deg2rad(alpha[i]), d[i], deg2rad(off[i]), 1.0, melfa.chain.limits(static_cast<int>(i))};
  }
  const DhChain reference(DhConvention::Standard, standard);
  aramis::test::Random rnd(15);
  for (int i = 0; i < 1000; ++i) {
    const Joints q = rnd.jointsWithin(melfa.chain);
    ASSERT_LT(poseError(melfa.chain.forward(q), reference.forward(q)).position_mm, 1e-9);
  }
}

TEST(KukaBranch, PreferredBranchOfThesisA3IsSelectable) {
  const model::RobotDescription kr6 = model::RobotDescription::loadNamed("kr6");
  const SphericalWristIk ik(kr6.chain);
  aramis::test::Random rnd(16);
  int found = 0;
  for (int i = 0; i < 1000; ++i) {
    const Transform pose = kr6.chain.forward(rnd.jointsWithin(kr6.chain));
    const IkResult r = ik.solveBranch(pose, kr6.preferred_branch, kr6.home);
    if (!r.ok()) continue;
    ++found;
    EXPECT_TRUE(r.branch == kr6.preferred_branch);
    EXPECT_LT(poseError(kr6.chain.forward(r.q), pose).position_mm, kPositionTolMm);
  }
  EXPECT_GT(found, 100);
}
