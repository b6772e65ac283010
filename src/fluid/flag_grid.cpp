#include "aramis/fluid/flag_grid.hpp"

#include <algorithm>

namespace aramis::fluid {

namespace {

bool fluidAt(const FlagGrid& g, int ix, int iy) { return !g.obstacleOrOutside(ix, iy); }

}  // namespace

int FlagGrid::obstacleCount() const {
  return static_cast<int>(std::count(cells_.begin(), cells_.end(), std::uint8_t{1}));
}

bool satisfiesNeighbourRule(const FlagGrid& grid) {
  for (int iy = 0; iy < grid.height(); ++iy)
    for (int ix = 0; ix < grid.width(); ++ix) {
      if (!grid.obstacle(ix, iy)) continue;
      if (fluidAt(grid, ix - 1, iy) && fluidAt(grid, ix + 1, iy)) return false;
      if (fluidAt(grid, ix, iy - 1) && fluidAt(grid, ix, iy + 1)) return false;
    }
  return true;
}

int applyNeighbourRule(FlagGrid& grid) {
  int added = 0;
  bool changed = true;
  while (changed) {  // terminates: obstacles only grow and the grid is finite
    changed = false;
    for (int iy = 0; iy < grid.height(); ++iy)
      for (int ix = 0; ix < grid.width(); ++ix) {
        if (!grid.obstacle(ix, iy)) continue;
        if (fluidAt(grid, ix - 1, iy) && fluidAt(grid, ix + 1, iy)) {
          grid.setObstacle(ix + 1, iy);
          ++added;
          changed = true;
        }
        if (fluidAt(grid, ix, iy - 1) && fluidAt(grid, ix, iy + 1)) {
          grid.setObstacle(ix, iy + 1);
          ++added;
          changed = true;
        }
      }
  }
  return added;
}

}  // namespace aramis::fluid
