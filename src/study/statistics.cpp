#include "aramis/study/statistics.hpp"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace aramis::study {

namespace {

constexpr std::size_t kExactLimit = 50;  // SciPy's "auto": exact up to 50 pairs

// Sizes of the groups of equal values (only groups of two or more).
std::vector<double> tieGroups(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  std::vector<double> groups;
  for (std::size_t i = 0; i < values.size();) {
    std::size_t j = i + 1;
    while (j < values.size() && values[j] == values[i]) ++j;
    if (j - i > 1) groups.push_back(static_cast<double>(j - i));
    i = j;
  }
  return groups;
}

// P(W+ = w) for w = 0 .. n(n+1)/2 under the null hypothesis: each rank's sign a fair coin.
std::vector<double> signedRankDistribution(std::size_t n) {
  std::vector<double> c{1.0};
  for (std::size_t k = 1; k <= n; ++k) {
    std::vector<double> next(k * (k + 1) / 2 + 1, 0.0);
    for (std::size_t w = 0; w < c.size(); ++w) {
      next[w] += 0.5 * c[w];
      next[w + k] += 0.5 * c[w];
    }
    c = std::move(next);
  }
  return c;
}

double exactTwoSided(std::size_t n, double w_plus) {
  const std::vector<double> pmf = signedRankDistribution(n);
  const auto r = static_cast<std::size_t>(w_plus);
  if (r == (pmf.size() - 1) / 2) return 1.0;  // the centre (SciPy: p = 1)
  const double less = std::accumulate(pmf.begin(), pmf.begin() + static_cast<std::ptrdiff_t>(r) + 1, 0.0);
  const double greater = std::accumulate(pmf.begin() + static_cast<std::ptrdiff_t>(r), pmf.end(), 0.0);
  return std::clamp(2.0 * std::min(less, greater), 0.0, 1.0);
}

double normalTwoSided(const std::vector<double>& ranks, double statistic) {
  const auto n = static_cast<double>(ranks.size());
  const double mean = n * (n + 1.0) * 0.25;
  double var = n * (n + 1.0) * (2.0 * n + 1.0);
  for (double t : tieGroups(ranks)) var -= 0.5 * t * (t * t - 1.0);
  const double se = std::sqrt(var / 24.0);
  if (!(se > 0.0)) return 1.0;
  return 2.0 * gsl_cdf_ugaussian_Q(std::abs((statistic - mean) / se));
}

}  // namespace

const char* toString(WilcoxonMethod m) { return m == WilcoxonMethod::kExact ? "exact" : "normal"; }

std::vector<double> averageRanks(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return values[a] < values[b]; });
  std::vector<double> ranks(values.size());
  for (std::size_t i = 0; i < order.size();) {
    std::size_t j = i + 1;
    while (j < order.size() && values[order[j]] == values[order[i]]) ++j;
    const double rank = 0.5 * static_cast<double>(i + 1 + j);  // mean of ranks i+1 .. j
    for (std::size_t m = i; m < j; ++m) ranks[order[m]] = rank;
    i = j;
  }
  return ranks;
}

FriedmanResult friedman(const std::vector<std::vector<double>>& blocks) {
  FriedmanResult r;
  r.n = blocks.size();
  r.k = blocks.empty() ? 0 : blocks.front().size();
  if (r.n == 0 || r.k < 2) throw std::invalid_argument("Friedman test: needs at least one block of two conditions");
  std::vector<double> rank_sums(r.k, 0.0);
  double ties = 0.0;
  for (const std::vector<double>& block : blocks) {
    if (block.size() != r.k) throw std::invalid_argument("Friedman test: blocks of unequal size");
    const std::vector<double> ranks = averageRanks(block);
    for (std::size_t j = 0; j < r.k; ++j) rank_sums[j] += ranks[j];
    for (double t : tieGroups(block)) ties += t * (t * t - 1.0);
  }
  const auto n = static_cast<double>(r.n), k = static_cast<double>(r.k);
  const double correction = 1.0 - ties / (k * (k * k - 1.0) * n);
  if (!(correction > 0.0)) return r;  // every block all tied: no evidence either way
  double ssbn = 0.0;
  for (double s : rank_sums) ssbn += s * s;
  r.statistic = (12.0 / (k * n * (k + 1.0)) * ssbn - 3.0 * n * (k + 1.0)) / correction;
  r.p = gsl_cdf_chisq_Q(r.statistic, k - 1.0);
  return r;
}

WilcoxonResult wilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) throw std::invalid_argument("Wilcoxon test: samples of unequal length");
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i] - b[i] != 0.0) d.push_back(a[i] - b[i]);
  WilcoxonResult r;
  r.n = d.size();
  if (d.empty()) return r;
  std::vector<double> magnitude(d.size());
  std::transform(d.begin(), d.end(), magnitude.begin(), [](double x) { return std::abs(x); });
  const std::vector<double> ranks = averageRanks(magnitude);
  double w_plus = 0.0, w_minus = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) (d[i] > 0.0 ? w_plus : w_minus) += ranks[i];
  r.statistic = std::min(w_plus, w_minus);
  r.effect_size = (w_plus - w_minus) / (w_plus + w_minus);
  const bool exact = d.size() == a.size() && d.size() <= kExactLimit && tieGroups(magnitude).empty();
  r.method = exact ? WilcoxonMethod::kExact : WilcoxonMethod::kNormal;
  r.p = exact ? exactTwoSided(d.size(), w_plus) : normalTwoSided(ranks, r.statistic);
  return r;
}

std::vector<double> holm(const std::vector<double>& p) {
  std::vector<std::size_t> order(p.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return p[x] < p[y]; });
  std::vector<double> adjusted(p.size());
  double running = 0.0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    running = std::max(running, std::min(1.0, static_cast<double>(p.size() - i) * p[order[i]]));
    adjusted[order[i]] = running;
  }
  return adjusted;
}

}  // namespace aramis::study
