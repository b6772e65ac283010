// Property tests of the PHANToM Premium 1.5 kinematics and force mapping (thesis 3.1.3,
// A.5). References are independent of the code under test: the formula of docs/protocols/phantom.md
// written out again, central finite differences of FK, and virtual work.
#include "aramis/kinematics/phantom.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "aramis/model/config_error.hpp"
#include "aramis/model/phantom_description.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;
using aramis::test::kPositionTolMm;
using aramis::test::kPropertyCases;

namespace {

constexpr double kL1 = 209.55, kL2 = 169.545;

PhantomGeometry geometry(bool upside_down) {
  PhantomGeometry g;
  g.upside_down = upside_down;
  return g;
}

PhantomArmJoints randomJoints(aramis::test::Random& rnd, const PhantomGeometry& g) {
  PhantomArmJoints q;
  for (int i = 0; i < kPhantomArmDof; ++i) {
    const JointLimits& l = g.limits[static_cast<std::size_t>(i)];
    q[i] = rnd.uniform(l.min_rad, l.max_rad);
  }
  return q;
}

// docs/protocols/phantom.md, written out independently of the code under test.
Vector3 referenceWrist(const PhantomArmJoints& q, bool upside_down) {
  const double reach = kL1 * std::cos(q[1]) + kL2 * std::sin(q[2]);
  const double flip = upside_down ? -1.0 : 1.0;
  return {flip * std::cos(q[0]) * reach, flip * std::sin(q[0]) * reach, kL1 * std::sin(q[1]) - kL2 * std::cos(q[2])};
}

// Fourth-order central differences of the reference FK (truncation ~1e-11 mm/rad).
Matrix3 finiteDifferenceJacobian(const PhantomArmJoints& q, bool upside_down) {
  constexpr double h = 1e-3;
  Matrix3 j;
  for (int i = 0; i < kPhantomArmDof; ++i) {
    auto at = [&](double step) {
      PhantomArmJoints s = q;
      s[i] += step;
      return referenceWrist(s, upside_down);
    };
    j.col(i) = (-at(2.0 * h) + 8.0 * at(h) - 8.0 * at(-h) + at(-2.0 * h)) / (12.0 * h);
  }
  return j;
}

// A posture where the servos can display every force: away from the axis of servo 1
// and from the stretched/folded arm (cos(q2 - q3) = 0).
PhantomArmJoints wellConditionedJoints(aramis::test::Random& rnd, const PhantomGeometry& g) {
  for (;;) {
    const PhantomArmJoints q = randomJoints(rnd, g);
    const Vector3 p = referenceWrist(q, g.upside_down);
    if (std::hypot(p.x(), p.y()) >= g.singularity_radius_mm && std::abs(std::cos(q[1] - q[2])) > 0.2) return q;
  }
}

double jointDistance(const PhantomArmJoints& a, const PhantomArmJoints& b) { return (a - b).cwiseAbs().maxCoeff(); }

class PhantomMounting : public ::testing::TestWithParam<bool> {
 protected:
  PhantomGeometry g = geometry(GetParam());
  PhantomKinematics phantom{g};
};

}  // namespace

std::string mountingName(const ::testing::TestParamInfo<bool>& p) { return p.param ? "UpsideDown" : "Upright"; }

INSTANTIATE_TEST_SUITE_P(Phantom, PhantomMounting, ::testing::Values(false, true), mountingName);

TEST_P(PhantomMounting, ForwardIsTheHardwareFormula) {
  aramis::test::Random rnd(100);
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = randomJoints(rnd, g);
    ASSERT_LT((phantom.forward(q) - referenceWrist(q, GetParam())).norm(), 1e-12) << q.transpose();
  }
  // Home posture: upper arm horizontal, forearm hanging down.
  const Vector3 home = phantom.forward(PhantomArmJoints::Zero());
  EXPECT_NEAR(home.x(), GetParam() ? -kL1 : kL1, 1e-12);
  EXPECT_NEAR(home.z(), -kL2, 1e-12);
}

TEST_P(PhantomMounting, InverseReproducesPositionAndOriginalJoints) {
  aramis::test::Random rnd(101);
  PhantomIkSolutions all;
  int unique = 0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = randomJoints(rnd, g);
    const Vector3 p = referenceWrist(q, GetParam());
    ASSERT_EQ(phantom.inverseAll(p, all), IkStatus::Ok) << "case " << i << " q=" << q.transpose();
    double nearest = 1e9;
    for (const PhantomArmJoints& s : all) {
      ASSERT_TRUE(phantom.withinLimits(s, 1e-12)) << s.transpose();
      ASSERT_LT((referenceWrist(s, GetParam()) - p).norm(), kPositionTolMm) << "case " << i;
      nearest = std::min(nearest, jointDistance(s, q));
    }
    ASSERT_LT(nearest, 1e-6) << "case " << i << " q=" << q.transpose();
    const PhantomIkResult one = phantom.inverse(p);
    ASSERT_TRUE(one.ok());
    ASSERT_EQ(one.solutions, all.size());
    ASSERT_LT((referenceWrist(one.q, GetParam()) - p).norm(), kPositionTolMm);
    if (all.size() == 1) {
      ++unique;
      ASSERT_LT(jointDistance(one.q, q), 1e-6) << "case " << i << " q=" << q.transpose();
    }
    const PhantomIkResult tracked = phantom.inverseNearest(p, q);
    ASSERT_TRUE(tracked.ok());
    ASSERT_LT(jointDistance(tracked.q, q), 1e-6) << "case " << i;
  }
  EXPECT_GT(unique, kPropertyCases / 10);
  RecordProperty("unique_solutions", std::to_string(unique));
}

TEST_P(PhantomMounting, InverseOfRandomPositionsIsExactOrAnErrorNeverNaN) {
  aramis::test::Random rnd(102);
  int ok = 0, unreachable = 0, out_of_limits = 0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const Vector3 p(rnd.uniform(-450.0, 450.0), rnd.uniform(-450.0, 450.0), rnd.uniform(-450.0, 450.0));
    const PhantomIkResult r = phantom.inverse(p);
    ASSERT_TRUE(r.q.allFinite());
    const double reach = p.norm();
    switch (r.status) {
      case IkStatus::Ok:
        ++ok;
        ASSERT_TRUE(phantom.withinLimits(r.q));
        ASSERT_LT((referenceWrist(r.q, GetParam()) - p).norm(), kPositionTolMm) << p.transpose();
        break;
      case IkStatus::Unreachable:
        ++unreachable;
        ASSERT_TRUE(reach > kL1 + kL2 - 1e-9 || reach < kL1 - kL2 + 1e-9) << p.transpose();
        ASSERT_EQ(r.q, PhantomArmJoints::Zero());
        break;
      case IkStatus::OutOfLimits:
        ++out_of_limits;
        ASSERT_TRUE(reach <= kL1 + kL2 && reach >= kL1 - kL2) << p.transpose();
        ASSERT_GE(r.blocked_joint, 0);
        ASSERT_EQ(r.q, PhantomArmJoints::Zero());
        break;
      case IkStatus::InvalidInput: FAIL() << "finite input reported invalid";
    }
  }
  EXPECT_GT(ok, 0);
  EXPECT_GT(unreachable, 0);
  EXPECT_GT(out_of_limits, 0);
}

TEST(PhantomInverse, ErrorStatuses) {
  const PhantomKinematics phantom;
  EXPECT_EQ(phantom.inverse({500.0, 0.0, 0.0}).status, IkStatus::Unreachable);
  EXPECT_EQ(phantom.inverse({10.0, 5.0, -3.0}).status, IkStatus::Unreachable);  // inside the folded arm
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(phantom.inverse({nan, 0.0, 0.0}).status, IkStatus::InvalidInput);
  EXPECT_EQ(phantom.inverse({0.0, inf, 0.0}).status, IkStatus::InvalidInput);
  EXPECT_TRUE(phantom.inverse({nan, 0.0, 0.0}).q.allFinite());

  // Reachable geometrically, but only with q1 = 45 deg where the limit is 10 deg.
  PhantomGeometry narrow;
  narrow.limits[0] = {deg2rad(-10.0), deg2rad(10.0)};
  const PhantomKinematics limited(narrow);
  const Vector3 p = referenceWrist({deg2rad(45.0), 0.1, 0.2}, false);
  const PhantomIkResult r = limited.inverse(p);
  EXPECT_EQ(r.status, IkStatus::OutOfLimits);
  EXPECT_EQ(r.blocked_joint, 0);
  EXPECT_TRUE(r.q.allFinite());

  // On the axis of servo 1 q1 is free: the reference's is kept.
  const double q2 = 1.2, q3 = std::asin(-kL1 * std::cos(q2) / kL2);
  const PhantomArmJoints axis_q(0.3, q2, q3);
  const Vector3 axis_p = phantom.forward(axis_q);
  ASSERT_LT(std::hypot(axis_p.x(), axis_p.y()), 1e-9);
  const PhantomIkResult a = phantom.inverseNearest(axis_p, axis_q);
  ASSERT_TRUE(a.ok());
  EXPECT_LT((phantom.forward(a.q) - axis_p).norm(), kPositionTolMm);
  EXPECT_NEAR(a.q[0], 0.3, 1e-12);
}

TEST_P(PhantomMounting, AnalyticJacobianEqualsFiniteDifferences) {
  aramis::test::Random rnd(103);
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = randomJoints(rnd, g);
    const Matrix3 diff = phantom.jacobian(q) - finiteDifferenceJacobian(q, GetParam());
    ASSERT_LT(diff.cwiseAbs().maxCoeff(), 1e-7) << "case " << i << " q=" << q.transpose();
  }
}

TEST_P(PhantomMounting, ServoTorquesReproduceTheRequestedForce) {
  aramis::test::Random rnd(104);
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = wellConditionedJoints(rnd, g);
    const Vector3 force = rnd.unitVector() * rnd.uniform(0.01, g.max_force_n);
    const ServoTorques t = phantom.servoTorques(force, q);
    ASSERT_EQ(t.status, ServoStatus::Ok) << toString(t.status);
    ASSERT_FALSE(t.clamped);
    // Virtual work with the finite-difference Jacobian: tau = J^T F, tau_i = sigma_i * 1 N * l1.
    const Matrix3 j = finiteDifferenceJacobian(q, GetParam());
    const Vector3 tau = kL1 * t.sigma;
    const Vector3 reconstructed = j.transpose().fullPivLu().solve(tau);
    ASSERT_LT((reconstructed - force).norm(), 1e-9 * force.norm()) << "case " << i << " q=" << q.transpose();
    // The same statement for one random virtual displacement: tau . dq = F . dp.
    const PhantomArmJoints dq = rnd.unitVector();
    const double work_joints = tau.dot(dq), work_cartesian = force.dot(j * dq);
    ASSERT_NEAR(work_joints, work_cartesian, 1e-9 * (std::abs(work_cartesian) + force.norm() * kL1));
    // The thesis' matrix F of eq. 3.5 (exact form l1 J^{-T}) maps sigma back to the force.
    const auto basis = phantom.forceBasis(q);
    ASSERT_TRUE(basis.has_value());
    ASSERT_LT((*basis * t.sigma - force).norm(), 1e-9 * force.norm());
  }
}

TEST_P(PhantomMounting, ForceOfServoOneIsTangentialWithMagnitudeC1OverD) {
  // Eq. 3.2 prints |F_1| = d/c1; the exact dual basis gives c1/d along the tangent.
  aramis::test::Random rnd(105);
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = wellConditionedJoints(rnd, g);
    const Vector3 p = referenceWrist(q, GetParam());
    const double d = std::hypot(p.x(), p.y());
    const Vector3 tangent = Vector3(-p.y(), p.x(), 0.0) / d;  // direction of increasing q1
    const auto basis = phantom.forceBasis(q);
    ASSERT_TRUE(basis.has_value());
    ASSERT_LT((basis->col(0) - (kL1 / d) * tangent).norm(), 1e-9 * kL1 / d) << "case " << i;
    // F_2 lies along the forearm, F_3 along the upper arm (dual basis).
    const Vector3 forearm = p - phantom.elbow(q);
    const Vector3 upper_arm = phantom.elbow(q);
    ASSERT_LT(basis->col(1).cross(forearm).norm(), 1e-9 * basis->col(1).norm() * forearm.norm());
    ASSERT_LT(basis->col(2).cross(upper_arm).norm(), 1e-9 * basis->col(2).norm() * upper_arm.norm());
  }
}

TEST_P(PhantomMounting, SwitchOffExactlyInsideTheSingularityRadius) {
  aramis::test::Random rnd(106);
  int off = 0, on = 0;
  auto check = [&](const PhantomArmJoints& q) {
    const Vector3 p = referenceWrist(q, GetParam());
    const double distance = std::hypot(p.x(), p.y());
    const ServoTorques t = phantom.servoTorques(rnd.unitVector() * 3.0, q);
    if (distance < g.singularity_radius_mm - 1e-9) {
      ++off;
      ASSERT_EQ(t.status, ServoStatus::NearAxis) << "distance " << distance;
      ASSERT_EQ(t.sigma, Vector3::Zero());
      ASSERT_EQ(t.torque_nmm, Vector3::Zero());
      ASSERT_EQ(t.force_n, Vector3::Zero());
      ASSERT_FALSE(t.on());
    } else if (distance > g.singularity_radius_mm + 1e-9) {
      ++on;
      ASSERT_EQ(t.status, ServoStatus::Ok) << "distance " << distance;
      ASSERT_GT(t.sigma.norm(), 0.0);
    }
    ASSERT_NEAR(t.axis_distance_mm, distance, 1e-9);
  };
  for (int i = 0; i < kPropertyCases; ++i) {
    check(randomJoints(rnd, g));
    // Postures placed at the threshold: l1 cos q2 + l2 sin q3 = 50 mm +- a small margin.
    const double target =
        g.singularity_radius_mm + (rnd.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0) * std::pow(10.0, rnd.uniform(-6.0, 0.0));
    const double q2 = rnd.uniform(deg2rad(60.0), deg2rad(119.0));
    const double s3 = (target - kL1 * std::cos(q2)) / kL2;
    if (std::abs(s3) <= 1.0) check({rnd.uniform(-1.5, 1.5), q2, std::asin(s3)});
  }
  EXPECT_GT(off, kPropertyCases / 10);
  EXPECT_GT(on, kPropertyCases / 10);
}

TEST_P(PhantomMounting, ForceIsClampedToThePeakForceKeepingItsDirection) {
  aramis::test::Random rnd(107);
  int clamped = 0;
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints q = wellConditionedJoints(rnd, g);
    const Vector3 direction = rnd.unitVector();
    const double magnitude = rnd.uniform(0.0, 40.0);
    const ServoTorques t = phantom.servoTorques(direction * magnitude, q);
    ASSERT_EQ(t.status, ServoStatus::Ok);
    ASSERT_EQ(t.clamped, magnitude > g.max_force_n) << magnitude;
    ASSERT_NEAR(t.force_n.norm(), std::min(magnitude, g.max_force_n), 1e-12);
    if (magnitude > 1e-9) {
      ASSERT_LT((t.force_n.normalized() - direction).norm(), 1e-12);
    }
    // The torques belong to the clamped force.
    ASSERT_LT((t.torque_nmm - finiteDifferenceJacobian(q, GetParam()).transpose() * t.force_n).norm(), 1e-8);
    if (t.clamped) ++clamped;
  }
  EXPECT_GT(clamped, kPropertyCases / 2);
  // Huge finite requests do not overflow the norm.
  const PhantomArmJoints q(0.2, 0.3, 0.4);
  const Vector3 huge(1e308, -1e308, 5e307);
  const ServoTorques t = phantom.servoTorques(huge, q);
  ASSERT_TRUE(t.clamped);
  EXPECT_NEAR(t.force_n.norm(), g.max_force_n, 1e-12);
  EXPECT_LT((t.force_n.normalized() - (huge / 1e308).normalized()).norm(), 1e-12);
  // Non-finite input switches off.
  const ServoTorques bad = phantom.servoTorques({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0}, q);
  EXPECT_EQ(bad.status, ServoStatus::InvalidInput);
  EXPECT_TRUE(bad.sigma.allFinite());
  EXPECT_EQ(bad.sigma, Vector3::Zero());
}

TEST_P(PhantomMounting, StylusPoseFollowsTheForearmAndTheGimbal) {
  aramis::test::Random rnd(108);
  for (int i = 0; i < kPropertyCases; ++i) {
    const PhantomArmJoints arm = randomJoints(rnd, g);
    PhantomEncoders e;
    e << arm, rnd.uniform(-kPi, kPi), rnd.uniform(-kPi, kPi), rnd.uniform(-kPi, kPi);
    const Transform pose = phantom.stylusPose(e);
    ASSERT_LT((pose.translation() - referenceWrist(arm, GetParam())).norm(), 1e-12);
    const Matrix3 r = pose.linear();
    ASSERT_LT((r.transpose() * r - Matrix3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    ASSERT_NEAR(r.determinant(), 1.0, 1e-12);
    // Zero gimbal angles: the stylus continues the forearm (elbow -> wrist).
    PhantomEncoders zero = e;
    zero.tail<3>().setZero();
    const double flip = GetParam() ? -1.0 : 1.0;
    const Vector3 elbow(flip * std::cos(arm[0]) * kL1 * std::cos(arm[1]),
                        flip * std::sin(arm[0]) * kL1 * std::cos(arm[1]), kL1 * std::sin(arm[1]));
    const Vector3 forearm = (referenceWrist(arm, GetParam()) - elbow).normalized();
    ASSERT_LT((phantom.stylusPose(zero).linear().col(2) - forearm).norm(), 1e-12);
    // Parallelogram: q2 does not turn the stylus. q6 rolls about the stylus axis.
    PhantomEncoders moved = e;
    moved[1] = rnd.uniform(g.limits[1].min_rad, g.limits[1].max_rad);
    moved[5] += 0.7;
    ASSERT_LT((phantom.stylusPose(moved).linear().col(2) - r.col(2)).norm(), 1e-12);
    moved[5] = e[5];
    ASSERT_LT((phantom.stylusPose(moved).linear() - r).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Upside down is the upright pose turned 180 deg about z_P.
  const PhantomKinematics upright(geometry(false)), flipped(geometry(true));
  PhantomEncoders e;
  e << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  const Transform a = upright.stylusPose(e), b = flipped.stylusPose(e);
  EXPECT_LT(poseError(makeTransform(rotZ(kPi), Vector3::Zero()) * a, b).position_mm, 1e-12);
  EXPECT_LT(poseError(makeTransform(rotZ(kPi), Vector3::Zero()) * a, b).orientation_rad, 1e-12);
}

TEST(PhantomFadeIn, RampsLinearlyAndReachesOneAtTheDuration) {
  constexpr double duration = 0.5, dt = 0.001;  // 1 kHz servo frames
  ForceFadeIn fade(duration);
  EXPECT_EQ(fade.factor(), 0.0);
  EXPECT_EQ(fade.step(dt), 0.0);  // not started
  fade.start();
  EXPECT_EQ(fade.factor(), 0.0);
  for (int n = 1; n <= 500; ++n) ASSERT_NEAR(fade.step(dt), n * dt / duration, 1e-12) << n;
  EXPECT_EQ(fade.factor(), 1.0);
  for (int n = 0; n < 100; ++n) ASSERT_EQ(fade.step(dt), 1.0);
  // Switched off and on again: the ramp restarts.
  EXPECT_EQ(fade.update(false, dt), 0.0);
  EXPECT_NEAR(fade.update(true, dt), dt / duration, 1e-15);
  EXPECT_NEAR(fade.update(true, dt), 2.0 * dt / duration, 1e-15);
  EXPECT_EQ(fade.update(false, dt), 0.0);
  EXPECT_FALSE(fade.active());

  aramis::test::Random rnd(109);
  for (int i = 0; i < kPropertyCases; ++i) {
    const double t = rnd.uniform(-1.0, 2.0);
    const double expected = t <= 0.0 ? 0.0 : (t >= duration ? 1.0 : t / duration);
    ASSERT_NEAR(fade.scaleAt(t), expected, 1e-15) << t;
    // Linear: the midpoint of two instants within the ramp has the mean factor.
    const double a = rnd.uniform(0.0, duration), b = rnd.uniform(0.0, duration);
    ASSERT_NEAR(fade.scaleAt(0.5 * (a + b)), 0.5 * (fade.scaleAt(a) + fade.scaleAt(b)), 1e-15);
  }
  EXPECT_EQ(fade.scaleAt(std::numeric_limits<double>::quiet_NaN()), 0.0);

  ForceFadeIn instant(0.0);
  instant.start();
  EXPECT_EQ(instant.step(dt), 1.0);
  EXPECT_THROW(ForceFadeIn(-1.0), std::invalid_argument);
  EXPECT_THROW(ForceFadeIn(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(PhantomContact, SigmoidIsMonotoneHalfAtZeroAndFiniteForHugeArguments) {
  aramis::test::Random rnd(110);
  for (int i = 0; i < kPropertyCases; ++i) {
    const double a = std::pow(10.0, rnd.uniform(-3.0, 3.0));
    const double x1 = rnd.uniform(-200.0, 200.0), x2 = rnd.uniform(-200.0, 200.0);
    const double f1 = contactSigmoid(x1, a), f2 = contactSigmoid(x2, a);
    ASSERT_TRUE(std::isfinite(f1) && f1 >= 0.0 && f1 <= 1.0);
    if (x1 <= x2) {
      ASSERT_LE(f1, f2) << x1 << " " << x2 << " a=" << a;
    } else {
      ASSERT_GE(f1, f2) << x1 << " " << x2 << " a=" << a;
    }
    ASSERT_NEAR(contactSigmoid(x1, a) + contactSigmoid(-x1, a), 1.0, 1e-15);
    ASSERT_EQ(contactSigmoid(0.0, a), 0.5);
    ASSERT_NEAR(contactForce(x1, a, 8.5), 8.5 * f1, 1e-15);
    // Harder objects rise more steeply inside the surface.
    if (x1 > 0.0) {
      ASSERT_GE(contactSigmoid(x1, 2.0 * a), f1);
    }
  }
  const double big = std::numeric_limits<double>::max();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(contactSigmoid(big, big), 1.0);
  EXPECT_EQ(contactSigmoid(-big, big), 0.0);
  EXPECT_EQ(contactSigmoid(inf, 1.0), 1.0);
  EXPECT_EQ(contactSigmoid(-inf, 1.0), 0.0);
  EXPECT_EQ(contactSigmoid(inf, 0.0), 0.0);  // NaN product: no force
  EXPECT_EQ(contactSigmoid(std::numeric_limits<double>::quiet_NaN(), 1.0), 0.0);
  EXPECT_NEAR(contactSigmoid(1.0, 1.0), 1.0 / (1.0 + std::exp(-1.0)), 1e-16);
}

TEST(PhantomDescription, LoadsTheShippedPremium15) {
  const PhantomGeometry g = model::loadPhantomGeometry(model::resolveModel("phantoms", "premium15"));
  EXPECT_EQ(g.l1_mm, 209.55);
  EXPECT_EQ(g.l2_mm, 169.545);
  EXPECT_EQ(g.l3_mm, 31.75);
  EXPECT_NEAR(g.limits[0].min_rad, deg2rad(-90.0), 1e-15);
  EXPECT_NEAR(g.limits[0].max_rad, deg2rad(90.0), 1e-15);
  EXPECT_NEAR(g.limits[1].min_rad, deg2rad(-124.0), 1e-15);
  EXPECT_NEAR(g.limits[1].max_rad, deg2rad(119.0), 1e-15);
  EXPECT_NEAR(g.limits[2].min_rad, deg2rad(-29.0), 1e-15);
  EXPECT_NEAR(g.limits[2].max_rad, deg2rad(214.0), 1e-15);
  EXPECT_TRUE(g.upside_down);
  EXPECT_EQ(g.max_force_n, 8.5);
  EXPECT_EQ(g.singularity_radius_mm, 50.0);
  EXPECT_EQ(g.servo_rate_hz, 1000.0);
  const PhantomKinematics phantom(g);
  const Vector3 home = phantom.forward(PhantomArmJoints::Zero());
  EXPECT_NEAR(home.x(), -209.55, 1e-12);  // flipped about z_P
}

TEST(PhantomDescription, RejectsWrongFilesNamingTheProblem) {
  const auto dir = std::filesystem::temp_directory_path() / "aramis_phantom_test";
  std::filesystem::create_directories(dir);
  auto expectError = [&](const std::string& name, const std::string& body, const std::string& fragment) {
    const auto file = dir / (name + ".json");
    std::ofstream(file) << body;
    try {
      model::loadPhantomGeometry(file);
      ADD_FAILURE() << name << ": no error";
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string joints =
      R"("joints": [{"min": -90, "max": 90}, {"min": -124, "max": 119}, {"min": -29, "max": 214}])";
  const std::string rest = R"("upside_down": true, "max_force_n": 8.5, "singularity_radius_mm": 50)";
  const std::string lengths = R"("lengths_mm": {"l1": 209.55, "l2": 169.545, "l3": 31.75})";
  expectError("schema", R"({"schema": "aramis.robot/1", "name": "x"})", "schema");
  expectError(
      "length",
      R"({"schema": "aramis.phantom/1", "lengths_mm": {"l1": -1, "l2": 1, "l3": 1}, )" + joints + ", " + rest + "}",
      "l1");
  expectError("limits",
              R"({"schema": "aramis.phantom/1", )" + lengths +
                  R"(, "joints": [{"min": 90, "max": -90}, {"min": -1, "max": 1}, {"min": -1, "max": 1}], )" + rest +
                  "}",
              "joints[0]");
  expectError("bool",
              R"({"schema": "aramis.phantom/1", )" + lengths + ", " + joints +
                  R"(, "upside_down": 1, "max_force_n": 8.5, "singularity_radius_mm": 50})",
              "upside_down");
  expectError("count", R"({"schema": "aramis.phantom/1", )" + lengths + R"(, "joints": [], )" + rest + "}", "joints");
  std::filesystem::remove_all(dir);
}
