#pragma once
// The pressure Poisson equation of NavierStokes2D solved directly: lap p = rhs on the fluid cells with
// homogeneous Neumann conditions (only fluid neighbours enter the 5-point stencil, the eps coefficients of
// NaSt2D). The obstacle layout is fixed for the life of a solver, so the matrix is factored once (sparse
// LDL^T with a fill-reducing ordering) and every time step costs one forward and one backward substitution
// instead of a few dozen SOR sweeps to a tolerance.
//
// The Neumann problem is singular: p is defined up to a constant on every connected region of fluid. The
// right side's mean is removed per region (its compatibility condition), and the first cell of every region
// (row-major order) is pinned to p = 0, which leaves a symmetric positive definite system for the others.
// The pinned cell's own equation then holds as well (the rows of a region sum to zero).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace aramis::fluid {

class PressurePoisson {
 public:
  // fluid: one flag per cell of a (width + 2) x (height + 2) array with a ghost layer (index j * (width + 2)
  // + i, 1 <= i <= width, 1 <= j <= height; the ghost cells must be 0).
  PressurePoisson(const std::vector<std::uint8_t>& fluid, int width, int height);
  ~PressurePoisson();
  PressurePoisson(const PressurePoisson&) = delete;
  PressurePoisson& operator=(const PressurePoisson&) = delete;

  // Solves lap p = rhs (rhs and p on the same padded array; rhs is read on fluid cells only, its mean
  // removed per region first). p is written on fluid cells; other entries are left as they are.
  void solve(const std::vector<double>& rhs, std::vector<double>& p) const;

  int regions() const { return static_cast<int>(region_cells_.size()); }

 private:
  struct Factor;
  void numberRegions(const std::vector<std::uint8_t>& fluid, int width, int height);
  void factor(const std::vector<std::uint8_t>& fluid, int width);

  std::vector<std::size_t> cells_;   // padded index of every fluid cell, row-major
  std::vector<int> region_;          // region of every fluid cell (parallel to cells_)
  std::vector<int> unknown_;         // unknown number of every fluid cell, -1 where pinned
  std::vector<int> region_cells_;    // cells per region
  std::vector<std::size_t> pinned_;  // padded index of every region's pinned cell
  std::unique_ptr<Factor> factor_;
  mutable std::vector<double> region_mean_;
};

}  // namespace aramis::fluid
