#pragma once
// Where a fluid grid lies in the basis frame (thesis 5.7.4: the grid is placed on the learned plane in the
// new task frame; docs/cli.md "vobs": "CX CY CZ NX NY NZ UX UY UZ SIZE"): a square of side `size_mm` centred at
// `centre`, normal `normal`, first in-plane axis U (the component of the given axis orthogonal to the
// normal, normalised) and V = N x U. Grid coordinates (x, y) in [0, cells] x [0, cells] map onto it with
// x along U and y along V; (0, 0) is the corner centre - size/2 (U + V).
#include <string>

#include "aramis/fluid/stirring_path.hpp"
#include "aramis/kinematics/frame.hpp"

namespace aramis::fluid {

class GridPlane {
 public:
  // Throws std::invalid_argument for a zero normal, an axis parallel to it, a non-positive size or cells.
  GridPlane(const kinematics::Vector3& centre_mm, const kinematics::Vector3& normal, const kinematics::Vector3& axis_u,
            double size_mm, int cells);
  // Parses "CX CY CZ NX NY NZ UX UY UZ SIZE" (ten numbers); throws std::invalid_argument naming the problem.
  static GridPlane parse(const std::string& text, int cells);

  kinematics::Vector3 toBasis(const Vec2& grid_xy) const;  // grid coordinates -> point on the plane (mm)
  Vec2 toGrid(const kinematics::Vector3& point_mm) const;  // orthogonal projection onto the plane -> grid coordinates
  double distanceFromPlane(const kinematics::Vector3& point_mm) const;

  const kinematics::Vector3& centre() const { return centre_; }
  const kinematics::Vector3& normal() const { return normal_; }
  const kinematics::Vector3& axisU() const { return u_; }
  const kinematics::Vector3& axisV() const { return v_; }
  double size() const { return size_; }
  int cells() const { return cells_; }
  double cellSize() const { return size_ / cells_; }

 private:
  kinematics::Vector3 centre_, normal_, u_, v_;
  double size_;
  int cells_;
};

}  // namespace aramis::fluid
