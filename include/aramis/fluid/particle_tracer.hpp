#pragma once
// Particle tracing in the staggered velocity field (thesis 5.7.4): bilinear interpolation in space on the
// u and v grids, linear interpolation in time between the fields before and after a solver step, midpoint
// (RK2) sub-steps of at most a quarter cell. A particle never enters an obstacle cell or leaves the grid:
// a sub-step that would end there is halved (up to 10 times) and dropped if it still does.
#include <vector>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/stirring_path.hpp"

namespace aramis::fluid {

class NavierStokes2D;

class ParticleTracer {
 public:
  ParticleTracer(const FlagGrid& flags, const NavierStokes2D& solver) : flags_(flags), solver_(solver) {}

  // Velocity at grid point xy of the fields (u, v) laid out as the solver's arrays.
  Vec2 velocity(const std::vector<double>& u, const std::vector<double>& v, const Vec2& xy) const;
  // Moves `xy` from t0 to t1 through the field blended linearly from (u0, v0) at t0 to (u1, v1) at t1.
  Vec2 advance(const std::vector<double>& u0, const std::vector<double>& v0, const std::vector<double>& u1,
               const std::vector<double>& v1, double t0, double t1, Vec2 xy) const;
  bool inFluid(const Vec2& xy) const;

 private:
  double interpolate(const std::vector<double>& field, double gx, double gy, int imax_face, int jmax_face) const;
  const FlagGrid& flags_;
  const NavierStokes2D& solver_;
};

// The nearest point of a fluid cell to xy (the cell centre of the nearest fluid cell when xy is in an
// obstacle), xy itself when it is in fluid. Thesis 5.7.4: points outside the fluid are projected into it.
Vec2 projectIntoFluid(const FlagGrid& flags, const Vec2& xy);

}  // namespace aramis::fluid
