#pragma once
// The cells of a fluid grid: fluid or obstacle (scene obstacles and the virtual obstacles of thesis 5.7.5).
// Cell (ix, iy), 0 <= ix < width, 0 <= iy < height, covers [ix, ix+1] x [iy, iy+1] in grid coordinates.
#include <cstdint>
#include <vector>

namespace aramis::fluid {

class FlagGrid {
 public:
  FlagGrid() = default;
  FlagGrid(int width, int height) : width_(width), height_(height), cells_(cellCount(width, height), 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool obstacle(int ix, int iy) const { return cells_[index(ix, iy)] != 0; }
  // Outside the grid counts as obstacle (the walls of the domain).
  bool obstacleOrOutside(int ix, int iy) const {
    return ix < 0 || iy < 0 || ix >= width_ || iy >= height_ || obstacle(ix, iy);
  }
  void setObstacle(int ix, int iy, bool value = true) { cells_[index(ix, iy)] = value ? 1 : 0; }
  int obstacleCount() const;
  bool operator==(const FlagGrid&) const = default;

 private:
  static std::size_t cellCount(int w, int h) { return static_cast<std::size_t>(w) * static_cast<std::size_t>(h); }
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(ix);
  }
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> cells_;
};

// The neighbour rule of thesis 5.7.5 ("all obstacle cells need at least two direct neighbours"), made precise
// as the admissibility condition of staggered-grid obstacle cells (Griebel et al., NaSt2D): no obstacle cell
// may have fluid on two opposite sides (west and east, or south and north). The domain wall counts as
// obstacle. Such an obstacle cell then has an obstacle neighbour in x and one in y, i.e. at least two.
// Violations are repaired by growing the obstacle, never by removing one (removing could hide a collision):
// a cell with fluid west and east turns its east neighbour into an obstacle, one with fluid south and north
// its north neighbour, until no violation is left (a single cell grows into a 2x2 block). Returns the number
// of cells added.
int applyNeighbourRule(FlagGrid& grid);

// Whether every obstacle cell satisfies the rule above.
bool satisfiesNeighbourRule(const FlagGrid& grid);

}  // namespace aramis::fluid
