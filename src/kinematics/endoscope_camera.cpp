#include "aramis/kinematics/endoscope_camera.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace aramis::kinematics {

bool ImagePoint::visible() const { return in_front && std::abs(u) <= 1.0 && std::abs(v) <= 1.0; }

EndoscopeCamera::EndoscopeCamera(const Transform& basis_T_tip, double field_of_view_deg, double baseline_mm)
    : basis_T_tip_(basis_T_tip), half_fov_rad_(deg2rad(0.5 * field_of_view_deg)), baseline_mm_(baseline_mm) {
  if (!(field_of_view_deg > 0.0 && field_of_view_deg < 180.0))
    throw std::invalid_argument("field of view " + std::to_string(field_of_view_deg) + " deg outside (0, 180)");
  if (!(baseline_mm >= 0.0 && std::isfinite(baseline_mm)))
    throw std::invalid_argument("stereo baseline " + std::to_string(baseline_mm) + " mm is not >= 0");
}

Transform EndoscopeCamera::eyePose(Eye eye) const {
  const double side = eye == Eye::Left ? -0.5 : (eye == Eye::Right ? 0.5 : 0.0);
  Transform pose = basis_T_tip_;
  pose.translation() += side * baseline_mm_ * basis_T_tip_.linear().col(2);
  return pose;
}

Matrix3 EndoscopeCamera::glRotation() const {
  const Matrix3 r = basis_T_tip_.linear();
  Matrix3 gl;
  gl.col(0) = r.col(2);   // right: z_V
  gl.col(1) = r.col(1);   // up: y_V
  gl.col(2) = -r.col(0);  // backwards: -x_V
  return gl;
}

ImagePoint EndoscopeCamera::project(const Vector3& basis_point_mm, double aspect, Eye eye) const {
  const Vector3 p = eyePose(eye).inverse() * basis_point_mm;  // in the eye frame: x depth, z right, y up
  ImagePoint out;
  out.depth_mm = p.x();
  out.in_front = p.x() > 0.0;
  if (!out.in_front) return out;
  const double t = std::tan(half_fov_rad_);
  out.v = p.y() / (p.x() * t);
  out.u = p.z() / (p.x() * t * aspect);
  return out;
}

double EndoscopeCamera::focalLengthPx(double height_px) const { return 0.5 * height_px / std::tan(half_fov_rad_); }

PixelPoint toPixel(const ImagePoint& p, double width_px, double height_px) {
  return {0.5 * (p.u + 1.0) * width_px, 0.5 * (1.0 - p.v) * height_px};
}

}  // namespace aramis::kinematics
