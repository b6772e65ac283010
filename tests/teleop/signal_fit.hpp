#pragma once
// Least-squares fit of c + a sin(2 pi f t) + b cos(2 pi f t) (+ the other given
// frequencies) to a sampled signal: the amplitude and phase of each component,
// computed independently of the filters under test.
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <vector>

namespace aramis::test {

struct Component {
  double amplitude = 0.0;
  double phase_rad = 0.0;  // of sin(2 pi f t + phase)
};

inline std::vector<Component> fitSinusoids(const std::vector<double>& t, const std::vector<double>& x,
                                           const std::vector<double>& freqs_hz) {
  const auto n = static_cast<Eigen::Index>(t.size());
  const auto k = static_cast<Eigen::Index>(freqs_hz.size());
  Eigen::MatrixXd a(n, 1 + 2 * k);
  Eigen::VectorXd y(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto si = static_cast<std::size_t>(i);
    a(i, 0) = 1.0;
    for (Eigen::Index j = 0; j < k; ++j) {
      const double w = 2.0 * std::numbers::pi * freqs_hz[static_cast<std::size_t>(j)] * t[si];
      a(i, 1 + 2 * j) = std::sin(w);
      a(i, 2 + 2 * j) = std::cos(w);
    }
    y(i) = x[si];
  }
  const Eigen::VectorXd c = a.colPivHouseholderQr().solve(y);
  std::vector<Component> out;
  for (Eigen::Index j = 0; j < k; ++j)
    out.push_back({std::hypot(c(1 + 2 * j), c(2 + 2 * j)), std::atan2(c(2 + 2 * j), c(1 + 2 * j))});
  return out;
}

inline double decibels(double ratio) { return 20.0 * std::log10(ratio); }

}  // namespace aramis::test
