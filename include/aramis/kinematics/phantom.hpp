#pragma once
// PHANToM Premium 1.5: arm kinematics, stylus pose and force feedback
// (thesis 3.1.3, A.5; docs/protocols/phantom.md "Device facts").
//
// Frames and joints
// -----------------
// Device frame P (mm): origin where the axis of servo 1 meets the shoulder axis,
// z_P along the axis of servo 1, x_P towards the user at q1 = 0. The arm joints
// are the encoder angles of the three servos (rad):
//   q1  base (servo 1) about z_P,
//   q2  upper arm elevation above the x_P y_P plane,
//   q3  forearm angle, absolute: because of the parallelogram of the upper arm the
//       forearm's orientation does not depend on q2 (thesis fig. 3.2, left).
// Wrist (the stylus fulcrum, where the gimbal axes meet; A.5 sets d = 0), device
// mounted upright:
//   d = l1 cos q2 + l2 sin q3          (distance from the axis of servo 1, eq. 3.1)
//   x = cos q1 d,  y = sin q1 d,  z = l1 sin q2 - l2 cos q3.
// Mounted upside down (the console, A.5) the output is flipped about z_P (a 180 deg
// rotation): x and y change sign, z stays. Flip_P = diag(-1, -1, 1) is applied to
// positions, Jacobians, forces and the stylus orientation alike, so every quantity
// exchanged with callers is in the (mounted) device frame P.
//
// l3 = 31.75 mm is part of the device data (docs/protocols/phantom.md) but enters neither the
// arm FK above nor the stylus pose: positions refer to the fulcrum (A.5, d = 0).
//
// Stylus orientation (convention chosen here, thesis A.5 "the same kinematic chain
// as a standard industrial robot", i.e. the forearm frame N and Z-Y-Z wrist of A.3):
//   P_R_stylus = Flip_P * Rz(q1) * Ry(pi - q3) * Rz(q4) * Ry(q5) * Rz(q6)
// Rz(q1) Ry(pi - q3) is the forearm frame N: z_N points along the forearm from the
// elbow to the wrist, y_N is the (horizontal) axis of q2/q3. q4, q5, q6 are the three
// gimbal encoders in Z-Y-Z order about z_N, y', z''. At q4 = q5 = q6 = 0 the stylus
// z axis continues the forearm. q2 does not enter (parallelogram). The pose is a pure
// function of the six encoder angles.
//
// Servo torques (eq. 3.1-3.5)
// ---------------------------
// With J = d p / d q (mm/rad) the static torques that make the device exert the force
// F (N) at the wrist are tau = J^T F (N mm). The thesis normalises each torque to a
// force of 1 N at the elbow, i.e. at distance c1 = l1, so the servo scale factors are
//   sigma = J^T F / l1   (dimensionless; torque_i = sigma_i * 1 N * l1).
// Inverting, F = (l1 J^{-T}) sigma = sigma_1 F_1 + sigma_2 F_2 + sigma_3 F_3: the
// thesis' columns F_1, F_2, F_3 of eq. 3.5 are the columns of l1 J^{-T}, the dual
// basis of the Jacobian columns scaled by l1. This code uses that exact mapping:
//   F_1 = (l1 / d) t,  t the horizontal unit tangent of the circle about servo 1.
//       Eq. 3.2 prints the magnitude as d/c1; the dual basis gives c1/d (a lever of
//       length d turns a torque of 1 N * c1 into c1/d newtons).
//   F_2 is along the forearm and F_3 along the upper arm (each is orthogonal to the
//       other two Jacobian columns), with magnitudes 1 / |cos(q2 - q3)| and
//       (l1/l2) / |cos(q2 - q3)|; the thesis' unit-magnitude eq. 3.3/3.4 assume
//       c1 = c2 and its own angle origins. In the thesis frame (y up):
//       x_thesis = y, y_thesis = z, z_thesis = x of the upright frame here.
// sigma = J^T F / l1 needs no inversion and is well defined everywhere. Near the axis
// of servo 1 (d -> 0) no force along t can be produced (F_1 grows as 1/d), so the
// device is switched off within singularity_radius_mm (5 cm, thesis 3.1.3). The arm
// is also singular when stretched or folded (cos(q2 - q3) = 0); the thesis notes that
// the stretched posture cannot be reached mechanically, and forceBasis() reports it.
#include <array>
#include <cstdint>
#include <optional>

#include "aramis/kinematics/dh_chain.hpp"
#include "aramis/kinematics/robot_ik.hpp"

namespace aramis::kinematics {

using PhantomArmJoints = Eigen::Vector3d;             // q1, q2, q3 (rad)
using PhantomEncoders = Eigen::Matrix<double, 6, 1>;  // q1, q2, q3 arm, q4, q5, q6 gimbal (rad)
inline constexpr int kPhantomArmDof = 3;

struct PhantomGeometry {
  // Lengths (mm): upper arm l1 (= c1 of the thesis), forearm l2 (= c2), l3 (data only).
  double l1_mm = 209.55;
  double l2_mm = 169.545;
  double l3_mm = 31.75;
  // Joint limits of q1..q3 (max_speed_rad_s is not used for the passive input device).
  std::array<JointLimits, kPhantomArmDof> limits{{
      {deg2rad(-90.0), deg2rad(90.0)},
      {deg2rad(-124.0), deg2rad(119.0)},
      {deg2rad(-29.0), deg2rad(214.0)},
  }};
  bool upside_down = false;             // mounted upside down (console): flip about z_P
  double max_force_n = 8.5;             // peak force of the device
  double singularity_radius_mm = 50.0;  // switch off closer than this to the axis of servo 1
  double servo_rate_hz = 1000.0;        // servo loop (thesis 3.1.3)
};

struct PhantomIkResult {
  IkStatus status = IkStatus::InvalidInput;
  PhantomArmJoints q = PhantomArmJoints::Zero();  // zero unless status == Ok
  int solutions = 0;                              // solutions within the limits (q picks one of them)
  int blocked_joint = -1;                         // OutOfLimits: 0-based joint that excluded a geometric solution
  bool ok() const { return status == IkStatus::Ok; }
};

// Every arm solution of a position within the joint limits; fixed capacity, no allocation.
class PhantomIkSolutions {
 public:
  static constexpr int kCapacity = 32;
  int size() const { return count_; }
  bool empty() const { return count_ == 0; }
  const PhantomArmJoints& operator[](int i) const { return items_[static_cast<std::size_t>(i)]; }
  const PhantomArmJoints* begin() const { return items_.data(); }
  const PhantomArmJoints* end() const { return items_.data() + count_; }
  void clear() {
    count_ = 0;
    blocked_joint = -1;
  }
  void push(const PhantomArmJoints& q) {
    if (count_ < kCapacity) items_[static_cast<std::size_t>(count_++)] = q;
  }
  int blocked_joint = -1;

 private:
  std::array<PhantomArmJoints, kCapacity> items_{};
  int count_ = 0;
};

enum class ServoStatus : std::uint8_t {
  Ok,            // torques reproduce the (possibly clamped) force
  NearAxis,      // wrist within singularity_radius_mm of the axis of servo 1: switched off
  InvalidInput,  // non-finite force or joints: switched off
};
const char* toString(ServoStatus s);

struct ServoTorques {
  ServoStatus status = ServoStatus::InvalidInput;
  Vector3 sigma = Vector3::Zero();       // servo scale factors: torque_i / (1 N * l1)
  Vector3 torque_nmm = Vector3::Zero();  // J^T F (N mm)
  Vector3 force_n = Vector3::Zero();     // the force the torques produce (after the clamp; 0 when off)
  bool clamped = false;                  // the request exceeded max_force_n and was scaled down
  double axis_distance_mm = 0.0;         // |d|, distance of the wrist from the axis of servo 1
  bool on() const { return status == ServoStatus::Ok; }
};

class PhantomKinematics {
 public:
  // Throws std::invalid_argument for non-positive or non-finite lengths, empty
  // limits, a non-positive force limit or a negative singularity radius.
  explicit PhantomKinematics(const PhantomGeometry& geometry = {});

  // Wrist position in P (mm).
  Vector3 forward(const PhantomArmJoints& q) const;
  // Elbow position in P (mm), end of the upper arm.
  Vector3 elbow(const PhantomArmJoints& q) const;
  // Analytic Jacobian d forward / d q (mm/rad), columns q1, q2, q3.
  Matrix3 jacobian(const PhantomArmJoints& q) const;
  // Distance (mm) of the wrist from the axis of servo 1: |l1 cos q2 + l2 sin q3|.
  double axisDistance(const PhantomArmJoints& q) const;

  // Every arm solution within the joint limits. Returns Ok, Unreachable (beyond the
  // reach of the two links), OutOfLimits (geometric solutions exist, none within the
  // limits) or InvalidInput (non-finite position). On the axis of servo 1 q1 is free
  // and reported as 0 (or as q1 of the reference in inverseNearest).
  IkStatus inverseAll(const Vector3& p_mm, PhantomIkSolutions& out) const;
  // One solution: the natural elbow branch of the device (cos(q3 - q2) > 0, forearm
  // below the line of the upper arm) where it is within the limits. Never NaN.
  PhantomIkResult inverse(const Vector3& p_mm) const;
  // The solution nearest to `reference` in joint space (continuity while tracking).
  PhantomIkResult inverseNearest(const Vector3& p_mm, const PhantomArmJoints& reference) const;

  // P_T_stylus from the six encoder angles (convention in the file comment).
  Transform stylusPose(const PhantomEncoders& encoders) const;

  // Servo scale factors sigma = J^T F / l1 for a force F (N, frame P) at the wrist.
  // The force is clamped to max_force_n (scaled, direction kept); within
  // singularity_radius_mm of the axis of servo 1 every torque is 0.
  ServoTorques servoTorques(const Vector3& force_n, const PhantomArmJoints& q) const;
  // The thesis' matrix F of eq. 3.5 (columns F_1, F_2, F_3, frame P) in the exact
  // form l1 J^{-T}; empty where J is singular (on the axis, arm stretched or folded).
  std::optional<Matrix3> forceBasis(const PhantomArmJoints& q) const;

  const PhantomGeometry& geometry() const { return geometry_; }
  bool withinLimits(const PhantomArmJoints& q, double tolerance = 1e-12) const;

 private:
  Vector3 mount(const Vector3& upright) const;
  void solveWithQ1(const Vector3& p_upright, double q1, PhantomIkSolutions& out, bool& geometric) const;
  void pushEquivalents(const PhantomArmJoints& q, PhantomIkSolutions& out) const;
  PhantomIkResult pick(const Vector3& p_mm, const PhantomArmJoints* reference) const;

  PhantomGeometry geometry_;
  double flip_ = 1.0;  // -1 when upside down: sign of x and y
};

// Linear fade-in of displayed forces (thesis 3.1.3): a factor that ramps from 0 to 1
// over duration_s after the forces are switched on, so a force that appears suddenly
// does not jerk the stylus. Real-time safe (no allocation).
class ForceFadeIn {
 public:
  // duration_s >= 0 (0: no fade); throws std::invalid_argument otherwise.
  explicit ForceFadeIn(double duration_s);
  // Forces switched on: start the ramp at 0.
  void start();
  // Forces switched off: the factor is 0 until the next start().
  void stop();
  // Advance by dt_s (>= 0) and return the factor of the new instant.
  double step(double dt_s);
  // Per servo frame: restarts the ramp when `forces_on` turns true, 0 while false.
  double update(bool forces_on, double dt_s);
  // The factor at a given time since start (pure): clamp(t / duration, 0, 1).
  double scaleAt(double elapsed_s) const;
  double factor() const { return active_ ? scaleAt(elapsed_s_) : 0.0; }
  bool active() const { return active_; }
  double duration() const { return duration_s_; }

 private:
  double duration_s_;
  double elapsed_s_ = 0.0;
  bool active_ = false;
};

// Sigmoid profile for rigid virtual contacts (thesis fig. 3.5): f(x) = 1 / (1 + exp(-a x))
// with x the penetration (mm) into the simulated surface (negative outside) and a
// (1/mm) the hardness: small a feels soft, large a hard (the 1 kHz servo rate bounds
// how steep a profile can be displayed without jerk). Evaluated without overflow for
// any |a x|; a NaN product gives 0 (no force).
double contactSigmoid(double penetration_mm, double hardness_per_mm);
// Force magnitude (N) along the surface normal: max_force_n * f(x). Note f(0) = 0.5:
// at the surface the thesis profile already displays half the force.
double contactForce(double penetration_mm, double hardness_per_mm, double max_force_n);

}  // namespace aramis::kinematics
