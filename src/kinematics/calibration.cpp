#include "aramis/kinematics/calibration.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace aramis::kinematics {

namespace {

Vector3 centroid(const std::vector<Vector3>& p) {
  Vector3 c = Vector3::Zero();
  for (const Vector3& v : p) c += v;
  return c / static_cast<double>(p.size());
}

// Spread of the points about their centroid perpendicular to their main
// direction: zero when they lie on one line.
double lineDeviation(const std::vector<Vector3>& p, const Vector3& c) {
  Matrix3 cov = Matrix3::Zero();
  for (const Vector3& v : p) cov += (v - c) * (v - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Matrix3> eig(cov);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(1)) / static_cast<double>(p.size()));
}

}  // namespace

RigidFit fitRigid(const std::vector<Vector3>& points_a, const std::vector<Vector3>& points_b) {
  RigidFit fit;
  if (points_a.size() != points_b.size() || points_a.size() < 3) {
    fit.message = "a rigid fit needs at least three point pairs, got " + std::to_string(points_a.size()) + " and " +
                  std::to_string(points_b.size());
    return fit;
  }
  const Vector3 ca = centroid(points_a), cb = centroid(points_b);
  if (lineDeviation(points_b, cb) < 1e-6) {
    fit.message = "the points lie on one line: the rotation about it is undetermined";
    return fit;
  }
  Matrix3 h = Matrix3::Zero();
  for (std::size_t i = 0; i < points_a.size(); ++i) h += (points_b[i] - cb) * (points_a[i] - ca).transpose();
  const Eigen::JacobiSVD<Matrix3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3 d = Matrix3::Identity();
  d(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0 ? -1.0 : 1.0;  // no reflection
  const Matrix3 r = svd.matrixV() * d * svd.matrixU().transpose();
  fit.a_T_b = makeTransform(r, ca - r * cb);
  double sum = 0.0;
  for (std::size_t i = 0; i < points_a.size(); ++i) sum += (fit.a_T_b * points_b[i] - points_a[i]).squaredNorm();
  fit.rms_mm = std::sqrt(sum / static_cast<double>(points_a.size()));
  fit.ok = true;
  return fit;
}

Transform mountingDisplacement(const RobotMounting& nominal, const Transform& basis_T_calib,
                               const Transform& robot_T_calib) {
  // basis_T_calib = basis_T_mount . D . mount_T_robot . robot_T_calib
  const Transform mount_T_robot = robotFromMountingPermutation().inverse();
  return nominal.basis_T_mount.inverse() * basis_T_calib * robot_T_calib.inverse() * mount_T_robot.inverse();
}

CalibrationResult calibrateMounting(const RobotMounting& nominal, const Transform& basis_T_calib,
                                    const std::vector<Vector3>& trihedron_points_calib,
                                    const std::vector<Vector3>& touched_points_robot) {
  CalibrationResult out;
  const RigidFit fit = fitRigid(touched_points_robot, trihedron_points_calib);
  if (!fit.ok) {
    out.message = "calibration trihedron: " + fit.message;
    return out;
  }
  out.displacement = mountingDisplacement(nominal, basis_T_calib, fit.a_T_b);
  out.rms_mm = fit.rms_mm;
  out.ok = true;
  return out;
}

}  // namespace aramis::kinematics
