// The fluid layer (thesis 5.7.4, 5.8; docs/fluid.md): physics invariants of the staggered-grid solver, the
// analytic Poiseuille profile as an independent reference, and the properties the instantiation relies on
// (traced particles stay in the fluid, go around obstacles, reach the end), and the direct pressure solve
// against a dense least-squares reference.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/fluid/navier_stokes.hpp"
#include "aramis/fluid/particle_tracer.hpp"
#include "aramis/fluid/pressure_poisson.hpp"
#include "aramis/fluid/stirred_flow.hpp"
#include "test_support.hpp"

namespace aramis::fluid {
namespace {

FlagGrid randomObstacles(test::Random& rnd, int w, int h, int blocks) {
  FlagGrid g(w, h);
  for (int b = 0; b < blocks; ++b) {
    const int x0 = static_cast<int>(rnd.uniform(0, w - 3)), y0 = static_cast<int>(rnd.uniform(0, h - 3));
    const int bw = static_cast<int>(rnd.uniform(1, 6)), bh = static_cast<int>(rnd.uniform(1, 6));
    for (int y = y0; y < std::min(h, y0 + bh); ++y)
      for (int x = x0; x < std::min(w, x0 + bw); ++x) g.setObstacle(x, y);
  }
  applyNeighbourRule(g);
  return g;
}

StirringPath straightPath(Vec2 a, Vec2 b, double duration_s, int samples = 20) {
  std::vector<PathSample> s;
  for (int k = 0; k < samples; ++k) {
    const double f = static_cast<double>(k) / (samples - 1);
    s.push_back({f * duration_s, a + f * (b - a)});
  }
  return StirringPath(s);
}

// Random forcing on random faces, then steps: the corrected field is divergence free in every fluid cell.
TEST(NavierStokes, DivergenceFreeAfterProjection) {
  test::Random rnd(1);
  for (int c = 0; c < 20; ++c) {
    const FlagGrid flags = randomObstacles(rnd, 30, 24, 6);
    FluidParams params;
    NavierStokes2D ns(flags, params);
    for (int s = 0; s < 5; ++s) {
      for (int k = 0; k < 30; ++k) {
        const int i = static_cast<int>(rnd.uniform(1, 30)), j = static_cast<int>(rnd.uniform(1, 24));
        ns.addUForcing(i, j, 1.0, rnd.uniform(-5, 5));
        ns.addVForcing(i, j, 1.0, rnd.uniform(-5, 5));
      }
      const double dt = ns.stableTimeStep();
      ns.step(dt);
      for (int j = 1; j <= ns.jmax(); ++j)
        for (int i = 1; i <= ns.imax(); ++i)
          if (ns.fluid(i, j)) {
            ASSERT_LT(std::abs(ns.divergenceDefect(i, j)), 1e-6) << "case " << c << " cell " << i << "," << j;
          }
    }
  }
}

// No-slip: the normal velocity is zero on every face touching an obstacle or the wall, and the tangential
// velocity interpolated onto the wall (mean of the fluid face and its mirror) is zero.
TEST(NavierStokes, NoSlipOnObstacleFaces) {
  test::Random rnd(2);
  for (int c = 0; c < 20; ++c) {
    const FlagGrid flags = randomObstacles(rnd, 28, 28, 8);
    NavierStokes2D ns(flags, FluidParams{});
    for (int s = 0; s < 5; ++s) {
      for (int k = 0; k < 30; ++k) {
        const int i = static_cast<int>(rnd.uniform(1, 28)), j = static_cast<int>(rnd.uniform(1, 28));
        ns.addUForcing(i, j, 1.0, rnd.uniform(-5, 5));
        ns.addVForcing(i, j, 1.0, rnd.uniform(-5, 5));
      }
      ns.step(ns.stableTimeStep());
    }
    int walls = 0;
    for (int j = 0; j <= ns.jmax() + 1; ++j)
      for (int i = 0; i <= ns.imax(); ++i) {
        if (ns.fluid(i, j) != ns.fluid(i + 1, j)) {
          ASSERT_EQ(ns.u(i, j), 0.0) << "normal u on wall face " << i << "," << j;
          ++walls;
        }
        // u face between two obstacle cells below a fluid u face: the wall lies between them.
        if (j <= ns.jmax() && !ns.fluid(i, j) && !ns.fluid(i + 1, j) && ns.uFace(i, j + 1)) {
          ASSERT_NEAR(ns.u(i, j) + ns.u(i, j + 1), 0.0, 1e-12);
        }
      }
    for (int j = 0; j <= ns.jmax(); ++j)
      for (int i = 0; i <= ns.imax() + 1; ++i) {
        if (ns.fluid(i, j) != ns.fluid(i, j + 1)) {
          ASSERT_EQ(ns.v(i, j), 0.0) << "normal v on wall face";
        }
        if (i <= ns.imax() && !ns.fluid(i, j) && !ns.fluid(i + 1, j) && ns.vFace(i + 1, j)) {
          ASSERT_NEAR(ns.v(i, j) + ns.v(i + 1, j), 0.0, 1e-12);
        }
      }
    EXPECT_GT(walls, 0);
  }
}

// Channel flow between a source column at the inlet and a sink column at the outlet: away from both ends the
// steady profile is the parabola of plane Poiseuille flow, u(y) = 6 Q y (H - y) / H^3 for the flux Q.
TEST(NavierStokes, PoiseuilleProfile) {
  const int length = 48, height = 12;
  const double flux = 1.2;  // cells^2 / s through the channel
  FlagGrid flags(length, height);
  FluidParams params;
  params.reynolds = 2.0;
  params.tau = 0.8;
  params.dt_max = 10.0;
  NavierStokes2D ns(flags, params);
  std::vector<double> source(ns.uField().size(), 0.0);
  for (int j = 1; j <= height; ++j) {
    source[ns.idx(1, j)] = flux / height;
    source[ns.idx(length, j)] = -flux / height;
  }
  ns.setMassSource(source);
  std::vector<double> previous;
  double change = 1.0;
  for (int s = 0; s < 20000 && change > 1e-11; ++s) {
    previous = ns.uField();
    ns.step(ns.stableTimeStep());
    change = 0.0;
    for (std::size_t k = 0; k < previous.size(); ++k) change = std::max(change, std::abs(ns.uField()[k] - previous[k]));
  }
  ASSERT_LT(change, 1e-9) << "no steady state";
  const double u_max = 6.0 * flux * 0.25 / height;
  for (int i : {length / 2 - 4, length / 2, length / 2 + 4}) {
    for (int j = 1; j <= height; ++j) {
      const double y = j - 0.5;
      const double exact = 6.0 * flux * y * (height - y) / (height * height * height);
      EXPECT_NEAR(ns.u(i, j), exact, 0.02 * u_max) << "x " << i << " y " << y;
      EXPECT_NEAR(ns.v(i, j), 0.0, 1e-3 * u_max);
    }
  }
}

TEST(NeighbourRule, RepairedGridsSatisfyItAndKeepEveryObstacle) {
  test::Random rnd(3);
  for (int c = 0; c < 500; ++c) {
    FlagGrid g(20, 20);
    for (int k = 0; k < 40; ++k)
      g.setObstacle(static_cast<int>(rnd.uniform(0, 20)), static_cast<int>(rnd.uniform(0, 20)));
    const FlagGrid before = g;
    applyNeighbourRule(g);
    ASSERT_TRUE(satisfiesNeighbourRule(g));
    for (int y = 0; y < 20; ++y)
      for (int x = 0; x < 20; ++x) {
        if (before.obstacle(x, y)) {
          ASSERT_TRUE(g.obstacle(x, y));
        }
        if (!g.obstacle(x, y)) continue;
        // the thesis' wording: at least two direct neighbours (the wall counts)
        const int n = g.obstacleOrOutside(x - 1, y) + g.obstacleOrOutside(x + 1, y) + g.obstacleOrOutside(x, y - 1) +
                      g.obstacleOrOutside(x, y + 1);
        ASSERT_GE(n, 2);
      }
  }
  FlagGrid single(10, 10);
  single.setObstacle(4, 4);
  EXPECT_EQ(applyNeighbourRule(single), 3);
  EXPECT_TRUE(single.obstacle(5, 4) && single.obstacle(4, 5) && single.obstacle(5, 5));
}

TEST(GridPlane, MapsBothWays) {
  test::Random rnd(4);
  for (int c = 0; c < 1000; ++c) {
    const kinematics::Vector3 n = rnd.unitVector(), a = rnd.unitVector();
    if (std::abs(n.dot(a)) > 0.99) continue;
    const GridPlane plane(kinematics::Vector3(rnd.uniform(-100, 100), rnd.uniform(900, 1100), rnd.uniform(-100, 100)),
                          n, a, rnd.uniform(10, 40), 50);
    const Vec2 g(rnd.uniform(0, 50), rnd.uniform(0, 50));
    const kinematics::Vector3 p = plane.toBasis(g);
    ASSERT_LT((plane.toGrid(p) - g).norm(), 1e-9);
    ASSERT_LT(std::abs(plane.distanceFromPlane(p)), 1e-9);
    ASSERT_NEAR(plane.axisU().dot(plane.normal()), 0.0, 1e-12);
    ASSERT_NEAR((plane.toBasis({25, 25}) - plane.centre()).norm(), 0.0, 1e-9);
    ASSERT_NEAR((plane.toBasis({50, 0}) - plane.toBasis({0, 0})).norm(), plane.size(), 1e-9);
  }
  EXPECT_THROW(GridPlane::parse("0 0 0 0 1 0 0 1 0 20", 50), std::invalid_argument);
  EXPECT_THROW(GridPlane::parse("0 0 0 0 1 0 1 0", 50), std::invalid_argument);
}

TEST(StirredFlow, ParticleFollowsAStraightPathToItsEnd) {
  const FlagGrid flags(50, 50);
  const StirringPath path = straightPath({8, 25}, {42, 25}, 2.0);
  StirredFlow flow(flags, path);
  const TracedPath traced = flow.run();
  EXPECT_TRUE(traced.reached_end) << traced.end_distance_cells;
  for (const PathSample& s : traced.samples) EXPECT_NEAR(s.xy.y(), 25.0, 1.0);
}

double distanceToPolyline(const StirringPath& p, const Vec2& x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < p.samples().size(); ++k) {
    const Vec2 a = p.samples()[k].xy, b = p.samples()[k + 1].xy;
    const double t = std::clamp((x - a).dot(b - a) / std::max(1e-12, (b - a).squaredNorm()), 0.0, 1.0);
    best = std::min(best, (a + t * (b - a) - x).norm());
  }
  return best;
}

// A winding path (one loop of a shrinking spiral, like tasklet 1.3) without obstacles: the trace stays close
// to the path all along and covers all of it (both directed Hausdorff distances under 1.5 cells).
TEST(StirredFlow, TracesAWindingPathClosely) {
  for (double duration : {1.5, 2.5, 4.0}) {
    std::vector<PathSample> s;
    for (int k = 0; k < 60; ++k) {
      const double f = k / 59.0, a = 2.0 * 3.14159265358979 * f;
      s.push_back({duration * f, Vec2(25 + 14 * std::cos(a) * (1 - 0.3 * f), 25 + 14 * std::sin(a) * (1 - 0.3 * f))});
    }
    const StirringPath path(s);
    StirredFlow flow(FlagGrid(50, 50), path);
    const TracedPath t = flow.run();
    EXPECT_TRUE(t.absorbed);
    EXPECT_TRUE(t.reached_end);
    double off = 0.0, uncovered = 0.0;
    for (const PathSample& q : t.samples) off = std::max(off, distanceToPolyline(path, q.xy));
    for (const PathSample& q : path.samples()) {
      double nearest = std::numeric_limits<double>::infinity();
      for (const PathSample& r : t.samples) nearest = std::min(nearest, (r.xy - q.xy).norm());
      uncovered = std::max(uncovered, nearest);
    }
    EXPECT_LT(off, 1.5) << duration;
    EXPECT_LT(uncovered, 1.5) << duration;
  }
}

// A particle never enters an obstacle cell, whatever the obstacles and the path.
TEST(StirredFlow, ParticleNeverEntersAnObstacle) {
  test::Random rnd(5);
  for (int c = 0; c < 10; ++c) {
    const FlagGrid flags = randomObstacles(rnd, 40, 40, 10);
    const Vec2 a = projectIntoFluid(flags, {rnd.uniform(3, 37), rnd.uniform(3, 37)});
    const Vec2 b(rnd.uniform(3, 37), rnd.uniform(3, 37));
    StirredFlow flow(flags, straightPath(a, b, 1.5));
    for (const PathSample& s : flow.run().samples) {
      ASSERT_FALSE(
          flags.obstacleOrOutside(static_cast<int>(std::floor(s.xy.x())), static_cast<int>(std::floor(s.xy.y()))))
          << "case " << c << " at t " << s.t_s << ": " << s.xy.transpose();
    }
  }
}

// An obstacle on the straight stirring path: the traced path goes around it and still reaches the end.
TEST(StirredFlow, GoesAroundAnObstacleOnThePath) {
  FlagGrid flags(50, 50);
  for (int y = 21; y < 29; ++y)
    for (int x = 22; x < 28; ++x) flags.setObstacle(x, y);
  const StirringPath path = straightPath({6, 25}, {44, 25}, 2.5);
  StirredFlow flow(flags, path);
  const TracedPath traced = flow.run();
  double max_offset = 0.0;
  for (const PathSample& s : traced.samples) {
    ASSERT_FALSE(flags.obstacleOrOutside(static_cast<int>(s.xy.x()), static_cast<int>(s.xy.y())));
    max_offset = std::max(max_offset, std::abs(s.xy.y() - 25.0));
  }
  EXPECT_GE(max_offset, 4.0);  // around the block (its half height is 4 cells)
  EXPECT_TRUE(traced.reached_end) << traced.end_distance_cells;
}

// The direct pressure solve against an independent dense reference: the minimum-norm least-squares solution
// of the same Neumann stencil (complete orthogonal decomposition) on random grids, whose obstacles also cut
// off regions of fluid. Both satisfy every cell's equation (the right side's mean removed per region), and
// they may differ only by a constant per region: every pressure difference between fluid neighbours agrees.
TEST(PressurePoisson, MatchesADenseLeastSquaresReferenceOnEveryRegion) {
  test::Random rnd(7);
  int multi_region = 0;
  for (int c = 0; c < 30; ++c) {
    const int w = 6 + static_cast<int>(rnd.uniform(0, 10)), h = 5 + static_cast<int>(rnd.uniform(0, 10));
    std::vector<std::uint8_t> fluid(static_cast<std::size_t>((w + 2) * (h + 2)), 0);
    const auto at = [w](int i, int j) { return static_cast<std::size_t>(j * (w + 2) + i); };
    for (int j = 1; j <= h; ++j)
      for (int i = 1; i <= w; ++i) fluid[at(i, j)] = rnd.uniform(0, 1) < 0.3 ? 0 : 1;
    const PressurePoisson solver(fluid, w, h);
    multi_region += solver.regions() > 1 ? 1 : 0;
    std::vector<double> rhs(fluid.size(), 0.0), p(fluid.size(), 0.0);
    std::vector<int> unknown(fluid.size(), -1);
    int n = 0;
    for (std::size_t k = 0; k < fluid.size(); ++k) {
      if (fluid[k]) unknown[k] = n++, rhs[k] = rnd.uniform(-3, 3);
    }
    solver.solve(rhs, p);
    // Reference: lap x = rhs - (the projection of rhs onto the stencil's null space), by least squares.
    Eigen::MatrixXd lap = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd b(n);
    const int stride = w + 2;
    for (std::size_t k = 0; k < fluid.size(); ++k) {
      if (!fluid[k]) continue;
      b[unknown[k]] = rhs[k];
      for (const std::size_t nb : {k + 1, k - 1, k + stride, k - stride})
        if (fluid[nb]) lap(unknown[k], unknown[nb]) += 1.0, lap(unknown[k], unknown[k]) -= 1.0;
    }
    const Eigen::VectorXd x = lap.completeOrthogonalDecomposition().solve(b);
    const Eigen::VectorXd compatible = lap * x;  // rhs less its mean per region
    for (std::size_t k = 0; k < fluid.size(); ++k) {
      if (!fluid[k]) continue;
      double lp = 0.0;
      for (const std::size_t nb : {k + 1, k - 1, k + stride, k - stride})
        if (fluid[nb]) lp += p[nb] - p[k];
      ASSERT_NEAR(lp, compatible[unknown[k]], 1e-9) << "case " << c << " cell " << k;
      for (const std::size_t nb : {k + 1, k + stride}) {
        if (fluid[nb]) {
          ASSERT_NEAR(p[nb] - p[k], x[unknown[nb]] - x[unknown[k]], 1e-9) << "case " << c;
        }
      }
    }
  }
  EXPECT_GT(multi_region, 5);  // the cut-off regions were exercised
}

}  // namespace
}  // namespace aramis::fluid
