// aramis-cli study stats against SciPy (tests/study/scipy_oracle.py, run with the system's python3-scipy):
// random studies over the space a researcher produces (3 to 60 subjects, 2 to 4 conditions, continuous
// measures, rounded ones with ties, conditions that equal each other for some subjects) give the Friedman
// and Wilcoxon figures SciPy gives within 1e-9, Holm's adjustment and the rank-biserial effect size as the
// oracle's own code computes them, and the exact/normal choice the documented rule makes. Bad files are
// refused with exit 2 naming the file and the line or subject, and nothing is written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>

#include "aramis/study/statistics.hpp"
#include "cli_runner.hpp"
#include "oracle_compare.hpp"
#include "study_temp_dir.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

const char* kPython = "/usr/bin/python3";  // the Debian interpreter, where python3-scipy is installed

class StudyStats : public StudyTempDir {
 protected:
  nlohmann::json oracle(const fs::path& measures) {
    const fs::path out = dir_ / "oracle.json";
    const std::string cmd = std::string(kPython) + " " + ARAMIS_STUDY_ORACLE + " " + measures.string() + " " +
                            out.string() + " 2>" + (dir_ / "oracle.err").string();
    const int rc = std::system(cmd.c_str());
    std::ifstream err(dir_ / "oracle.err");
    std::stringstream why;
    why << err.rdbuf();
    EXPECT_EQ(rc, 0) << "SciPy oracle failed (python3-scipy is in tools/debian-packages.txt): " << why.str();
    std::ifstream in(out);
    return rc == 0 ? nlohmann::json::parse(in) : nlohmann::json();
  }

  nlohmann::json stats(const fs::path& measures) {
    const fs::path out = dir_ / "stats.json";
    const auto run = runCli("study stats --in " + measures.string() + " --out " + out.string());
    EXPECT_EQ(run.code, 0) << test::cliStderr();
    std::ifstream in(out);
    return run.code == 0 ? nlohmann::json::parse(in) : nlohmann::json();
  }
};

// A study: `n` subjects, `k` conditions with shifted means, two measures; `round_to` > 0 rounds the values
// (ties), `equal_share` of the subjects give two conditions the same value (zero differences).
std::string randomStudy(std::mt19937& rng, int n, int k, double round_to, double equal_share) {
  std::normal_distribution<double> noise(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const char* names[] = {"none", "x1", "x2", "x3"};
  std::ostringstream csv;
  csv.precision(17);
  csv << "subject,condition,measure,value\n";
  for (const char* m : {"time_s", "peak_force_n"}) {
    const double shift = u(rng) * 1.5;
    for (int s = 0; s < n; ++s) {
      const double base = 40.0 + 5.0 * noise(rng);
      const bool equal = u(rng) < equal_share;
      double first = 0.0;
      for (int c = 0; c < k; ++c) {
        double v = base + shift * c + noise(rng);
        if (round_to > 0.0) v = std::round(v / round_to) * round_to;
        if (c == 0) first = v;
        if (c == 1 && equal) v = first;
        csv << "s" << s << "," << names[c] << "," << m << "," << v << "\n";
      }
    }
  }
  return csv.str();
}

TEST_F(StudyStats, FriedmanWilcoxonAndHolmEqualSciPyOnRandomStudies) {
  std::mt19937 rng(20261222);
  oracle::MethodCounts counts;
  for (int c = 0; c < 24; ++c) {
    const int n = std::vector<int>{3, 5, 8, 12, 20, 35, 51, 60}[static_cast<std::size_t>(c % 8)];
    const int k = 2 + c % 3;
    const double round_to = c % 4 == 1 ? 1.0 : (c % 4 == 3 ? 0.5 : 0.0);
    const double equal_share = c % 5 == 2 ? 0.3 : 0.0;
    const fs::path file = write("m" + std::to_string(c) + ".csv", randomStudy(rng, n, k, round_to, equal_share));
    const nlohmann::json got = stats(file), want = oracle(file);
    ASSERT_FALSE(got.is_null());
    ASSERT_FALSE(want.is_null());
    ASSERT_EQ(got.size(), want.size());
    for (const auto& [measure, w] : want.items()) {
      const std::string where = file.filename().string() + " " + measure;
      ASSERT_TRUE(got.contains(measure)) << where;
      oracle::expectMeasureEqualsOracle(got.at(measure), w, where, counts);
    }
  }
  EXPECT_GT(counts.exact, 10) << "the cases must exercise the exact distribution";
  EXPECT_GT(counts.normal, 10) << "the cases must exercise the normal approximation";
}

TEST_F(StudyStats, DegenerateStudiesGiveNoEvidenceRatherThanNaN) {
  // Every subject the same under every condition: Friedman statistic 0, p 1; Wilcoxon n 0, p 1.
  std::string text = "subject,condition,measure,value\n";
  for (int s = 0; s < 4; ++s)
    for (const char* c : {"a", "b", "c"}) text += "s" + std::to_string(s) + "," + c + ",m,7\n";
  const nlohmann::json got = stats(write("flat.csv", text));
  ASSERT_FALSE(got.is_null());
  EXPECT_EQ(got["m"]["friedman"]["statistic"], 0.0);
  EXPECT_EQ(got["m"]["friedman"]["p"], 1.0);
  for (const nlohmann::json& w : got["m"]["wilcoxon"]) {
    EXPECT_EQ(w["n"], 0);
    EXPECT_EQ(w["p"], 1.0);
    EXPECT_EQ(w["p_holm"], 1.0);
  }
}

TEST_F(StudyStats, BadFilesAreExitTwoNamingWhereAndWriteNothing) {
  const std::string head = "subject,condition,measure,value\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "s1,a,m,1\ns1,b,m,2\ns2,a,m,3\n", "subject 's2' has no value for condition 'b'"},
      {head + "s1,a,m,1\ns1,b,m,2\ns1,a,m,3\n", ":4: subject 's1', condition 'a', measure 'm' given twice"},
      {head + "s1,a,m,1\ns1,b,m,nan\n", ":3: value 'nan' is not a finite number"},
      {head + "s1,a,m,1\ns1,b,m\n", ":3: expected 4 cells"},
      {head + "s1,,m,1\n", ":2: empty condition"},
      {head + "s1,a,m,1\ns2,a,m,2\n", "only one condition"},
      {head + "s1,a,m\xff,1\ns1,b,m\xff,2\n", ":2: measure is not valid UTF-8"},
      {"subject,condition,value\n", ":1: header must be"},
      {"", "empty file"},
      {head, "no data rows"},
  };
  for (const auto& [text, needle] : cases) {
    const fs::path in = write("bad.csv", text);
    const fs::path out = dir_ / "stats.json";
    const auto run = runCli("study stats --in " + in.string() + " --out " + out.string());
    EXPECT_EQ(run.code, 2) << needle;
    const std::string err = test::cliStderr();
    EXPECT_NE(err.find(needle), std::string::npos) << err;
    EXPECT_NE(err.find("bad.csv"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out)) << needle;
  }
  const auto missing = runCli("study stats --in " + (dir_ / "none.csv").string() + " --out " + (dir_ / "o").string());
  EXPECT_EQ(missing.code, 2);
  const auto same = runCli("study stats --in " + write("m.csv", head + "s,a,m,1\ns,b,m,2\n").string() + " --out " +
                           (dir_ / "m.csv").string());
  EXPECT_EQ(same.code, 2) << "the output may not replace the input";
}

TEST(StudyStatistics, HolmIsMonotoneAndAtMostOne) {
  const std::vector<double> p = {0.04, 0.001, 0.03, 0.5};
  const std::vector<double> h = holm(p);
  // By hand: sorted 0.001, 0.03, 0.04, 0.5 times 4, 3, 2, 1: 0.004, 0.09, 0.09 (monotone), 0.5.
  EXPECT_DOUBLE_EQ(h[1], 0.004);
  EXPECT_DOUBLE_EQ(h[2], 0.09);
  EXPECT_DOUBLE_EQ(h[0], 0.09);
  EXPECT_DOUBLE_EQ(h[3], 0.5);
  EXPECT_DOUBLE_EQ(holm({0.6, 0.7})[0], 1.0);
}

TEST(StudyStatistics, AverageRanksShareTies) {
  EXPECT_EQ(averageRanks({3.0, 1.0, 3.0, 2.0}), (std::vector<double>{3.5, 1.0, 3.5, 2.0}));
}

}  // namespace
}  // namespace aramis::study
