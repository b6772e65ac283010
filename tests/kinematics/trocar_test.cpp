// Trocar kinematics (thesis 3.3.4, 3.3.6): invariants over random tip poses.
#include "aramis/kinematics/trocar.hpp"

#include <gtest/gtest.h>

#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/instrument_description.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;
using aramis::test::kAngleTolRad;
using aramis::test::kPositionTolMm;
using aramis::test::kPropertyCases;

namespace {

const Vector3 kPort(70.0, 1140.0, 60.0);

double distanceToLine(const Vector3& point, const Vector3& origin, const Vector3& direction) {
  return (point - origin).cross(direction.normalized()).norm();
}

InstrumentGeometry endowrist() { return model::InstrumentDescription::loadNamed("endowrist").geometry; }

}  // namespace

TEST(Trocar, TipReachedAndShaftThroughPortOnRandomPoses) {
  aramis::test::Random rnd(20);
  WorkspaceSampler sampler({}, kPort, 21);
  const InstrumentGeometry g = endowrist();
  for (int i = 0; i < kPropertyCases; ++i) {
    const Excentricity ex{rnd.uniform(-2.0, 2.0), rnd.uniform(-2.0, 2.0)};
    const TrocarKinematics trocar(g, kPort, ex, i % 2 == 0);
    const Transform tip = sampler.next();
    const TrocarSolution s = trocar.solve(tip);
    ASSERT_TRUE(s.ok()) << "case " << i << ": " << s.message;
    const auto frames = trocar.instrumentFrames(s.basis_T_flange, s.joints);
    // The tip lands on the requested pose.
    const PoseError e = poseError(frames[2], tip);
    ASSERT_LT(e.position_mm, kPositionTolMm) << "case " << i;
    ASSERT_LT(e.orientation_rad, kAngleTolRad) << "case " << i;
    // The shaft axis (instrument base z, tilted by the excentricity) passes the port.
    const Vector3 shaft_axis = frames[0].linear().col(2);
    ASSERT_LT(distanceToLine(kPort, frames[0].translation(), shaft_axis), kPositionTolMm) << "case " << i;
    // The port lies between flange and wrist joint, at the reported insertion.
    const double along = (kPort - frames[0].translation()).dot(shaft_axis);
    ASSERT_NEAR(g.shaft_length_mm - along, s.insertion_mm, 1e-6);
    ASSERT_NEAR((frames[1].translation() - s.wrist_point_mm).norm(), 0.0, 1e-9);
    if (i % 2 == 0) {
      ASSERT_EQ(s.joints.roll_rad, 0.0);  // the robot turns the shaft
    }
  }
}

TEST(Trocar, ExcentricityCompensationMatters) {
  // An instrument that is 2 mm off-centre misses the tip when the ideal model
  // is used, and hits it with the compensated one.
  const InstrumentGeometry g = endowrist();
  const Excentricity ex{2.0, -1.5};
  const TrocarKinematics ideal(g, kPort), real(g, kPort, ex);
  WorkspaceSampler sampler({}, kPort, 22);
  for (int i = 0; i < 100; ++i) {
    const Transform tip = sampler.next();
    const TrocarSolution naive = ideal.solve(tip);
    ASSERT_TRUE(naive.ok());
    EXPECT_GT(poseError(real.tipPose(naive.basis_T_flange, naive.joints), tip).position_mm, 1.0);
    const TrocarSolution compensated = real.solve(tip);
    EXPECT_LT(poseError(real.tipPose(compensated.basis_T_flange, compensated.joints), tip).position_mm, 1e-6);
  }
}

TEST(Trocar, ForwardModelHasTheGeometryOfFigure314) {
  const InstrumentGeometry g = endowrist();
  const TrocarKinematics trocar(g, kPort);
  aramis::test::Random rnd(23);
  for (int i = 0; i < 1000; ++i) {
    const Transform flange = makeTransform(rnd.rotation().toRotationMatrix(), rnd.unitVector() * 300.0);
    const InstrumentJoints j{rnd.uniform(-1.5, 1.5), rnd.uniform(-1.5, 1.5), rnd.uniform(-3.0, 3.0)};
    const auto f = trocar.instrumentFrames(flange, j);
    const Vector3 shaft = flange.linear().col(2);
    // L is l along the shaft; V is w from L; pitch is the angle between the
    // shaft and the wrist link; yaw the angle between the wrist link and x_V.
    EXPECT_NEAR((f[1].translation() - flange.translation() - g.shaft_length_mm * shaft).norm(), 0.0, 1e-9);
    const Vector3 link = (f[2].translation() - f[1].translation()) / g.wrist_length_mm;
    EXPECT_NEAR(link.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(std::clamp(link.dot(shaft), -1.0, 1.0)), std::abs(j.pitch_rad), 1e-9);
    EXPECT_NEAR(std::acos(std::clamp(link.dot(f[2].linear().col(0)), -1.0, 1.0)), std::abs(j.yaw_rad), 1e-9);
    // The yaw axis is perpendicular to both the pitch axis and the wrist link.
    EXPECT_NEAR(f[2].linear().col(1).dot(link), 0.0, 1e-12);
    EXPECT_NEAR(f[2].linear().col(1).dot(f[1].linear().col(2)), 0.0, 1e-12);
  }
}

TEST(Trocar, RandomInstrumentJointsAreRecovered) {
  // Inverse of the forward model: a flange placed through the port with random
  // wrist joints gives a tip whose IK returns the same wrist joints.
  const InstrumentGeometry g = endowrist();
  const TrocarKinematics trocar(g, kPort);
  aramis::test::Random rnd(24);
  int checked = 0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const Vector3 s = (Vector3(0.0, -1.0, 0.0) + 0.5 * rnd.unitVector()).normalized();
    const double insertion = rnd.uniform(30.0, 200.0);
    Matrix3 r;
    r.col(2) = s;
    r.col(0) = s.cross(Vector3::UnitX()).normalized();
    r.col(1) = r.col(2).cross(r.col(0));
    const Transform flange = makeTransform(r, kPort - (g.shaft_length_mm - insertion) * s);
    const InstrumentJoints j{rnd.uniform(-1.4, 1.4), rnd.uniform(-1.4, 1.4), rnd.uniform(-3.0, 3.0)};
    const Transform tip = trocar.tipPose(flange, j);
    const TrocarSolution sol = trocar.solve(tip, j);
    if (!sol.ok()) continue;  // e.g. insertion pushed out of bounds by the wrist
    ++checked;
    ASSERT_NEAR(sol.joints.yaw_rad, j.yaw_rad, 1e-8) << i;
    ASSERT_NEAR(sol.joints.pitch_rad, j.pitch_rad, 1e-8) << i;
    ASSERT_LT(poseError(trocar.tipPose(sol.basis_T_flange, sol.joints), tip).position_mm, kPositionTolMm);
  }
  EXPECT_GT(checked, kPropertyCases * 9 / 10);
}

TEST(Trocar, BadRequestsAreClearErrors) {
  const TrocarKinematics trocar(endowrist(), kPort);
  Transform at_port = translation(kPort);
  EXPECT_FALSE(trocar.solve(at_port).ok());
  const Transform too_deep = makeTransform(rotZ(-kPi / 2.0), kPort + Vector3(0.0, -500.0, 0.0));  // x_V down
  const TrocarSolution deep = trocar.solve(too_deep);
  EXPECT_EQ(deep.status, TrocarStatus::InsertionTooDeep);
  EXPECT_NE(deep.message.find("outside"), std::string::npos);
  // Jaws pointing back at the port need a wrist bend beyond 90 degrees.
  const Vector3 tip(70.0, 1040.0, 60.0);
  const Transform backwards = makeTransform(rotZ(kPi / 2.0), tip);  // x_V = +y, towards the port
  const TrocarSolution back = trocar.solve(backwards);
  EXPECT_EQ(back.status, TrocarStatus::OutOfLimits) << back.message;
  Transform nan_pose = translation(Vector3(0.0, 1050.0, 0.0));
  nan_pose(1, 3) = std::nan("");
  EXPECT_EQ(trocar.solve(nan_pose).status, TrocarStatus::InvalidInput);
}

TEST(Trocar, EndoscopeLooksAlongItsShaft) {
  const TrocarKinematics camera(model::InstrumentDescription::loadNamed("endoscope").geometry, kPort);
  WorkspaceSampler sampler({}, kPort, 25);
  for (int i = 0; i < 1000; ++i) {
    const Transform tip = sampler.next(false);
    const TrocarSolution s = camera.solve(tip);
    ASSERT_TRUE(s.ok()) << s.message;
    ASSERT_LT(poseError(camera.tipPose(s.basis_T_flange, s.joints), tip).orientation_rad, 1e-7);
  }
  const Transform off_axis = sampler.next(false) * makeTransform(rotY(0.3), Vector3::Zero());
  EXPECT_EQ(camera.solve(off_axis).status, TrocarStatus::OutOfLimits);
}

TEST(ForceTransform, GaugeForcesKeepMagnitudeAndFollowTheShaft) {
  aramis::test::Random rnd(26);
  for (int i = 0; i < 1000; ++i) {
    const Matrix3 gauge = rnd.rotation().toRotationMatrix();
    const Matrix3 phantom = rnd.rotation().toRotationMatrix();
    const Vector3 f = rnd.unitVector() * rnd.uniform(0.0, 10.0);
    const Vector3 basis = gaugeToBasis(gauge, f);
    EXPECT_NEAR(basis.norm(), f.norm(), 1e-12);
    EXPECT_NEAR(basis.dot(gauge.col(0)), f.x(), 1e-12);  // Gf_x along the gauge x axis
    const Vector3 in_phantom = basisToPhantom(phantom, basis);
    EXPECT_TRUE((phantom * in_phantom).isApprox(basis, 1e-12));
  }
}

TEST(Trocar, ShaftRollTurnsOnThroughPlusMinus180InsteadOfSpinningBack) {
  // The tip turned about its own view axis through 360 deg in 1 deg steps, each solved from the previous joints:
  // the shaft roll (EndoWrist +-270 deg; here it starts at 90) moves by about 1 deg per step through 180 up to the
  // end of its range, never by a whole turn before it, and every step still reaches its pose.
  const InstrumentGeometry g = endowrist();
  const TrocarKinematics trocar(g, kPort, Excentricity{}, false);
  const Vector3 tip_p(20.0, 1050.0, 10.0);
  const Vector3 x = (tip_p - kPort).normalized();
  Transform tip = Transform::Identity();
  tip.translation() = tip_p;
  InstrumentJoints previous{};
  double travelled = 0.0;
  for (int deg = 0; deg <= 360; ++deg) {
    tip.linear().col(0) = x;
    const Vector3 y = (Eigen::AngleAxisd(deg * kPi / 180.0, x) * x.unitOrthogonal()).normalized();
    tip.linear().col(1) = y;
    tip.linear().col(2) = x.cross(y);
    const TrocarSolution s = trocar.solve(tip, previous);
    if (!s.ok()) break;  // the roll range ends (+-270 deg)
    const PoseError e = poseError(trocar.tipPose(s.basis_T_flange, s.joints), tip);
    ASSERT_LT(e.position_mm, kPositionTolMm) << deg;
    ASSERT_LT(e.orientation_rad, kAngleTolRad) << deg;
    if (deg > 0) {
      const double step = std::abs(s.joints.roll_rad - previous.roll_rad);
      // Past the end of the range the same pose takes the other turn: that is the one jump allowed.
      if (step > 2.0 * kPi / 180.0 && std::abs(previous.roll_rad) > g.roll.max_rad - 2.0 * kPi / 180.0) break;
      ASSERT_LT(step, 2.0 * kPi / 180.0) << "at " << deg << " deg: " << previous.roll_rad << " -> "
                                         << s.joints.roll_rad;
      travelled += step;
    }
    previous = s.joints;
  }
  EXPECT_GT(travelled, 179.0 * kPi / 180.0);  // from 90 deg to the end of the range, past 180 on the way
  EXPECT_LE(std::abs(previous.roll_rad), g.roll.max_rad + 1e-12);
}
