#include "aramis/fluid/pressure_poisson.hpp"

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <stdexcept>

namespace aramis::fluid {

struct PressurePoisson::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
  mutable Eigen::VectorXd b, x;
};

PressurePoisson::PressurePoisson(const std::vector<std::uint8_t>& fluid, int width, int height)
    : factor_(std::make_unique<Factor>()) {
  numberRegions(fluid, width, height);
  factor(fluid, width);
}

PressurePoisson::~PressurePoisson() = default;

// Regions by flood fill (4-neighbours) from every unvisited fluid cell in row-major order.
void PressurePoisson::numberRegions(const std::vector<std::uint8_t>& fluid, int width, int height) {
  const std::size_t stride = static_cast<std::size_t>(width) + 2;
  std::vector<int> region_of(fluid.size(), -1);
  std::vector<std::size_t> stack;
  for (int j = 1; j <= height; ++j)
    for (int i = 1; i <= width; ++i) {
      const std::size_t start = static_cast<std::size_t>(j) * stride + static_cast<std::size_t>(i);
      if (!fluid[start] || region_of[start] >= 0) continue;
      const int r = static_cast<int>(region_cells_.size());
      region_cells_.push_back(0);
      pinned_.push_back(start);
      region_of[start] = r;
      stack.assign(1, start);
      while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        ++region_cells_.back();
        for (const std::size_t n : {k + 1, k - 1, k + stride, k - stride})
          if (fluid[n] && region_of[n] < 0) {
            region_of[n] = r;
            stack.push_back(n);
          }
      }
    }
  int unknowns = 0;
  for (std::size_t k = 0; k < fluid.size(); ++k) {
    if (!fluid[k]) continue;
    cells_.push_back(k);
    region_.push_back(region_of[k]);
    unknown_.push_back(pinned_[static_cast<std::size_t>(region_of[k])] == k ? -1 : unknowns++);
  }
  region_mean_.assign(region_cells_.size(), 0.0);
}

// The grounded graph Laplacian (n_c on the diagonal, -1 per fluid neighbour that is not pinned).
void PressurePoisson::factor(const std::vector<std::uint8_t>& fluid, int width) {
  const std::size_t stride = static_cast<std::size_t>(width) + 2;
  std::vector<int> unknown_at(fluid.size(), -1);
  for (std::size_t c = 0; c < cells_.size(); ++c) unknown_at[cells_[c]] = unknown_[c];
  std::vector<Eigen::Triplet<double>> entries;
  int n = 0;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    const int row = unknown_[c];
    if (row < 0) continue;
    n = std::max(n, row + 1);
    double diagonal = 0.0;
    const std::size_t k = cells_[c];
    for (const std::size_t nb : {k + 1, k - 1, k + stride, k - stride}) {
      if (!fluid[nb]) continue;
      diagonal += 1.0;
      if (unknown_at[nb] >= 0) entries.emplace_back(row, unknown_at[nb], -1.0);
    }
    entries.emplace_back(row, row, diagonal);
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  factor_->b.resize(n);
  factor_->x.resize(n);
  if (n == 0) return;
  factor_->ldlt.compute(a);
  if (factor_->ldlt.info() != Eigen::Success) throw std::runtime_error("pressure Poisson matrix could not be factored");
}

void PressurePoisson::solve(const std::vector<double>& rhs, std::vector<double>& p) const {
  std::fill(region_mean_.begin(), region_mean_.end(), 0.0);
  for (std::size_t c = 0; c < cells_.size(); ++c) region_mean_[static_cast<std::size_t>(region_[c])] += rhs[cells_[c]];
  for (std::size_t r = 0; r < region_mean_.size(); ++r) region_mean_[r] /= region_cells_[r];
  // lap p = rhs  <=>  (n_c p_c - sum of fluid neighbours) = -rhs_c
  Eigen::VectorXd& b = factor_->b;
  for (std::size_t c = 0; c < cells_.size(); ++c)
    if (unknown_[c] >= 0) b[unknown_[c]] = region_mean_[static_cast<std::size_t>(region_[c])] - rhs[cells_[c]];
  if (b.size() > 0) factor_->x = factor_->ldlt.solve(b);
  for (std::size_t c = 0; c < cells_.size(); ++c) p[cells_[c]] = unknown_[c] >= 0 ? factor_->x[unknown_[c]] : 0.0;
}

}  // namespace aramis::fluid
