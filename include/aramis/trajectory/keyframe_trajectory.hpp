#pragma once
// The interpolation engine of thesis 3.4.4 (docs/trajectory.md): a key-frame plan turned into a pose of frame V
// at any time, with its velocity.
//
// Every segment i (key-frame i to i+1, duration T_i) is a cubic Hermite curve (eq. 3.9-3.13) in its curve time
// tau in [0, T_i], for the position and for the rotation vector h of q_i^-1 q(tau) (q = q_i exp(h)), whose
// tangents are velocities in mm/s and rad/s. The segment clock t runs through the sigmoid ramp of eq. 3.8
// (SigmoidRamp) to give tau(t): key-frame i+1 is reached exactly at t_{i+1}, and the speed along the curve is the
// interpolated tangent length (eq. 3.14-3.18) times dtau/dt.
//  * linear: the tangents are the chord velocities, so the path is straight, covered uniformly in tau, and the
//    orientation is the slerp of q_i and q_{i+1};
//  * spline: Kochanek-Bartels (TCB) tangents from the chord velocities (P_{i+1} - P_i) / T_i of the
//    neighbouring segments, and the same for the rotation; the rotation's end tangent is mapped through the
//    inverse right Jacobian of SO(3), so the angular velocity is continuous at the key-frames (a C1
//    quaternion spline in time, unit norm by construction).
//  * stop: every segment ramps up and down (zero velocity at every key-frame);
//  * nonstop: only the first segment ramps up and the last one down; the tangent at the other end of those two
//    is divided by the ramp's cruise rate so that the velocity stays continuous there.
// Gripper states step at the key-frame times (the grip of key-frame i holds on [t_i, t_{i+1})).
#include <cstddef>
#include <vector>

#include "aramis/kinematics/frame.hpp"
#include "aramis/trajectory/keyframe_plan.hpp"
#include "aramis/trajectory/sigmoid_ramp.hpp"

namespace aramis::trajectory {

struct InterpolationSettings {
  double ramp_s = 0.3;     // t_a = t_d of eq. 3.8, at most half of the segment that ramps
  double sigmoid_n = 6.0;  // the acclivity n of eq. 3.8
};

struct PoseSample {
  double t = 0.0;
  kinematics::Vector3 position_mm = kinematics::Vector3::Zero();
  kinematics::Quaternion orientation = kinematics::Quaternion::Identity();
  kinematics::Vector3 velocity_mm_s = kinematics::Vector3::Zero();
  kinematics::Vector3 angular_velocity_rad_s = kinematics::Vector3::Zero();  // basis frame
  double grip = 0.0;
  std::size_t segment = 0;  // key-frame segment..segment+1
  kinematics::Transform transform() const;
};

class KeyFrameTrajectory {
 public:
  // Validates the plan (ConfigError).
  KeyFrameTrajectory(const KeyFramePlan& plan, const InterpolationSettings& settings = {});

  // The pose at time t (clamped to the plan's span: the first key-frame before it, the last after it).
  PoseSample at(double t) const;
  std::size_t segmentAt(double t) const;
  double startTime() const { return plan_.startTime(); }
  double endTime() const { return plan_.endTime(); }
  const KeyFramePlan& plan() const { return plan_; }
  const SigmoidRamp& ramp(std::size_t segment) const { return segments_[segment].ramp; }

 private:
  struct Segment {
    double t0 = 0.0, duration = 1.0;
    kinematics::Vector3 p0, p1, m0, m1;  // end points and curve-time tangents (mm/s)
    kinematics::Quaternion q0;
    kinematics::Vector3 r, w0, w1;  // rotation vector of q0^-1 q1 and the tangents of h (rad/s)
    SigmoidRamp ramp;
  };
  void build(const InterpolationSettings& settings);

  KeyFramePlan plan_;
  std::vector<Segment> segments_;
};

// Sample times from start to end every cycle_s, the end always included (the last step may be shorter).
std::vector<double> sampleTimes(double start_s, double end_s, double cycle_s);

// SO(3) helpers of the rotation spline (exposed for tests).
kinematics::Quaternion expRotation(const kinematics::Vector3& rotation_vector);
kinematics::Vector3 logRotation(const kinematics::Quaternion& q);  // shortest: angle in [0, pi]
kinematics::Matrix3 rightJacobian(const kinematics::Vector3& rotation_vector);

}  // namespace aramis::trajectory
