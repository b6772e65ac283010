#pragma once
// STATS.json against scipy_oracle.py's output: every figure within 1e-9 (relative above 1), the same n, k,
// pairs and exact/normal choice (tests/study; shared by the random studies and the scripted pipeline).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace aramis::study::oracle {

inline void expectClose(double got, double want, const std::string& what) {
  EXPECT_NEAR(got, want, 1e-9 * std::max(1.0, std::abs(want))) << what;
}

struct MethodCounts {
  int exact = 0, normal = 0;
};

// One measure's entry of STATS.json (`got`) against the oracle's (`want`).
inline void expectMeasureEqualsOracle(const nlohmann::json& g, const nlohmann::json& w, const std::string& where,
                                      MethodCounts& counts) {
  expectClose(g["friedman"]["statistic"], w["friedman"]["statistic"], where + " friedman statistic");
  expectClose(g["friedman"]["p"], w["friedman"]["p"], where + " friedman p");
  EXPECT_EQ(g["friedman"]["n"], w["friedman"]["n"]) << where;
  EXPECT_EQ(g["friedman"]["k"], w["friedman"]["k"]) << where;
  ASSERT_EQ(g["wilcoxon"].size(), w["wilcoxon"].size()) << where;
  for (std::size_t i = 0; i < w["wilcoxon"].size(); ++i) {
    const nlohmann::json &gp = g["wilcoxon"][i], &wp = w["wilcoxon"][i];
    const std::string pair = where + " " + wp["a"].get<std::string>() + "/" + wp["b"].get<std::string>();
    EXPECT_EQ(gp["a"], wp["a"]);
    EXPECT_EQ(gp["b"], wp["b"]);
    EXPECT_EQ(gp["method"], wp["method"]) << pair;
    EXPECT_EQ(gp["n"], wp["n"]) << pair;
    for (const char* key : {"statistic", "p", "p_holm", "effect_size"}) expectClose(gp[key], wp[key], pair + " " + key);
    (gp["method"] == "exact" ? counts.exact : counts.normal) += 1;
  }
}

}  // namespace aramis::study::oracle
