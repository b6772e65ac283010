#include "aramis/kinematics/frame.hpp"

#include <algorithm>
#include <cmath>

namespace aramis::kinematics {

Matrix3 rotX(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Vector3::UnitX()).toRotationMatrix(); }
Matrix3 rotY(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Vector3::UnitY()).toRotationMatrix(); }
Matrix3 rotZ(double angle_rad) { return Eigen::AngleAxisd(angle_rad, Vector3::UnitZ()).toRotationMatrix(); }

Transform makeTransform(const Matrix3& rotation, const Vector3& translation_mm) {
  Transform t = Transform::Identity();
  t.linear() = rotation;
  t.translation() = translation_mm;
  return t;
}

Transform translation(const Vector3& translation_mm) { return makeTransform(Matrix3::Identity(), translation_mm); }

Transform Pose::toTransform() const { return makeTransform(orientation.normalized().toRotationMatrix(), position_mm); }

Pose Pose::fromTransform(const Transform& t) {
  Pose p;
  p.position_mm = t.translation();
  p.orientation = Quaternion(t.linear());
  p.orientation.normalize();
  if (p.orientation.w() < 0.0) p.orientation.coeffs() *= -1.0;  // canonical hemisphere
  return p;
}

double rotationAngle(const Matrix3& a, const Matrix3& b) {
  const Matrix3 d = a.transpose() * b;
  // atan2 of |axis*sin| and cos is accurate over the whole range, acos is not.
  const Vector3 s(d(2, 1) - d(1, 2), d(0, 2) - d(2, 0), d(1, 0) - d(0, 1));
  const double cos_angle = 0.5 * (d.trace() - 1.0);
  return std::atan2(0.5 * s.norm(), cos_angle);
}

PoseError poseError(const Transform& a, const Transform& b) {
  return {(a.translation() - b.translation()).norm(), rotationAngle(a.linear(), b.linear())};
}

double wrapAngle(double angle_rad) {
  // Fast path for the common case of at most a few turns off.
  double w = angle_rad;
  if (w > kPi || w <= -kPi) {
    w = std::remainder(angle_rad, 2.0 * kPi);
    if (w <= -kPi) w += 2.0 * kPi;
  }
  return w;
}

Transform robotFromMountingPermutation() {
  Matrix3 p;
  p << 0, 0, 1,  //
      1, 0, 0,   //
      0, 1, 0;
  return makeTransform(p, Vector3::Zero());
}

Transform RobotMounting::basisTRobot() const {
  return basis_T_mount * displacement * robotFromMountingPermutation().inverse();
}

Transform RobotMounting::toRobot(const Transform& basis_T_x) const { return basisTRobot().inverse() * basis_T_x; }

Transform RobotMounting::toBasis(const Transform& robot_T_x) const { return basisTRobot() * robot_T_x; }

}  // namespace aramis::kinematics
