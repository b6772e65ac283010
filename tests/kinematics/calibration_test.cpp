// Calibration error model of thesis 3.3.6 (eq. 3.6, 3.7), simulated end to end:
// a displaced robot touches a trihedron on the reference robot's flange, the
// displacement is recovered, and after calibration "what you see in the
// simulation is what you get": IK with the estimate reaches basis poses on the
// truly displaced robot.
#include "aramis/kinematics/calibration.hpp"

#include <gtest/gtest.h>

#include "aramis/model/setup.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;

namespace {

Transform smallDisplacement(aramis::test::Random& rnd) {
  const Matrix3 r = Eigen::AngleAxisd(deg2rad(rnd.uniform(0.0, 1.0)), rnd.unitVector()).toRotationMatrix();
  return makeTransform(r, rnd.unitVector() * rnd.uniform(0.0, 8.0));
}

// The trihedron: its origin and the ends of its three 100 mm arms.
const std::vector<Vector3> kTrihedron = {Vector3::Zero(), Vector3(100, 0, 0), Vector3(0, 100, 0), Vector3(0, 0, 100)};

}  // namespace

TEST(RigidFit, RecoversRandomTransformsExactly) {
  aramis::test::Random rnd(30);
  for (int i = 0; i < 1000; ++i) {
    const Transform t = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 1000.0);
    std::vector<Vector3> b, a;
    for (int k = 0; k < 4 + i % 5; ++k) {
      b.push_back(rnd.unitVector() * rnd.uniform(10.0, 200.0));
      a.push_back(t * b.back());
    }
    const RigidFit fit = fitRigid(a, b);
    ASSERT_TRUE(fit.ok);
    const PoseError e = poseError(fit.a_T_b, t);
    ASSERT_LT(e.position_mm, 1e-8);
    ASSERT_LT(e.orientation_rad, 1e-10);
    ASSERT_LT(fit.rms_mm, 1e-8);
  }
}

TEST(RigidFit, DegenerateInputIsAnError) {
  EXPECT_FALSE(fitRigid({Vector3::Zero(), Vector3::UnitX()}, {Vector3::Zero(), Vector3::UnitX()}).ok);
  const std::vector<Vector3> line = {Vector3::Zero(), Vector3(1, 0, 0), Vector3(2, 0, 0)};
  const RigidFit f = fitRigid(line, line);
  EXPECT_FALSE(f.ok);
  EXPECT_NE(f.message.find("line"), std::string::npos);
}

TEST(Calibration, DisplacementRecoveredAndIkCorrectedAfterCalibration) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& reference = setup.track(1);
  const model::Track& other = setup.track(2);
  const SphericalWristIk ik(other.robot.chain);
  aramis::test::Random rnd(31);
  double worst_after = 0.0;
  for (int trial = 0; trial < 200; ++trial) {
    RobotMounting truth = other.mounting;
    truth.displacement = smallDisplacement(rnd);
    // The trihedron on R1's flange in some posture near home.
    Joints q1 = reference.home;
    for (int j = 0; j < kRobotDof; ++j) q1[j] += rnd.uniform(-0.2, 0.2);
    const Transform basis_T_calib =
        reference.mounting.toBasis(reference.robot.chain.forward(q1)) * translation(Vector3(0, 0, 50));
    // R2 touches the arm ends: the points as its (true) robot frame sees them,
    // with 0.01 mm of touching noise.
    std::vector<Vector3> touched;
    for (const Vector3& p : kTrihedron)
      touched.push_back(truth.toRobot(basis_T_calib) * p + 0.01 * rnd.unitVector() * rnd.uniform(0.0, 1.0));
    const CalibrationResult c = calibrateMounting(other.mounting, basis_T_calib, kTrihedron, touched);
    ASSERT_TRUE(c.ok) << c.message;
    const PoseError e = poseError(c.displacement, truth.displacement);
    // 0.01 mm of noise over a 100 mm trihedron tilts the estimate by ~1e-4 rad,
    // which the ~1 m lever to the robot base turns into ~0.1-0.3 mm there.
    EXPECT_LT(e.position_mm, 0.5) << trial;
    EXPECT_LT(e.orientation_rad, deg2rad(0.05)) << trial;
    // A basis pose solved with the calibrated model is reached by the real robot.
    RobotMounting calibrated = other.mounting;
    calibrated.displacement = c.displacement;
    const Transform goal = other.mounting.toBasis(other.robot.chain.forward(other.home));
    const IkResult uncalibrated = ik.solveNearest(other.mounting.toRobot(goal), other.home);
    const IkResult corrected = ik.solveNearest(calibrated.toRobot(goal), other.home);
    ASSERT_TRUE(uncalibrated.ok() && corrected.ok());
    const double err_before = poseError(truth.toBasis(other.robot.chain.forward(uncalibrated.q)), goal).position_mm;
    const double err_after = poseError(truth.toBasis(other.robot.chain.forward(corrected.q)), goal).position_mm;
    EXPECT_LT(err_after, 0.25) << trial;  // thesis: ~1 mm absolute accuracy of the robots
    // Without calibration the real robot misses by what the displacement moves the flange.
    const double effect =
        (truth.toBasis(other.robot.chain.forward(other.home)).translation() - goal.translation()).norm();
    EXPECT_NEAR(err_before, effect, 1e-6) << trial;
    worst_after = std::max(worst_after, err_after);
  }
  RecordProperty("worst_error_after_calibration_mm", std::to_string(worst_after));
}
