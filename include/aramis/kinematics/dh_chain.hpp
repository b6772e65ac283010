#pragma once
// Serial chains from Denavit-Hartenberg tables (thesis A.2).
//
// Joint values exchanged with controllers are the controller's joint angles q;
// the DH angle is theta = sign * q + offset (docs/kinematics.md "DH chains").
#include <array>
#include <string>
#include <vector>

#include "aramis/kinematics/frame.hpp"

namespace aramis::kinematics {

inline constexpr int kRobotDof = 6;
using Joints = Eigen::Matrix<double, kRobotDof, 1>;

enum class DhConvention {
  Standard,  // link i: Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)
  Modified,  // link i: Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)   (Craig; thesis A.2)
};

struct JointLimits {
  double min_rad = -kPi;
  double max_rad = kPi;
  double max_speed_rad_s = 1.0;
  bool contains(double q, double tolerance = 1e-12) const {
    return q >= min_rad - tolerance && q <= max_rad + tolerance;
  }
};

// One row of a DH table. For the modified convention, a_mm and alpha_rad are the
// a_{i-1}, alpha_{i-1} of row i, exactly as the thesis prints them.
struct DhRow {
  double a_mm = 0.0;
  double alpha_rad = 0.0;
  double d_mm = 0.0;
  double offset_rad = 0.0;
  double sign = 1.0;  // +1 or -1: direction of the controller's joint against the DH z axis
  JointLimits limits;
};

// A six-joint serial chain in standard form, with an optional fixed base
// transform (needed when converting a modified table) and a flange (tool) transform.
class DhChain {
 public:
  DhChain() = default;
  DhChain(DhConvention convention, const std::array<DhRow, kRobotDof>& rows);

  // robot_T_flange for controller joints q.
  Transform forward(const Joints& q) const;
  // robot_T_link_i for i = 0 (base) .. 6 (flange), for views and collision boxes.
  std::array<Transform, kRobotDof + 1> linkFrames(const Joints& q) const;

  // Standard-form rows (a_i, alpha_i of link i), after conversion.
  const std::array<DhRow, kRobotDof>& standardRows() const { return rows_; }
  const Transform& base() const { return base_; }
  double theta(int joint, double q) const { return rows_[joint].sign * q + rows_[joint].offset_rad; }
  double jointFromTheta(int joint, double theta) const { return (theta - rows_[joint].offset_rad) * rows_[joint].sign; }
  const JointLimits& limits(int joint) const { return rows_[joint].limits; }
  bool withinLimits(const Joints& q, double tolerance = 1e-12) const;
  // Name of the first joint outside its limits, or empty.
  std::string limitViolation(const Joints& q) const;

  // One standard DH link transform.
  static Transform link(double theta, double d, double a, double alpha);

 private:
  std::array<DhRow, kRobotDof> rows_{};
  Transform base_ = Transform::Identity();
};

}  // namespace aramis::kinematics
