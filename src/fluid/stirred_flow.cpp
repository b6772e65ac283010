#include "aramis/fluid/stirred_flow.hpp"

#include <algorithm>
#include <cmath>

#include "aramis/fluid/particle_tracer.hpp"
#include "aramis/fluid/path_detour.hpp"
#include "aramis/kinematics/frame.hpp"

namespace aramis::fluid {

StirredFlow::StirredFlow(const FlagGrid& flags, const StirringPath& path, const FluidParams& fluid,
                         const StirringParams& stirring)
    : flags_(flags),
      path_(detourAroundObstacles(path, flags, stirring.detour_clearance_cells)),
      fluid_params_(fluid),
      params_(stirring),
      solver_(flags_, fluid_params_),
      sink_(projectIntoFluid(flags_, path.end())),
      target_end_(path.end()),
      paced_(path_.samples().size() != path.samples().size() ||
             !std::equal(path_.samples().begin(), path_.samples().end(), path.samples().begin(),
                         [](const PathSample& a, const PathSample& b) { return a.t_s == b.t_s && a.xy == b.xy; })) {}

double StirredFlow::outflowFraction(double t_s) const {
  return 1.0 / (1.0 + std::exp(-(t_s - path_.endTime()) / params_.fade_s));
}

// The group: group_points points centred on the lead point of the path at time t, moving with the path's
// velocity there; each point relaxes the four nearest u and v faces (bilinear weights) towards it.
void StirredFlow::stir(double t_s, double dt) {
  const double weight_in_time = 1.0 - outflowFraction(t_s);
  const double lead = path_.arcAtTime(t_s);
  const double speed = path_.speedAtTime(std::min(t_s, path_.endTime()));
  const double relax = std::min(1.0, params_.forcing_rate_per_s * dt) * weight_in_time;
  if (relax <= 0.0) return;
  const int n = params_.group_points;
  for (int k = 0; k < n; ++k) {
    const double s = lead - (k - params_.group_lead * (n - 1)) * params_.group_spacing_cells;
    if (s < 0.0 || s > path_.length()) continue;
    // A smooth window over the group: full weight at its centre, falling off towards both ends.
    const double window = std::pow(std::sin(kinematics::kPi * (k + 0.5) / n), 2.0);
    // Thesis 5.7.4: a stirring point outside the fluid is projected to the nearest fluid point.
    const Vec2 p = projectIntoFluid(flags_, path_.pointAtArc(s));
    const Vec2 vel = speed * path_.tangentAtArc(s);
    // u faces at (i, j - 0.5)
    {
      const double gx = p.x(), gy = p.y() + 0.5;
      const int i0 = static_cast<int>(std::floor(gx)), j0 = static_cast<int>(std::floor(gy));
      const double fx = gx - i0, fy = gy - j0;
      solver_.addUForcing(i0, j0, relax * window * (1 - fx) * (1 - fy), vel.x());
      solver_.addUForcing(i0 + 1, j0, relax * window * fx * (1 - fy), vel.x());
      solver_.addUForcing(i0, j0 + 1, relax * window * (1 - fx) * fy, vel.x());
      solver_.addUForcing(i0 + 1, j0 + 1, relax * window * fx * fy, vel.x());
    }
    {
      const double gx = p.x() + 0.5, gy = p.y();
      const int i0 = static_cast<int>(std::floor(gx)), j0 = static_cast<int>(std::floor(gy));
      const double fx = gx - i0, fy = gy - j0;
      solver_.addVForcing(i0, j0, relax * window * (1 - fx) * (1 - fy), vel.y());
      solver_.addVForcing(i0 + 1, j0, relax * window * fx * (1 - fy), vel.y());
      solver_.addVForcing(i0, j0 + 1, relax * window * (1 - fx) * fy, vel.y());
      solver_.addVForcing(i0 + 1, j0 + 1, relax * window * fx * fy, vel.y());
    }
  }
}

// The outflow: a sink in the fluid cell at the path end, compensated by a uniform source over all other
// fluid cells so that the Neumann pressure problem stays solvable (the domain is closed).
void StirredFlow::setOutflow(double t_s) {
  const double q = params_.outflow_rate * outflowFraction(t_s);
  std::vector<double> source(solver_.uField().size(), 0.0);
  const int si = static_cast<int>(std::floor(sink_.x())) + 1, sj = static_cast<int>(std::floor(sink_.y())) + 1;
  const int others = solver_.fluidCellCount() - 1;
  if (others > 0 && q > 0.0) {
    for (int j = 1; j <= solver_.jmax(); ++j)
      for (int i = 1; i <= solver_.imax(); ++i)
        if (solver_.fluid(i, j)) source[solver_.idx(i, j)] = (i == si && j == sj) ? -q : q / others;
  }
  solver_.setMassSource(std::move(source));
}

double StirredFlow::paceRate(double lag_cells) const {
  const double span = std::max(params_.pace_stop_cells - params_.pace_lag_cells, 1e-9);
  return std::clamp((params_.pace_stop_cells - lag_cells) / span, 0.0, 1.0);
}

TracedPath StirredFlow::run() {
  TracedPath out;
  const ParticleTracer tracer(flags_, solver_);
  Vec2 particle = projectIntoFluid(flags_, path_.start());  // the detour keeps start and end
  double t = path_.startTime();                             // simulated time
  double clock = path_.startTime();                         // the group's clock (pacing)
  const double clock_end = path_.endTime() + params_.settle_s;
  const double t_bound =
      path_.startTime() + params_.max_time_factor * (path_.endTime() - path_.startTime()) + params_.settle_s;
  const double ahead = params_.group_lead * (params_.group_points - 1) * params_.group_spacing_cells + 2.0;
  double particle_arc = 0.0;
  out.samples.push_back({t, particle});
  std::vector<double> u0, v0;
  while (clock < clock_end - 1e-12 && t < t_bound - 1e-12) {
    // The CFL condition includes the stirring velocity that the step is about to impose.
    const double speed = path_.speedAtTime(std::min(clock, path_.endTime()));
    double dt = std::min({solver_.stableTimeStep(), clock_end - clock, t_bound - t});
    if (speed > 0.0) dt = std::min(dt, fluid_params_.tau / speed);
    const double lead = path_.arcAtTime(clock);
    particle_arc = path_.nearestArcWithin(particle, particle_arc - 2.0, lead + ahead);
    const double lag = lead - particle_arc;
    out.max_lag_cells = std::max(out.max_lag_cells, lag);
    const double rate = paced_ ? paceRate(lag) : 1.0;
    out.waited_s += (1.0 - rate) * dt;
    stir(clock, dt);
    setOutflow(clock + rate * dt);
    u0 = solver_.uField();
    v0 = solver_.vField();
    solver_.step(dt);
    particle = tracer.advance(u0, v0, solver_.uField(), solver_.vField(), t, t + dt, particle);
    t += dt;
    clock += rate * dt;
    out.samples.push_back({t, particle});
    ++out.steps;
    // The outflow absorbs the particle once it is open: that stops the particle at the right place (5.8).
    if (outflowFraction(clock) >= 0.5 && (particle - sink_).norm() <= params_.absorb_radius_cells) {
      out.absorbed = true;
      break;
    }
  }
  out.end_distance_cells = (particle - target_end_).norm();
  out.reached_end = out.end_distance_cells <= params_.end_tolerance_cells;
  if (!out.reached_end && out.end_distance_cells <= params_.end_reach_cells && straightThroughFluid(particle)) {
    out.samples.push_back(
        {t + out.end_distance_cells / std::max(path_.speedAtTime(path_.endTime()), 1.0), target_end_});
    out.finished_straight = true;
    out.reached_end = true;
  }
  return out;
}

bool StirredFlow::straightThroughFluid(const Vec2& from) const {
  const int n = std::max(1, static_cast<int>(std::ceil((target_end_ - from).norm() / 0.1)));
  for (int k = 0; k <= n; ++k) {
    const Vec2 p = from + (target_end_ - from) * (static_cast<double>(k) / n);
    if (flags_.obstacleOrOutside(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y()))))
      return false;
  }
  return true;
}

double turningNumber(const std::vector<PathSample>& points, double step) {
  std::vector<Vec2> resampled;
  double since = 0.0;
  for (const PathSample& p : points) {
    if (!resampled.empty()) since += (p.xy - resampled.back()).norm();
    if (resampled.empty() || since >= step) {
      resampled.push_back(p.xy);
      since = 0.0;
    }
  }
  double total = 0.0;
  for (std::size_t k = 2; k < resampled.size(); ++k) {
    const Vec2 a = resampled[k - 1] - resampled[k - 2], b = resampled[k] - resampled[k - 1];
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return total / (2.0 * kinematics::kPi);
}

StirredRun stirAroundObstacles(const FlagGrid& flags, const StirringPath& path, const std::vector<double>& clearances,
                               const FluidParams& fluid, StirringParams stirring) {
  StirredRun run;
  for (const double clearance : clearances) {
    stirring.detour_clearance_cells = clearance;
    StirredFlow flow(flags, path, fluid, stirring);
    run.traced = flow.run();
    run.stirred = flow.stirringPath().samples();
    run.clearance_cells = clearance;
    run.turning_difference = turningNumber(run.traced.samples) - turningNumber(run.stirred);
    ++run.runs;
    run.accepted = run.traced.reached_end && std::abs(run.turning_difference) < 0.5;
    if (run.accepted || !flow.paced()) break;
  }
  return run;
}

}  // namespace aramis::fluid
