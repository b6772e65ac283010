#include "aramis/kinematics/workspace_sampler.hpp"

#include <cmath>

namespace aramis::kinematics {

WorkspaceSampler::WorkspaceSampler(const WorkspaceSpec& spec, const Vector3& port_mm, std::uint64_t seed)
    : spec_(spec), port_(port_mm), gen_(seed) {}

Vector3 WorkspaceSampler::randomPointInBall() {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector3 p;
  do {
    p = Vector3(u(gen_), u(gen_), u(gen_));
  } while (p.squaredNorm() > 1.0);
  return spec_.situs_center_mm + spec_.radius_mm * p;
}

Transform WorkspaceSampler::next(bool cone) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Vector3 tip = randomPointInBall();
  const Vector3 axis = (tip - port_).normalized();
  // Uniform over the spherical cap: cos(theta) uniform in [cos(half angle), 1].
  const double cos_max = std::cos(cone ? spec_.cone_half_angle_rad : 0.0);
  const double cos_t = 1.0 - unit(gen_) * (1.0 - cos_max);
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double phi = 2.0 * kPi * unit(gen_);
  const Vector3 helper = std::abs(axis.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  const Vector3 e1 = axis.cross(helper).normalized();
  const Vector3 e2 = axis.cross(e1);
  const Vector3 x_v = cos_t * axis + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2);
  // Random roll about x_V.
  const Vector3 h2 = std::abs(x_v.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  const Vector3 y0 = x_v.cross(h2).normalized();
  const double roll = 2.0 * kPi * unit(gen_);
  const Vector3 y_v = Eigen::AngleAxisd(roll, x_v) * y0;
  Matrix3 r;
  r.col(0) = x_v;
  r.col(1) = y_v;
  r.col(2) = x_v.cross(y_v);
  return makeTransform(r, tip);
}

}  // namespace aramis::kinematics
