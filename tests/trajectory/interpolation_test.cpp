// Interpolation properties of thesis 3.4.4 over many random plans: key-frames met exactly in position,
// orientation and time; velocity (and angular velocity) continuous at interior key-frames in non-stop spline
// mode, checked with one-sided finite differences; zero velocity at the ends and, in stop mode, at every
// key-frame; the path covered while accelerating is t_a v_c / 2 (eq. 3.8); unit quaternions; slerp in linear
// mode against Eigen's slerp; grip steps at the key-frame times.
#include <gtest/gtest.h>

#include <cmath>

#include "aramis/trajectory/keyframe_trajectory.hpp"
#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

constexpr int kPlans = 400;

double angleBetween(const kinematics::Quaternion& a, const kinematics::Quaternion& b) { return a.angularDistance(b); }

// Body angular velocity from two orientations h apart (finite difference, basis frame).
kinematics::Vector3 angularRate(const kinematics::Quaternion& a, const kinematics::Quaternion& b, double h) {
  const Eigen::AngleAxisd d(a.conjugate() * b);
  return a * (d.axis() * d.angle() / h);
}

}  // namespace

TEST(KeyFrameInterpolation, KeyFramesMetExactlyInPositionOrientationAndTime) {
  test::Random rnd(71);
  for (const Interpolation in : test::kInterpolations)
    for (const Mode m : test::kModes)
      for (int c = 0; c < kPlans; ++c) {
        const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 6, in, m);
        const KeyFrameTrajectory traj(plan);
        for (std::size_t k = 0; k < plan.keyframes.size(); ++k) {
          const KeyFrame& kf = plan.keyframes[k];
          const PoseSample s = traj.at(kf.t);
          ASSERT_LT((s.position_mm - kf.pose.position_mm).norm(), 1e-9) << "plan " << c << " key-frame " << k;
          ASSERT_LT(angleBetween(s.orientation, kf.pose.orientation), 1e-9) << "plan " << c << " key-frame " << k;
          ASSERT_DOUBLE_EQ(s.t, kf.t);
          ASSERT_EQ(s.grip, kf.grip);
        }
      }
}

TEST(KeyFrameInterpolation, VelocityContinuousAtInteriorKeyFramesInNonStopSplineMode) {
  test::Random rnd(72);
  const double h = 1e-5;
  for (int c = 0; c < kPlans; ++c) {
    const KeyFramePlan plan = test::freePlan(rnd, 3 + c % 5, Interpolation::Spline, Mode::NonStop);
    const KeyFrameTrajectory traj(plan);
    for (std::size_t k = 1; k + 1 < plan.keyframes.size(); ++k) {
      const double t = plan.keyframes[k].t;
      const PoseSample before = traj.at(t - h), at = traj.at(t), after = traj.at(t + h);
      const kinematics::Vector3 v_left = (at.position_mm - before.position_mm) / h;
      const kinematics::Vector3 v_right = (after.position_mm - at.position_mm) / h;
      const double scale = 1.0 + v_left.norm();
      // One-sided differences differ by O(h * acceleration) on either side; a kink would differ by O(v).
      ASSERT_LT((v_left - v_right).norm(), 1e-2 * scale) << "plan " << c << " key-frame " << k;
      const kinematics::Vector3 w_left = angularRate(before.orientation, at.orientation, h);
      const kinematics::Vector3 w_right = angularRate(at.orientation, after.orientation, h);
      ASSERT_LT((w_left - w_right).norm(), 1e-2 * (1.0 + w_left.norm())) << "plan " << c << " key-frame " << k;
      // The analytic velocities of the samples agree with the differences.
      ASSERT_LT((at.velocity_mm_s - v_right).norm(), 1e-2 * scale);
      ASSERT_LT((at.angular_velocity_rad_s - w_right).norm(), 1e-2 * (1.0 + w_right.norm()));
    }
  }
}

TEST(KeyFrameInterpolation, AnalyticVelocityMatchesFiniteDifferencesEverywhere) {
  test::Random rnd(73);
  const double h = 1e-6;
  for (const Interpolation in : test::kInterpolations)
    for (const Mode m : test::kModes)
      for (int c = 0; c < kPlans / 4; ++c) {
        const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 5, in, m);
        const KeyFrameTrajectory traj(plan);
        for (int j = 0; j < 50; ++j) {
          const double t = rnd.uniform(plan.startTime() + 2 * h, plan.endTime() - 2 * h);
          const PoseSample a = traj.at(t - h), b = traj.at(t + h), s = traj.at(t);
          if (a.segment != b.segment) continue;  // linear non-stop has kinks at the key-frames
          const kinematics::Vector3 v = (b.position_mm - a.position_mm) / (2 * h);
          ASSERT_LT((s.velocity_mm_s - v).norm(), 1e-4 * (1.0 + v.norm())) << "plan " << c << " t " << t;
          const kinematics::Vector3 w = angularRate(a.orientation, b.orientation, 2 * h);
          ASSERT_LT((s.angular_velocity_rad_s - w).norm(), 1e-4 * (1.0 + w.norm())) << "plan " << c << " t " << t;
        }
      }
}

TEST(KeyFrameInterpolation, ZeroVelocityAtTheEndsAndAtEveryKeyFrameInStopMode) {
  test::Random rnd(74);
  const double h = 1e-6;
  for (const Interpolation in : test::kInterpolations)
    for (const Mode m : test::kModes)
      for (int c = 0; c < kPlans; ++c) {
        const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 6, in, m);
        const KeyFrameTrajectory traj(plan);
        for (std::size_t k = 0; k < plan.keyframes.size(); ++k) {
          const bool end = k == 0 || k + 1 == plan.keyframes.size();
          if (!end && m == Mode::NonStop) continue;
          const double t = plan.keyframes[k].t;
          const PoseSample s = traj.at(t);
          ASSERT_EQ(s.velocity_mm_s.norm(), 0.0) << "plan " << c << " key-frame " << k;
          ASSERT_EQ(s.angular_velocity_rad_s.norm(), 0.0) << "plan " << c << " key-frame " << k;
          // Finite differences on the sides that exist: the ramp starts from rest (speed O(h)).
          if (k + 1 < plan.keyframes.size()) {
            ASSERT_LT((traj.at(t + h).position_mm - s.position_mm).norm() / h, 1e-3) << "plan " << c;
          }
          if (k > 0) {
            ASSERT_LT((s.position_mm - traj.at(t - h).position_mm).norm() / h, 1e-3) << "plan " << c;
          }
        }
      }
}

// Eq. 3.8: the distance covered while accelerating is t_a v_c / 2, v_c being the cruise speed that covers the
// segment's length L in its duration T: v_c = L / (T - t_a/2 - t_d/2) (the thesis' "residual speed").
TEST(KeyFrameInterpolation, DistanceCoveredWhileAcceleratingIsHalfTaTimesVc) {
  test::Random rnd(75);
  for (int c = 0; c < kPlans; ++c) {
    InterpolationSettings settings;
    settings.ramp_s = rnd.uniform(0.05, 0.6);
    settings.sigmoid_n = rnd.uniform(2.0, 12.0);
    const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 4, Interpolation::Linear, Mode::Stop);
    const KeyFrameTrajectory traj(plan, settings);
    for (std::size_t i = 0; i + 1 < plan.keyframes.size(); ++i) {
      const KeyFrame& a = plan.keyframes[i];
      const KeyFrame& b = plan.keyframes[i + 1];
      const double T = b.t - a.t;
      const double ta = std::min(settings.ramp_s, T / 2), td = ta;
      const double length = (b.pose.position_mm - a.pose.position_mm).norm();
      const double vc = length / (T - ta / 2 - td / 2);
      const double covered = (traj.at(a.t + ta).position_mm - a.pose.position_mm).norm();
      ASSERT_NEAR(covered, ta * vc / 2, 1e-9 * (1.0 + length)) << "plan " << c << " segment " << i;
      const double braking = (b.pose.position_mm - traj.at(b.t - td).position_mm).norm();
      ASSERT_NEAR(braking, td * vc / 2, 1e-9 * (1.0 + length)) << "plan " << c << " segment " << i;
      // Between the ramps the speed is v_c; at t_a / 2 it is v_c / 2 (the sigmoid's midpoint).
      if (T > ta + td + 1e-3) {
        ASSERT_NEAR(traj.at(a.t + T / 2).velocity_mm_s.norm(), vc, 1e-9 * (1.0 + vc));
      }
      ASSERT_NEAR(traj.at(a.t + ta / 2).velocity_mm_s.norm(), vc / 2, 1e-9 * (1.0 + vc));
    }
  }
}

// The closed-form time warp against a numeric integral of its rate (composite Simpson on each smooth piece:
// ramp-in, cruise, ramp-out), independent of the softplus form.
double simpson(const SigmoidRamp& ramp, double a, double b) {
  if (b <= a) return 0.0;
  const int n = 2000;
  const double h = (b - a) / n;
  double sum = ramp.rate(a) + ramp.rate(b);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * ramp.rate(a + k * h);
  return sum * h / 3.0;
}

double numericTau(const SigmoidRamp& ramp, double t) {
  const double breaks[] = {0.0, ramp.rampIn(), ramp.duration() - ramp.rampOut(), ramp.duration()};
  double tau = 0.0;
  for (int i = 0; i < 3; ++i) tau += simpson(ramp, breaks[i], std::min(t, breaks[i + 1]));
  return tau;
}

TEST(SigmoidRamp, ClosedFormWarpEqualsTheIntegralOfItsRate) {
  test::Random rnd(76);
  for (int c = 0; c < 300; ++c) {
    const double T = rnd.uniform(0.05, 5.0);
    const double ta = rnd.uniform(0.0, T / 2), td = rnd.uniform(0.0, T / 2);
    const SigmoidRamp ramp(T, ta, td, rnd.uniform(1.0, 15.0));
    for (int j = 0; j < 20; ++j) {
      const double t = j == 0 ? T : rnd.uniform(0.0, T);
      ASSERT_NEAR(ramp.tau(t), numericTau(ramp, t), 1e-9 * T) << "case " << c << " t " << t;
    }
    ASSERT_DOUBLE_EQ(ramp.tau(T), T);
    ASSERT_EQ(ramp.tau(0.0), 0.0);
    if (ta > 0.0) {
      ASSERT_EQ(ramp.rate(0.0), 0.0);
    }
    if (td > 0.0) {
      ASSERT_EQ(ramp.rate(T), 0.0);
    }
  }
}

TEST(KeyFrameInterpolation, OrientationsAreUnitAndLinearModeIsTheSlerpOfTheKeyFrames) {
  test::Random rnd(77);
  for (const Mode m : test::kModes)
    for (int c = 0; c < kPlans; ++c) {
      const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 5, Interpolation::Linear, m);
      const KeyFrameTrajectory traj(plan);
      for (int j = 0; j < 40; ++j) {
        const double t = rnd.uniform(plan.startTime(), plan.endTime());
        const PoseSample s = traj.at(t);
        ASSERT_NEAR(s.orientation.norm(), 1.0, 1e-12);
        const KeyFrame& a = plan.keyframes[s.segment];
        const KeyFrame& b = plan.keyframes[s.segment + 1];
        const double length = (b.pose.position_mm - a.pose.position_mm).norm();
        if (length < 1.0) continue;
        // The fraction of the straight path covered is the slerp parameter.
        const double f = (s.position_mm - a.pose.position_mm).norm() / length;
        ASSERT_LT((s.position_mm - (a.pose.position_mm + f * (b.pose.position_mm - a.pose.position_mm))).norm(), 1e-9);
        const kinematics::Quaternion ref = a.pose.orientation.slerp(f, b.pose.orientation);
        ASSERT_LT(angleBetween(s.orientation, ref), 1e-7) << "plan " << c << " t " << t;
      }
    }
  for (int c = 0; c < kPlans; ++c) {
    const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 5, Interpolation::Spline, Mode::NonStop);
    const KeyFrameTrajectory traj(plan);
    for (int j = 0; j < 40; ++j)
      ASSERT_NEAR(traj.at(rnd.uniform(plan.startTime(), plan.endTime())).orientation.norm(), 1.0, 1e-12);
  }
}

TEST(KeyFrameInterpolation, GripStepsAtTheKeyFrameTimes) {
  test::Random rnd(78);
  for (int c = 0; c < kPlans; ++c) {
    const KeyFramePlan plan = test::freePlan(rnd, 2 + c % 6, Interpolation::Spline, Mode::NonStop);
    const KeyFrameTrajectory traj(plan);
    for (std::size_t k = 0; k + 1 < plan.keyframes.size(); ++k) {
      const double t0 = plan.keyframes[k].t, t1 = plan.keyframes[k + 1].t;
      ASSERT_EQ(traj.at(rnd.uniform(t0, t1 - 1e-9)).grip, plan.keyframes[k].grip);
      ASSERT_EQ(traj.at(t1 - 1e-9).grip, plan.keyframes[k].grip);
      ASSERT_EQ(traj.at(t1).grip, plan.keyframes[k + 1].grip);
    }
    // Outside the span the first and last key-frames hold.
    ASSERT_LT((traj.at(plan.startTime() - 1.0).position_mm - plan.keyframes.front().pose.position_mm).norm(), 1e-12);
    ASSERT_LT((traj.at(plan.endTime() + 1.0).position_mm - plan.keyframes.back().pose.position_mm).norm(), 1e-12);
  }
}

TEST(KeyFrameInterpolation, SampleTimesRunAtTheCycleAndIncludeTheEnd) {
  test::Random rnd(79);
  for (int c = 0; c < 1000; ++c) {
    const double start = rnd.uniform(-3.0, 3.0), end = start + rnd.uniform(0.01, 20.0);
    const double cycle = rnd.uniform(0.001, 0.02);
    const std::vector<double> t = sampleTimes(start, end, cycle);
    ASSERT_EQ(t.front(), start);
    ASSERT_EQ(t.back(), end);
    for (std::size_t k = 1; k < t.size(); ++k) {
      ASSERT_GT(t[k], t[k - 1]);
      ASSERT_LE(t[k] - t[k - 1], cycle * (1 + 1e-9));
      if (k + 1 < t.size()) {
        ASSERT_NEAR(t[k] - t[k - 1], cycle, 1e-9);
      }
    }
  }
}

TEST(SO3, ExpLogAndTheRightJacobian) {
  test::Random rnd(80);
  for (int c = 0; c < 2000; ++c) {
    const kinematics::Vector3 v = rnd.unitVector() * rnd.uniform(0.0, 3.1);
    ASSERT_LT((logRotation(expRotation(v)) - v).norm(), 1e-9);
    // J_r maps h' to the body angular velocity of exp(h): compare with a finite difference.
    const kinematics::Vector3 dv = rnd.unitVector();
    const double h = 1e-7;
    const kinematics::Vector3 fd = logRotation(expRotation(v).conjugate() * expRotation(v + h * dv)) / h;
    ASSERT_LT((rightJacobian(v) * dv - fd).norm(), 1e-5) << "case " << c;
  }
}
