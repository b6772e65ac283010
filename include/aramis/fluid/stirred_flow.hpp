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
  // A particle held up short of the end (by the flow round an obstacle next to it) within this distance, with a
  // straight way to the end through fluid cells, finishes along that line (TracedPath::finished_straight).
  double end_reach_cells = 3.0;
  // Pacing, where the path was detoured round obstacles: the group moves along the path by a clock of its own that
  // runs with the simulated time while the particle is at most pace_lag_cells (arc length) behind the group's lead
  // point, slows down linearly beyond and stops at pace_stop_cells, so that a particle held back by an obstacle's
  // no-slip wall is not left behind by the group that carries it. On a free path the clock is the simulated time
  // (the particle's lag there, up to about 12 cells on the knot's winding, is how the flow rounds the path). The
  // simulated time is bounded by max_time_factor times the path's duration plus settle_s.
  double pace_lag_cells = 8.0;
  double detour_clearance_cells = 1.0;  // the detour keeps this far from obstacle cells (path_detour.hpp)
  double pace_stop_cells = 14.0;
  double max_time_factor = 3.0;
};

struct TracedPath {
  std::vector<PathSample> samples;  // particle position after every solver step (grid coordinates)
  bool reached_end = false;
  bool absorbed = false;  // the particle ended in the outflow (else the simulated time ran out)
  double end_distance_cells = 0.0;
  int steps = 0;
  double max_lag_cells = 0.0;      // the particle's largest arc-length lag behind the group's lead point
  double waited_s = 0.0;           // simulated time by which the pacing held the group back
  bool finished_straight = false;  // the last sample is the path's end, reached by a straight line (end_reach_cells)
};

class StirredFlow {
 public:
  StirredFlow(const FlagGrid& flags, const StirringPath& path, const FluidParams& fluid = {},
              const StirringParams& stirring = {});

  // Runs the simulation from the path's start time until the open outflow absorbs the particle, at most until
  // the group's clock reaches the path's end time plus settle_s (or the time bound), and traces the particle.
  TracedPath run();
  const NavierStokes2D& solver() const { return solver_; }
  const StirringPath& stirringPath() const { return path_; }  // after detourAroundObstacles()
  bool paced() const { return paced_; }                       // the path was detoured: the group is paced
  // Outflow strength at group clock t: outflow_rate * sigmoid((t - t_end) / fade_s); the stirring weight is
  // 1 - sigmoid of the same argument.
  double outflowFraction(double t_s) const;
  // The group clock's rate (0..1) for a particle `lag_cells` behind the lead point.
  double paceRate(double lag_cells) const;

 private:
  void stir(double t_s, double dt);
  void setOutflow(double t_s);
  bool straightThroughFluid(const Vec2& from) const;  // the segment from `from` to the path end: fluid cells only

  FlagGrid flags_;
  StirringPath path_;
  FluidParams fluid_params_;
  StirringParams params_;
  NavierStokes2D solver_;
  Vec2 sink_;
  Vec2 target_end_;  // the given path's end (the detour keeps it)
  bool paced_ = false;
};

// The fluid stirred along `path` over `flags` with each detour clearance of `clearances` in turn (a wider detour
// keeps the group off the no-slip walls, a narrower one passes where a wide one finds no way) until the particle
// reaches the end along the detoured path: the traced path turns as often as that path (turning numbers within
// 0.5: a particle that lost the path and circled once in a recirculation is not taken). Without obstacles on the path
// every clearance stirs the same, so one run. Returns the accepted run, else the last one (accepted == false).
struct StirredRun {
  TracedPath traced;
  std::vector<PathSample> stirred;  // the stirring path after the detour
  double clearance_cells = 0.0;
  double turning_difference = 0.0;  // turning number of the trace minus that of the stirring path
  int runs = 0;
  bool accepted = false;
};
StirredRun stirAroundObstacles(const FlagGrid& flags, const StirringPath& path, const std::vector<double>& clearances,
                               const FluidParams& fluid = {}, StirringParams stirring = {});

// Turning number of a polyline: the total change of its heading over 2 pi, the polyline resampled every `step`
// cells of arc length first (the trace's tiny steps while it waits carry no heading).
double turningNumber(const std::vector<PathSample>& points, double step = 1.0);

}  // namespace aramis::fluid
