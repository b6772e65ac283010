#pragma once
// Random key-frame plans for the trajectory tests: free poses for the interpolation properties, and plans the
// default set-up can run (docs/kinematics.md "The default set-up": tips within 60 mm of the situs centre, jaw axis
// within 40 deg of the port line; we stay inside that with margin and keep the rotation between key-frames moderate).
#include <cmath>

#include "aramis/model/setup.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "test_support.hpp"

namespace aramis::test {

// Every interpolation and every key-frame mode, for tests that run over all combinations.
inline constexpr trajectory::Interpolation kInterpolations[] = {trajectory::Interpolation::Linear,
                                                                trajectory::Interpolation::Spline};
inline constexpr trajectory::Mode kModes[] = {trajectory::Mode::Stop, trajectory::Mode::NonStop};

// A pose whose jaw axis x_V lies within cone_rad of the line from the port to the tip, rolled by `roll`.
inline kinematics::Pose tipPose(const kinematics::Vector3& port, const kinematics::Vector3& tip, double tilt_rad,
                                double tilt_dir_rad, double roll_rad) {
  const kinematics::Vector3 axis = (tip - port).normalized();
  const kinematics::Vector3 helper =
      std::abs(axis.x()) < 0.9 ? kinematics::Vector3::UnitX() : kinematics::Vector3::UnitY();
  const kinematics::Vector3 e1 = axis.cross(helper).normalized();
  const kinematics::Vector3 e2 = axis.cross(e1);
  const kinematics::Vector3 x_v =
      std::cos(tilt_rad) * axis + std::sin(tilt_rad) * (std::cos(tilt_dir_rad) * e1 + std::sin(tilt_dir_rad) * e2);
  const kinematics::Vector3 h2 = std::abs(x_v.x()) < 0.9 ? kinematics::Vector3::UnitX() : kinematics::Vector3::UnitY();
  const kinematics::Vector3 y0 = x_v.cross(h2).normalized();
  const kinematics::Vector3 y_v = Eigen::AngleAxisd(roll_rad, x_v) * y0;
  kinematics::Matrix3 r;
  r.col(0) = x_v;
  r.col(1) = y_v;
  r.col(2) = x_v.cross(y_v);
  return {tip, kinematics::Quaternion(r).normalized()};
}

// A plan of `count` key-frames with arbitrary poses (interpolation properties need no robot).
inline trajectory::KeyFramePlan freePlan(Random& rnd, int count, trajectory::Interpolation i, trajectory::Mode m) {
  trajectory::KeyFramePlan plan;
  plan.track = 1 + static_cast<int>(rnd.uniform(0.0, 3.999));
  plan.interpolation = i;
  plan.mode = m;
  double t = rnd.uniform(-2.0, 2.0);
  kinematics::Quaternion q = rnd.rotation();
  for (int k = 0; k < count; ++k) {
    trajectory::KeyFrame kf;
    kf.t = t;
    kf.pose.position_mm = kinematics::Vector3(0.0, 1050.0, 0.0) + rnd.unitVector() * rnd.uniform(0.0, 80.0);
    q = (q * kinematics::Quaternion(Eigen::AngleAxisd(rnd.uniform(0.0, 2.5), rnd.unitVector()))).normalized();
    kf.pose.orientation = q;
    kf.grip = rnd.uniform(0.0, 1.0) < 0.5 ? 0.0 : 1.0;
    plan.keyframes.push_back(kf);
    t += rnd.uniform(0.2, 2.0);
  }
  return plan;
}

// Where the track's tip is at its home posture (the default set-up's instruments rest in the situs there).
inline kinematics::Vector3 homeTip(const model::Track& track) {
  return track.kinematics().tipPose(kinematics::ArmJoints{track.home, {}}).translation();
}

// A plan the default set-up reaches, slow enough for every speed limit: tips within `radius` of `centre` (use
// homeTip(track) so that the tracks at home stay clear of it), the jaw axis within 15 deg of the port line, the roll
// within +-0.5 rad of a random base roll.
inline trajectory::KeyFramePlan reachablePlan(Random& rnd, const model::Track& track, const kinematics::Vector3& centre,
                                              int count, trajectory::Interpolation i, trajectory::Mode m,
                                              double radius_mm = 12.0, double min_step_s = 1.5) {
  trajectory::KeyFramePlan plan;
  plan.track = track.id;
  plan.interpolation = i;
  plan.mode = m;
  const double base_roll = rnd.uniform(-kinematics::kPi, kinematics::kPi);
  double t = 0.0;
  for (int k = 0; k < count; ++k) {
    kinematics::Vector3 d;
    do d = kinematics::Vector3(rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1));
    while (d.squaredNorm() > 1.0);
    trajectory::KeyFrame kf;
    kf.t = t;
    // An instrument without a wrist (the camera) can only look along its port line.
    const double tilt = track.instrument.has_wrist ? kinematics::deg2rad(rnd.uniform(0.0, 15.0)) : 0.0;
    kf.pose = tipPose(track.port_mm, centre + radius_mm * d, tilt, rnd.uniform(0.0, 2.0 * kinematics::kPi),
                      base_roll + rnd.uniform(-0.5, 0.5));
    kf.grip = k % 2 == 0 ? 0.0 : 1.0;
    plan.keyframes.push_back(kf);
    t += rnd.uniform(min_step_s, min_step_s + 1.0);
  }
  return plan;
}

}  // namespace aramis::test
