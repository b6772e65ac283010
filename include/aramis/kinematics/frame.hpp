#pragma once
// Frames and transforms (thesis 3.3.2, appendix A.1).
//
// Notation: a Transform named `a_T_b` is frame b expressed in frame a (the
// thesis writes it ^a_b T). Composition reads left to right:
// a_T_c = a_T_b * b_T_c. Units: millimetres and radians.
#include <Eigen/Geometry>

namespace aramis::kinematics {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using Quaternion = Eigen::Quaterniond;
using Transform = Eigen::Isometry3d;

inline constexpr double kPi = 3.14159265358979323846;

constexpr double deg2rad(double deg) { return deg * kPi / 180.0; }
constexpr double rad2deg(double rad) { return rad * 180.0 / kPi; }

Matrix3 rotX(double angle_rad);
Matrix3 rotY(double angle_rad);
Matrix3 rotZ(double angle_rad);
Transform makeTransform(const Matrix3& rotation, const Vector3& translation_mm);
Transform translation(const Vector3& translation_mm);

// A pose as it appears in files: position (mm) and unit quaternion.
struct Pose {
  Vector3 position_mm = Vector3::Zero();
  Quaternion orientation = Quaternion::Identity();

  Transform toTransform() const;
  static Pose fromTransform(const Transform& t);
};

// Angle (rad) of the rotation that takes a onto b; robust near 0 and pi.
double rotationAngle(const Matrix3& a, const Matrix3& b);
// Largest of position error (mm) and orientation error (rad) is reported separately.
struct PoseError {
  double position_mm;
  double orientation_rad;
};
PoseError poseError(const Transform& a, const Transform& b);

// Wrap an angle into (-pi, pi].
double wrapAngle(double angle_rad);

// Appendix A.1: the robot frame R of the thesis has z up, the basis frame 0 and
// the mounting frame R' follow the Coin convention (y up). R_T_R' permutes the
// axes: x_R = z_R', y_R = x_R', z_R = y_R'.
Transform robotFromMountingPermutation();

// Where a robot stands: basis_T_mount (the R' frame, y up, from the set-up file)
// composed with the permutation gives basis_T_robot (frame R, z up, DH base).
struct RobotMounting {
  Transform basis_T_mount = Transform::Identity();
  // Calibration displacement of thesis eq. 3.6: mount'_T_mount (identity when the
  // robot is assembled perfectly).
  Transform displacement = Transform::Identity();

  Transform basisTRobot() const;
  // ^R_X T = ^R_0 T . ^0_X T (A.1)
  Transform toRobot(const Transform& basis_T_x) const;
  // ^0_X T = ^0_R T . ^R_X T (A.1)
  Transform toBasis(const Transform& robot_T_x) const;
};

}  // namespace aramis::kinematics
