#include "aramis/trajectory/keyframe_trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace aramis::trajectory {

namespace {

kinematics::Matrix3 skew(const kinematics::Vector3& v) {
  kinematics::Matrix3 m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Hermite weightings of eq. 3.10-3.13 and their derivatives, eq. 3.15-3.18.
struct Hermite {
  double h1, h2, h3, h4, d1, d2, d3, d4;
  explicit Hermite(double s) {
    const double s2 = s * s, s3 = s2 * s;
    h1 = 2.0 * s3 - 3.0 * s2 + 1.0;
    h2 = -2.0 * s3 + 3.0 * s2;
    h3 = s3 - 2.0 * s2 + s;
    h4 = s3 - s2;
    d1 = 6.0 * s2 - 6.0 * s;
    d2 = -6.0 * s2 + 6.0 * s;
    d3 = 3.0 * s2 - 4.0 * s + 1.0;
    d4 = 3.0 * s2 - 2.0 * s;
  }
};

// Kochanek-Bartels velocities at an interior key-frame from the chord velocities before (in) and after (out):
// the velocity arriving at the key-frame and the one leaving it (equal when continuity = 0).
struct TcbVelocity {
  kinematics::Vector3 arriving, leaving;
};
TcbVelocity tcbVelocity(const Tcb& k, const kinematics::Vector3& before, const kinematics::Vector3& after) {
  const double t = 1.0 - k.tension;
  const double c = k.continuity, b = k.bias;
  return {0.5 * t * ((1.0 - c) * (1.0 + b) * before + (1.0 + c) * (1.0 - b) * after),
          0.5 * t * ((1.0 + c) * (1.0 + b) * before + (1.0 - c) * (1.0 - b) * after)};
}

}  // namespace

kinematics::Transform PoseSample::transform() const { return kinematics::Pose{position_mm, orientation}.toTransform(); }

kinematics::Quaternion expRotation(const kinematics::Vector3& v) {
  const double angle = v.norm();
  if (angle < 1e-12) return kinematics::Quaternion(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return kinematics::Quaternion(Eigen::AngleAxisd(angle, v / angle));
}

kinematics::Vector3 logRotation(const kinematics::Quaternion& q_in) {
  kinematics::Quaternion q = q_in.normalized();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const kinematics::Vector3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return 2.0 * std::atan2(s, q.w()) * v / s;
}

kinematics::Matrix3 rightJacobian(const kinematics::Vector3& v) {
  const double theta = v.norm();
  const kinematics::Matrix3 k = skew(v);
  if (theta < 1e-5) return kinematics::Matrix3::Identity() - 0.5 * k + (1.0 / 6.0) * k * k;
  const double t2 = theta * theta;
  return kinematics::Matrix3::Identity() - (1.0 - std::cos(theta)) / t2 * k +
         (theta - std::sin(theta)) / (t2 * theta) * k * k;
}

KeyFrameTrajectory::KeyFrameTrajectory(const KeyFramePlan& plan, const InterpolationSettings& settings) : plan_(plan) {
  plan_.validate();
  for (KeyFrame& k : plan_.keyframes) k.pose.orientation.normalize();
  build(settings);
}

void KeyFrameTrajectory::build(const InterpolationSettings& settings) {
  const std::vector<KeyFrame>& kf = plan_.keyframes;
  const std::size_t n = kf.size() - 1;  // segments
  const bool stop = plan_.mode == Mode::Stop;
  const bool linear = plan_.interpolation == Interpolation::Linear;
  // Chord velocities of each segment: position and rotation vector (the rotation vector of q_i^-1 q_{i+1} is
  // the same in the frames of q_i and q_{i+1}, so it can be compared at either key-frame).
  std::vector<kinematics::Vector3> chord(n), rot(n), rot_chord(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double dt = kf[i + 1].t - kf[i].t;
    chord[i] = (kf[i + 1].pose.position_mm - kf[i].pose.position_mm) / dt;
    rot[i] = logRotation(kf[i].pose.orientation.conjugate() * kf[i + 1].pose.orientation);
    rot_chord[i] = rot[i] / dt;
  }
  // Velocities (curve time) leaving key-frame i and arriving at key-frame i+1, per segment.
  std::vector<kinematics::Vector3> leave(n), arrive(n), leave_rot(n), arrive_rot(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (linear) {
      leave[i] = arrive[i] = chord[i];
      leave_rot[i] = arrive_rot[i] = rot_chord[i];
      continue;
    }
    const Tcb& a = kf[i].tcb;
    const Tcb& b = kf[i + 1].tcb;
    leave[i] = i == 0 ? (1.0 - a.tension) * chord[i] : tcbVelocity(a, chord[i - 1], chord[i]).leaving;
    leave_rot[i] = i == 0 ? (1.0 - a.tension) * rot_chord[i] : tcbVelocity(a, rot_chord[i - 1], rot_chord[i]).leaving;
    arrive[i] = i + 1 == n ? (1.0 - b.tension) * chord[i] : tcbVelocity(b, chord[i], chord[i + 1]).arriving;
    arrive_rot[i] =
        i + 1 == n ? (1.0 - b.tension) * rot_chord[i] : tcbVelocity(b, rot_chord[i], rot_chord[i + 1]).arriving;
  }
  segments_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    Segment& s = segments_[i];
    s.t0 = kf[i].t;
    s.duration = kf[i + 1].t - kf[i].t;
    const double ramp = std::min(settings.ramp_s, 0.5 * s.duration);
    const bool ramp_in = stop || i == 0;
    const bool ramp_out = stop || i + 1 == n;
    s.ramp = SigmoidRamp(s.duration, ramp_in ? ramp : 0.0, ramp_out ? ramp : 0.0, settings.sigmoid_n);
    // Where the segment does not ramp, dtau/dt is the cruise rate: divide the tangent by it so that the real
    // velocity at that key-frame is the interpolated one (continuous with the neighbouring segment).
    const double in_scale = ramp_in || linear ? 1.0 : s.ramp.cruiseRate();
    const double out_scale = ramp_out || linear ? 1.0 : s.ramp.cruiseRate();
    s.p0 = kf[i].pose.position_mm;
    s.p1 = kf[i + 1].pose.position_mm;
    s.m0 = leave[i] / in_scale;
    s.m1 = arrive[i] / out_scale;
    s.q0 = kf[i].pose.orientation;
    s.r = rot[i];
    s.w0 = leave_rot[i] / in_scale;
    // h' at the end such that the body angular velocity J_r(r) h' is the arriving one.
    s.w1 = rightJacobian(s.r).inverse() * (arrive_rot[i] / out_scale);
  }
}

std::size_t KeyFrameTrajectory::segmentAt(double t) const {
  const std::vector<KeyFrame>& kf = plan_.keyframes;
  if (t <= kf.front().t) return 0;
  // The segment whose start is the last key-frame at or before t (the end time belongs to the last segment).
  const auto it = std::upper_bound(kf.begin(), kf.end(), t, [](double v, const KeyFrame& k) { return v < k.t; });
  const auto index = static_cast<std::size_t>(it - kf.begin()) - 1;
  return std::min(index, segments_.size() - 1);
}

PoseSample KeyFrameTrajectory::at(double t) const {
  const std::size_t i = segmentAt(t);
  const Segment& s = segments_[i];
  const double local = std::clamp(t - s.t0, 0.0, s.duration);
  const double tau = s.ramp.tau(local);
  const double rate = s.ramp.rate(local);
  const double u = local >= s.duration ? 1.0 : std::clamp(tau / s.duration, 0.0, 1.0);
  const Hermite h(u);
  const double T = s.duration;
  PoseSample out;
  out.t = t;
  out.segment = i;
  // Eq. 3.9 with tangents a' = T m0, b' = T m1 (velocities times the segment duration), eq. 3.14 for the speed.
  out.position_mm = h.h1 * s.p0 + h.h2 * s.p1 + h.h3 * T * s.m0 + h.h4 * T * s.m1;
  const kinematics::Vector3 dp_dtau = (h.d1 * s.p0 + h.d2 * s.p1 + h.d3 * T * s.m0 + h.d4 * T * s.m1) / T;
  out.velocity_mm_s = dp_dtau * rate;
  const kinematics::Vector3 hr = h.h2 * s.r + h.h3 * T * s.w0 + h.h4 * T * s.w1;
  const kinematics::Vector3 dh_dtau = (h.d2 * s.r + h.d3 * T * s.w0 + h.d4 * T * s.w1) / T;
  out.orientation = (s.q0 * expRotation(hr)).normalized();
  out.angular_velocity_rad_s = out.orientation * (rightJacobian(hr) * dh_dtau * rate);
  const std::vector<KeyFrame>& kf = plan_.keyframes;
  out.grip = t >= kf.back().t ? kf.back().grip : kf[i].grip;
  return out;
}

std::vector<double> sampleTimes(double start_s, double end_s, double cycle_s) {
  std::vector<double> times;
  const double span = end_s - start_s;
  const auto steps = static_cast<std::size_t>(std::floor(span / cycle_s + 1e-9));
  times.reserve(steps + 2);
  for (std::size_t k = 0; k <= steps; ++k) times.push_back(start_s + static_cast<double>(k) * cycle_s);
  if (end_s - times.back() > 1e-9 * cycle_s)
    times.push_back(end_s);
  else
    times.back() = end_s;
  return times;
}

}  // namespace aramis::trajectory
