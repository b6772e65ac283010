#include "aramis/kinematics/frame.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

using namespace aramis::kinematics;

TEST(Frame, PermutationMapsCoinUpToRobotUp) {
  // A.1: the robot frame has z up where the basis/mounting frame has y up.
  const Transform p = robotFromMountingPermutation();
  EXPECT_TRUE((p.linear() * Vector3::UnitY()).isApprox(Vector3::UnitZ()));
  EXPECT_TRUE((p.linear() * Vector3::UnitZ()).isApprox(Vector3::UnitX()));
  EXPECT_TRUE((p.linear() * Vector3::UnitX()).isApprox(Vector3::UnitY()));
  EXPECT_NEAR(p.linear().determinant(), 1.0, 1e-15);
}

TEST(Frame, BasisRobotRoundTrip) {
  aramis::test::Random rnd(1);
  for (int i = 0; i < 1000; ++i) {
    RobotMounting m;
    m.basis_T_mount = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 2000.0);
    m.displacement = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 5.0);
    const Transform x = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 500.0);
    const PoseError e = poseError(m.toBasis(m.toRobot(x)), x);
    EXPECT_LT(e.position_mm, 1e-9);
    EXPECT_LT(e.orientation_rad, 1e-12);
  }
}

TEST(Frame, RotationAngleAccurateNearZeroAndPi) {
  for (double a : {1e-9, 1e-5, 0.3, 3.0, kPi - 1e-7}) {
    EXPECT_NEAR(rotationAngle(Matrix3::Identity(), rotY(a)), a, 1e-12) << a;
  }
}

TEST(Frame, PoseQuaternionRoundTrip) {
  aramis::test::Random rnd(2);
  for (int i = 0; i < 1000; ++i) {
    const Transform t = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 100.0);
    const Pose p = Pose::fromTransform(t);
    EXPECT_GE(p.orientation.w(), 0.0);
    EXPECT_LT(poseError(p.toTransform(), t).orientation_rad, 1e-12);
  }
}

TEST(Frame, WrapAngleRange) {
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * kPi), 0.0, 1e-12);
  }
}
