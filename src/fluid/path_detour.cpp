#include "aramis/fluid/path_detour.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace aramis::fluid {

namespace {

constexpr double kResampleCells = 0.25;

// Cells at least `clearance` (Chebyshev, in whole cells) from every obstacle cell.
std::vector<std::uint8_t> freeCells(const FlagGrid& flags, int clearance) {
  const int w = flags.width(), h = flags.height();
  std::vector<std::uint8_t> free(static_cast<std::size_t>(w * h), 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool ok = true;
      for (int dy = -clearance; dy <= clearance && ok; ++dy)
        for (int dx = -clearance; dx <= clearance && ok; ++dx) {
          const int nx = x + dx, ny = y + dy;
          if (nx >= 0 && ny >= 0 && nx < w && ny < h) ok = !flags.obstacle(nx, ny);
        }
      free[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = ok ? 1 : 0;
    }
  return free;
}

// Dijkstra on the 8-connected free cells; returns cell centres from a to b (inclusive), empty if none.
std::vector<Vec2> route(const std::vector<std::uint8_t>& free, int w, int h, int a, int b) {
  std::vector<double> dist(free.size(), std::numeric_limits<double>::infinity());
  std::vector<int> from(free.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  dist[static_cast<std::size_t>(a)] = 0.0;
  open.push({0.0, a});
  while (!open.empty()) {
    const auto [d, c] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(c)]) continue;
    if (c == b) break;
    const int cx = c % w, cy = c / w;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int nx = cx + dx, ny = cy + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const int n = ny * w + nx;
        if (!free[static_cast<std::size_t>(n)]) continue;
        // no corner cutting between two blocked cells
        if (dx != 0 && dy != 0 &&
            (!free[static_cast<std::size_t>(cy) * static_cast<std::size_t>(w) + static_cast<std::size_t>(nx)] ||
             !free[static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) + static_cast<std::size_t>(cx)]))
          continue;
        const double nd = d + ((dx != 0 && dy != 0) ? std::sqrt(2.0) : 1.0);
        if (nd < dist[static_cast<std::size_t>(n)]) {
          dist[static_cast<std::size_t>(n)] = nd;
          from[static_cast<std::size_t>(n)] = c;
          open.push({nd, n});
        }
      }
  }
  std::vector<Vec2> cells;
  if (!std::isfinite(dist[static_cast<std::size_t>(b)])) return cells;
  for (int c = b; c != -1; c = from[static_cast<std::size_t>(c)]) {
    const int row = c / w;  // the cell's centre: column and row plus one half
    cells.emplace_back(c % w + 0.5, row + 0.5);
  }
  std::reverse(cells.begin(), cells.end());
  return cells;
}

// The fluid cells within `radius` cells of `g` become free too: the path's start and end are fluid by
// construction, but may lie closer to an obstacle than the clearance (a detour must still reach them).
void freeAround(const FlagGrid& flags, const Vec2& g, double radius, std::vector<std::uint8_t>& free) {
  const int w = flags.width(), h = flags.height();
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (!flags.obstacle(x, y) && (Vec2(x + 0.5, y + 0.5) - g).norm() <= radius)
        free[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] = 1;
}

bool freeAt(const std::vector<std::uint8_t>& free, int w, int h, const Vec2& p) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  return x >= 0 && y >= 0 && x < w && y < h &&
         free[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] != 0;
}

bool segmentFree(const std::vector<std::uint8_t>& free, int w, int h, const Vec2& a, const Vec2& b) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.2)));
  for (int k = 0; k <= n; ++k)
    if (!freeAt(free, w, h, a + (b - a) * (static_cast<double>(k) / n))) return false;
  return true;
}

// The route pulled taut (each point joined to the farthest later one in sight through free cells), then its corners
// cut (Chaikin, where the cut stays free): the group stirring round a right-angled corner of the cell route drives a
// vortex into it that catches the particle.
std::vector<Vec2> smoothRoute(const std::vector<Vec2>& route, const std::vector<std::uint8_t>& free, int w, int h) {
  std::vector<Vec2> taut{route.front()};
  std::size_t i = 0;
  while (i + 1 < route.size()) {
    std::size_t j = route.size() - 1;
    while (j > i + 1 && !segmentFree(free, w, h, route[i], route[j])) --j;
    taut.push_back(route[j]);
    i = j;
  }
  for (int pass = 0; pass < 3 && taut.size() > 2; ++pass) {
    std::vector<Vec2> cut{taut.front()};
    for (std::size_t k = 1; k + 1 < taut.size(); ++k) {
      const Vec2 a = 0.75 * taut[k] + 0.25 * taut[k - 1], b = 0.75 * taut[k] + 0.25 * taut[k + 1];
      if (segmentFree(free, w, h, a, b)) {
        cut.push_back(a);
        cut.push_back(b);
      } else {
        cut.push_back(taut[k]);
      }
    }
    cut.push_back(taut.back());
    taut = std::move(cut);
  }
  // resampled every half cell, so that the stirring group's spacing sees the curve
  std::vector<Vec2> out{taut.front()};
  for (std::size_t k = 1; k < taut.size(); ++k) {
    const int n = std::max(1, static_cast<int>(std::ceil((taut[k] - taut[k - 1]).norm() / 0.5)));
    for (int m = 1; m <= n; ++m) out.emplace_back(taut[k - 1] + (taut[k] - taut[k - 1]) * (static_cast<double>(m) / n));
  }
  return out;
}

}  // namespace

StirringPath detourAroundObstacles(const StirringPath& path, const FlagGrid& flags, double clearance_cells) {
  const int w = flags.width(), h = flags.height();
  auto free = freeCells(flags, static_cast<int>(std::ceil(clearance_cells)));
  freeAround(flags, path.start(), clearance_cells + 1.5, free);
  freeAround(flags, path.end(), clearance_cells + 1.5, free);
  auto cellOf = [&](const Vec2& p) {
    const int x = std::clamp(static_cast<int>(std::floor(p.x())), 0, w - 1);
    const int y = std::clamp(static_cast<int>(std::floor(p.y())), 0, h - 1);
    return y * w + x;
  };
  // Resample by arc length, keeping the time of each point.
  const int n = std::max(2, static_cast<int>(std::ceil(path.length() / kResampleCells)) + 1);
  std::vector<PathSample> fine;
  std::vector<std::uint8_t> blocked;
  bool any_blocked = false;
  for (int k = 0; k < n; ++k) {
    const double s = path.length() * k / (n - 1);
    // time at arc length s: invert arcAtTime by bisection (monotone)
    double lo = path.startTime(), hi = path.endTime();
    for (int it = 0; it < 50; ++it) {
      const double mid = 0.5 * (lo + hi);
      (path.arcAtTime(mid) < s ? lo : hi) = mid;
    }
    const double t = k == 0 ? path.startTime() : (k == n - 1 ? path.endTime() : 0.5 * (lo + hi));
    const Vec2 p = path.pointAtArc(s);
    fine.push_back({t, p});
    const bool b = !free[static_cast<std::size_t>(cellOf(p))];
    blocked.push_back(b ? 1 : 0);
    any_blocked = any_blocked || b;
  }
  if (!any_blocked) return path;
  std::vector<PathSample> out;
  int k = 0;
  while (k < n) {
    if (!blocked[static_cast<std::size_t>(k)]) {
      out.push_back(fine[static_cast<std::size_t>(k)]);
      ++k;
      continue;
    }
    int e = k;
    while (e < n && blocked[static_cast<std::size_t>(e)]) ++e;
    // run [k, e): needs a free sample on both sides to be detoured; else keep the samples (projected later)
    std::vector<Vec2> cells;
    if (k > 0 && e < n)
      cells = route(free, w, h, cellOf(fine[static_cast<std::size_t>(k - 1)].xy),
                    cellOf(fine[static_cast<std::size_t>(e)].xy));
    if (cells.size() >= 2) {
      cells.front() = fine[static_cast<std::size_t>(k - 1)].xy;  // from and to the path itself, not cell centres
      cells.back() = fine[static_cast<std::size_t>(e)].xy;
      cells = smoothRoute(cells, free, w, h);
    }
    if (cells.size() >= 2) {
      const double t0 = fine[static_cast<std::size_t>(k - 1)].t_s, t1 = fine[static_cast<std::size_t>(e)].t_s;
      const std::size_t m = cells.size();
      for (std::size_t c = 1; c + 1 < m; ++c)
        out.push_back({t0 + (t1 - t0) * static_cast<double>(c) / static_cast<double>(m - 1), cells[c]});
    } else {
      for (int r = k; r < e; ++r) out.push_back(fine[static_cast<std::size_t>(r)]);
    }
    k = e;
  }
  // Drop points that would not advance in time (guards the strictly increasing contract).
  std::vector<PathSample> strict;
  for (const PathSample& p : out)
    if (strict.empty() || p.t_s > strict.back().t_s) strict.push_back(p);
  if (strict.size() < 2) return path;
  return StirringPath(std::move(strict));
}

}  // namespace aramis::fluid
