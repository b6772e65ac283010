#include "aramis/fluid/grid_plane.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace aramis::fluid {

GridPlane::GridPlane(const kinematics::Vector3& centre_mm, const kinematics::Vector3& normal,
                     const kinematics::Vector3& axis_u, double size_mm, int cells)
    : centre_(centre_mm), size_(size_mm), cells_(cells) {
  if (!centre_mm.allFinite() || !normal.allFinite() || !axis_u.allFinite() || !std::isfinite(size_mm))
    throw std::invalid_argument("grid: non-finite value");
  if (normal.norm() < 1e-9) throw std::invalid_argument("grid: normal N is zero");
  if (!(size_mm > 0.0)) throw std::invalid_argument("grid: SIZE must be positive");
  if (cells < 1) throw std::invalid_argument("grid: cells must be positive");
  normal_ = normal.normalized();
  const kinematics::Vector3 u = axis_u - axis_u.dot(normal_) * normal_;
  if (u.norm() < 1e-6 * std::max(1.0, axis_u.norm())) throw std::invalid_argument("grid: axis U is parallel to N");
  u_ = u.normalized();
  v_ = normal_.cross(u_);
}

GridPlane GridPlane::parse(const std::string& text, int cells) {
  std::istringstream in(text);
  double x[10];
  for (int k = 0; k < 10; ++k) {
    if (!(in >> x[k]))
      throw std::invalid_argument("grid: expected ten numbers \"CX CY CZ NX NY NZ UX UY UZ SIZE\", value " +
                                  std::to_string(k + 1) + " is missing or not a number");
  }
  std::string rest;
  if (in >> rest) throw std::invalid_argument("grid: more than ten values (\"" + rest + "\")");
  return GridPlane({x[0], x[1], x[2]}, {x[3], x[4], x[5]}, {x[6], x[7], x[8]}, x[9], cells);
}

kinematics::Vector3 GridPlane::toBasis(const Vec2& grid_xy) const {
  const double h = cellSize();
  return centre_ + (grid_xy.x() * h - 0.5 * size_) * u_ + (grid_xy.y() * h - 0.5 * size_) * v_;
}

Vec2 GridPlane::toGrid(const kinematics::Vector3& point_mm) const {
  const kinematics::Vector3 d = point_mm - centre_;
  const double h = cellSize();
  return {(d.dot(u_) + 0.5 * size_) / h, (d.dot(v_) + 0.5 * size_) / h};
}

double GridPlane::distanceFromPlane(const kinematics::Vector3& point_mm) const {
  return (point_mm - centre_).dot(normal_);
}

}  // namespace aramis::fluid
