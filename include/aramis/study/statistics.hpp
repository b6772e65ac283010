#pragma once
// Non-parametric tests of a repeated-measures study (thesis chapter 4: force-feedback levels compared over
// the same subjects): the Friedman test over k conditions, then pairwise Wilcoxon signed-rank tests with
// Holm's step-down correction. Semantics follow SciPy's friedmanchisquare / wilcoxon (zero_method "wilcox",
// no continuity correction, two-sided), which the tests use as an oracle; docs/study.md gives the formulas.
#include <cstddef>
#include <string>
#include <vector>

namespace aramis::study {

// Average ranks (1-based) of the values, ties sharing the mean of their ranks.
std::vector<double> averageRanks(const std::vector<double>& values);

struct FriedmanResult {
  double statistic = 0.0;  // chi-square with the tie correction
  double p = 1.0;          // chi-square survival with k - 1 degrees of freedom
  std::size_t n = 0;       // blocks (subjects)
  std::size_t k = 0;       // conditions
};
// blocks[i][j]: subject i under condition j; every block has the same k >= 2 values. All values tied in
// every block: statistic 0, p 1.
FriedmanResult friedman(const std::vector<std::vector<double>>& blocks);

enum class WilcoxonMethod { kExact, kNormal };
const char* toString(WilcoxonMethod m);

struct WilcoxonResult {
  double statistic = 0.0;    // min(W+, W-) over the non-zero differences a - b
  double p = 1.0;            // two-sided
  double effect_size = 0.0;  // matched-pairs rank-biserial correlation (W+ - W-) / (W+ + W-), in [-1, 1]
  std::size_t n = 0;         // pairs with a non-zero difference
  WilcoxonMethod method = WilcoxonMethod::kExact;
};
// Paired samples of equal length. Exact null distribution where at most 50 pairs, none with a zero
// difference and no ties among |a - b|; otherwise the normal approximation with the tie correction (zero
// differences dropped). Every difference zero: statistic 0, p 1, effect 0, n 0.
WilcoxonResult wilcoxonSignedRank(const std::vector<double>& a, const std::vector<double>& b);

// Holm-Bonferroni adjusted p-values, in the order given (monotone, at most 1).
std::vector<double> holm(const std::vector<double>& p);

}  // namespace aramis::study
