// The stirring path's nearest-point search, the detour round obstacles and the group's pacing (docs/fluid.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/fluid/path_detour.hpp"
#include "aramis/fluid/stirred_flow.hpp"
#include "test_support.hpp"

namespace aramis::fluid {
namespace {

// One and a half turns of a circle of radius 17 cells round the grid centre, 10 cells/s, starting at the left: the
// shape of the knot's winding (tasklet 1.3), which passes its first half turn twice.
StirringPath windingPath(int turns_x2 = 3) {
  std::vector<PathSample> s;
  const int n = 40 * turns_x2;
  const double length = 17.0 * 3.14159265358979 * turns_x2;
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n, a = 3.14159265358979 * (1.0 - turns_x2 * f);
    s.push_back({f * length / 10.0, Vec2(25.0 + 17.0 * std::cos(a), 25.0 + 17.0 * std::sin(a))});
  }
  return StirringPath(s);
}

// A square block of obstacle cells, `half` cells each side of the cell holding `c`.
void blockAround(FlagGrid& flags, const Vec2& c, int half) {
  const int cx = static_cast<int>(std::floor(c.x())), cy = static_cast<int>(std::floor(c.y()));
  for (int y = cy - half; y <= cy + half; ++y)
    for (int x = cx - half; x <= cx + half; ++x)
      if (x >= 0 && y >= 0 && x < flags.width() && y < flags.height()) flags.setObstacle(x, y);
}

bool inObstacle(const FlagGrid& flags, const Vec2& p) {
  return flags.obstacleOrOutside(static_cast<int>(std::floor(p.x())), static_cast<int>(std::floor(p.y())));
}

double turnsAroundCentre(const std::vector<PathSample>& samples) {
  double total = 0.0;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    const Vec2 a = samples[k - 1].xy - Vec2(25, 25), b = samples[k].xy - Vec2(25, 25);
    total += std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
  }
  return total / (2.0 * 3.14159265358979);
}

// Against a dense sampling of the window: no sampled point of the window is nearer than the one returned, and the
// returned arc lies in the window.
TEST(StirringPath, NearestArcWithinAWindowIsTheNearestPointOfTheWindow) {
  test::Random rnd(41);
  for (int c = 0; c < 200; ++c) {
    std::vector<PathSample> s(12);
    for (int k = 0; k < 12; ++k)
      s[static_cast<std::size_t>(k)] = {0.1 * k, Vec2(rnd.uniform(0, 40), rnd.uniform(0, 40))};
    const StirringPath path(s);
    const double lo = rnd.uniform(-5.0, path.length()), hi = lo + rnd.uniform(0.0, 0.5 * path.length());
    const Vec2 p(rnd.uniform(0, 40), rnd.uniform(0, 40));
    const double arc = path.nearestArcWithin(p, lo, hi);
    const double a = std::clamp(lo, 0.0, path.length()), b = std::clamp(hi, a, path.length());
    ASSERT_GE(arc, a - 1e-9);
    ASSERT_LE(arc, b + 1e-9);
    const double found = (path.pointAtArc(arc) - p).norm();
    for (int k = 0; k <= 4000; ++k)
      ASSERT_GE((path.pointAtArc(a + (b - a) * k / 4000.0) - p).norm(), found - 1e-9) << "case " << c;
  }
}

// A block just before the path's end, closer to it than the clearance: the detour still ends at the path's end, and
// every point of the detour lies in fluid.
TEST(PathDetour, ReachesAnEndCloserToAnObstacleThanTheClearance) {
  test::Random rnd(42);
  for (int c = 0; c < 20; ++c) {
    const Vec2 a(6.5, rnd.uniform(15, 35)), b(43.5, rnd.uniform(15, 35));
    std::vector<PathSample> s;
    for (int k = 0; k <= 20; ++k) s.push_back({0.2 * k, a + (b - a) * (k / 20.0)});
    const StirringPath path(s);
    FlagGrid flags(50, 50);
    const Vec2 dir = (b - a).normalized();
    blockAround(flags, b - 4.0 * dir, 1);  // 1.5 cells from the end to the block's far side at most
    const double clearance = rnd.uniform(1.0, 3.0);
    const StirringPath d = detourAroundObstacles(path, flags, clearance);
    EXPECT_EQ(d.end(), path.end()) << "case " << c;
    EXPECT_EQ(d.start(), path.start()) << "case " << c;
    for (const PathSample& q : d.samples()) ASSERT_FALSE(inObstacle(flags, q.xy)) << "case " << c;
    EXPECT_GT(d.length(), path.length()) << "case " << c << ": no detour";
  }
}

// The turning number that the detour ladder compares: n turns of a circle (either way, any radius and sampling) turn
// n times, a small loop added to a straight line once, a zigzag by less than the ladder's half turn.
TEST(StirredFlow, TurningNumberCountsLoopsNotWiggles) {
  test::Random rnd(44);
  for (int c = 0; c < 20; ++c) {
    const int turns = 1 + c % 3;
    const double sign = c % 2 == 0 ? 1.0 : -1.0, radius = rnd.uniform(4.0, 20.0);
    std::vector<PathSample> circle;
    const int n = static_cast<int>(rnd.uniform(40, 400)) * turns;
    for (int k = 0; k <= n; ++k) {
      const double a = sign * 2.0 * 3.14159265358979 * turns * k / n;
      circle.push_back({0.01 * k, Vec2(25 + radius * std::cos(a), 25 + radius * std::sin(a))});
    }
    EXPECT_NEAR(turningNumber(circle), sign * turns, 0.05) << "case " << c;
  }
  std::vector<PathSample> loop, zigzag;
  for (int k = 0; k <= 200; ++k) {
    const double x = 0.2 * k;
    const double a = k >= 80 && k <= 120 ? 2.0 * 3.14159265358979 * (k - 80) / 40.0 : 0.0;
    loop.push_back({0.01 * k, Vec2(x + 3.0 * std::sin(a), 10.0 + 3.0 * (1.0 - std::cos(a)))});
    zigzag.push_back({0.01 * k, Vec2(x, 10.0 + (k % 10 < 5 ? 0.5 : -0.5))});
  }
  EXPECT_NEAR(std::abs(turningNumber(loop)), 1.0, 0.1);
  EXPECT_LT(std::abs(turningNumber(zigzag)), 0.5);  // first to last heading only: under the ladder's 0.5
}

// A particle that the simulated time leaves short of the end (no settle time after the path's end here) finishes
// along a straight line through fluid when it is within end_reach_cells of the end, and not otherwise.
TEST(StirredFlow, AParticleHeldUpShortOfTheEndFinishesStraightWithinReach) {
  std::vector<PathSample> s;
  for (int k = 0; k <= 20; ++k) s.push_back({0.15 * k, Vec2(6.0 + 1.9 * k, 25.0)});
  const StirringPath path(s);
  StirringParams short_of_end;
  short_of_end.settle_s = 0.0;
  short_of_end.end_reach_cells = 0.0;
  const TracedPath held = StirredFlow(FlagGrid(50, 50), path, {}, short_of_end).run();
  ASSERT_FALSE(held.reached_end);
  ASSERT_GT(held.end_distance_cells, short_of_end.end_tolerance_cells);
  StirringParams within = short_of_end;
  within.end_reach_cells = held.end_distance_cells + 0.5;
  const TracedPath finished = StirredFlow(FlagGrid(50, 50), path, {}, within).run();
  EXPECT_TRUE(finished.reached_end);
  EXPECT_TRUE(finished.finished_straight);
  EXPECT_EQ(finished.samples.back().xy, path.end());
  EXPECT_GT(finished.samples.back().t_s, finished.samples[finished.samples.size() - 2].t_s);
  StirringParams beyond = short_of_end;
  beyond.end_reach_cells = held.end_distance_cells - 0.5;
  EXPECT_FALSE(StirredFlow(FlagGrid(50, 50), path, {}, beyond).run().reached_end);
}

// Without an obstacle on the path the group is not paced: the clock is the simulated time.
TEST(StirredFlow, AFreePathIsNotPaced) {
  StirredFlow flow(FlagGrid(50, 50), windingPath(1));
  const TracedPath t = flow.run();
  EXPECT_FALSE(flow.paced());
  EXPECT_EQ(t.waited_s, 0.0);
  EXPECT_TRUE(t.reached_end) << t.end_distance_cells;
}

// Obstacles on the winding (the knot's 1.3): the paced group carries the particle round the block to the end, the
// particle never in an obstacle and winding round the centre as the path does. Stirred along the detour by the
// simulated time alone, the particle is left behind by the group (the test checks that it would fail so).
TEST(StirredFlow, APacedGroupCarriesTheParticleRoundObstaclesOnAWinding) {
  test::Random rnd(43);
  const StirringPath path = windingPath();
  int unpaced_failures = 0;
  for (int c = 0; c < 6; ++c) {
    FlagGrid flags(50, 50);
    // on the path, but not over its start (passed again after one turn) or its end
    double at = 0.0;
    do at = rnd.uniform(0.15, 0.85) * path.length();
    while (std::abs(at - 2.0 * 3.14159265358979 * 17.0) < 12.0);
    blockAround(flags, path.pointAtArc(at) + rnd.uniform(-1.0, 1.0) * Vec2(1, 1), 3);
    const StirredRun r = stirAroundObstacles(flags, path, {1.0, 2.0, 3.0});
    const TracedPath& t = r.traced;
    StirredFlow flow(flags, path);
    ASSERT_TRUE(flow.paced()) << "case " << c;
    EXPECT_TRUE(r.accepted) << "case " << c << " (block at arc " << at << "): " << t.end_distance_cells
                            << " cells short, turning difference " << r.turning_difference;
    EXPECT_TRUE(t.reached_end) << "case " << c;
    for (const PathSample& q : t.samples) ASSERT_FALSE(inObstacle(flags, q.xy)) << "case " << c;
    EXPECT_NEAR(turnsAroundCentre(t.samples), turnsAroundCentre(path.samples()), 0.25) << "case " << c;
    StirringParams unpaced;
    unpaced.pace_lag_cells = unpaced.pace_stop_cells = std::numeric_limits<double>::infinity();
    unpaced_failures += stirAroundObstacles(flags, path, {1.0, 2.0, 3.0}, {}, unpaced).accepted ? 0 : 1;
  }
  EXPECT_GT(unpaced_failures, 0);
}

}  // namespace
}  // namespace aramis::fluid
