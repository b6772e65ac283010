#pragma once
// Instantiation of a 2D primitive by fluid simulation (thesis 5.7.4, 5.8): the fluid is stirred along the
// path by a group of points that moves with the path's speed profile (not by a single point, which draws
// particles into small vortices), an outflow at the end of the path is faded in by a sigmoid while the
// stirring fades out, and a particle released at the path start is traced through the time-dependent flow.
// The traced path is what instantiation maps back onto the plane (GridPlane).
#include <vector>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/navier_stokes.hpp"
#include "aramis/fluid/stirring_path.hpp"

namespace aramis::fluid {

struct StirringParams {
  int group_points = 24;              // points of the stirring group
  double group_spacing_cells = 0.75;  // arc length between them
  double group_lead = 0.25;           // fraction of the group ahead of the path's lead point (the rest trails)
  double forcing_rate_per_s = 40.0;   // relaxation rate of the faces under the group towards its velocity
  double outflow_rate = 40.0;         // peak sink strength, cells^2 / s (area of fluid drawn per second)
  double fade_s = 0.15;               // sigmoid width of the outflow fade-in / stirring fade-out
  double settle_s = 1.5;              // simulated time after the path's end time
  double absorb_radius_cells = 1.0;   // the open outflow absorbs the particle within this distance
  double end_tolerance_cells = 1.5;   // "reached the end": final particle within this of the path end
};

struct TracedPath {
  std::vector<PathSample> samples;  // particle position after every solver step (grid coordinates)
  bool reached_end = false;
  bool absorbed = false;  // the particle ended in the outflow (else the simulated time ran out)
  double end_distance_cells = 0.0;
  int steps = 0;
  int sor_iterations = 0;  // summed over the steps
};

class StirredFlow {
 public:
  StirredFlow(const FlagGrid& flags, const StirringPath& path, const FluidParams& fluid = {},
              const StirringParams& stirring = {}, int threads = 1);

  // Runs the simulation from the path's start time until the open outflow absorbs the particle, at most to
  // the path's end time plus settle_s, and traces the particle.
  TracedPath run();
  const NavierStokes2D& solver() const { return solver_; }
  const StirringPath& stirringPath() const { return path_; }  // after detourAroundObstacles()
  // Outflow strength at time t: outflow_rate * sigmoid((t - t_end) / fade_s); the stirring weight is
  // 1 - sigmoid of the same argument.
  double outflowFraction(double t_s) const;

 private:
  void stir(double t_s, double dt);
  void setOutflow(double t_s);

  FlagGrid flags_;
  StirringPath path_;
  FluidParams fluid_params_;
  StirringParams params_;
  RowPool pool_;
  NavierStokes2D solver_;
  Vec2 sink_;
  Vec2 target_end_;  // the given path's end (the detour keeps it)
};

}  // namespace aramis::fluid
