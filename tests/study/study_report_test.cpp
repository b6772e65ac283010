// aramis-cli study report (docs/study.md "Report"): box statistics against the definitions worked by hand
// (quartiles by linear interpolation, Tukey's whiskers), the SVG and HTML parsed as XML by python3's standard
// library (tests/study/svg_check.py) with one box per condition in order, every name from the CSV escaped,
// stats.json byte for byte what `study stats` writes, and bad input refused with exit 2 leaving no directory.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "aramis/study/box_plot.hpp"
#include "aramis/study/report.hpp"
#include "cli_runner.hpp"
#include "study_temp_dir.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

void expectBox(const std::vector<double>& values, const std::vector<double>& want,
               const std::vector<double>& outliers) {
  const BoxStats b = boxStats(values);
  EXPECT_EQ(b.n, values.size());
  const std::vector<double> got = {b.min, b.q1, b.median, b.q3, b.max, b.whisker_lo, b.whisker_hi};
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) EXPECT_DOUBLE_EQ(got[i], want[i]) << "field " << i;
  EXPECT_EQ(b.outliers, outliers);
}

// Each by hand from the definition: sorted x, h = (n - 1) p, q = x[floor h] + frac(h) (x[floor h + 1] - x[floor h]);
// fences q1 - 1.5 IQR and q3 + 1.5 IQR; whiskers at the most extreme values inside them.
TEST(StudyBoxPlot, BoxStatisticsFollowTheDefinition) {
  // n 5 (odd): h = 1, 2, 3 -> 2, 3, 4; fences -1, 7.
  expectBox({5, 1, 4, 2, 3}, {1, 2, 3, 4, 5, 1, 5}, {});
  // n 4 (even): h = 0.75, 1.5, 2.25 -> 1.75, 2.5, 3.25.
  expectBox({4, 3, 2, 1}, {1, 1.75, 2.5, 3.25, 4, 1, 4}, {});
  // n 2: h = 0.25, 0.5, 0.75 -> 1.5, 2, 2.5.
  expectBox({3, 1}, {1, 1.5, 2, 2.5, 3, 1, 3}, {});
  // n 6, a high outlier: h = 1.25, 2.5, 3.75 -> 2.25, 3.5, 4.75; IQR 2.5, upper fence 8.5: 100 is out.
  expectBox({100, 1, 2, 3, 4, 5}, {1, 2.25, 3.5, 4.75, 100, 1, 5}, {100});
  // A low outlier: q 10, 11, 12; lower fence 7.
  expectBox({12, 11, -50, 13, 10}, {-50, 10, 11, 12, 13, 10, 13}, {-50});
  // Ties: the box collapses to 2 (IQR 0), so 9 is beyond the fence.
  expectBox({2, 9, 2, 2, 2}, {2, 2, 2, 2, 9, 2, 2}, {9});
  // Exactly on the fence is inside: q 2, 3, 4, IQR 2, upper fence 7.
  expectBox({1, 2, 3, 4, 7}, {1, 2, 3, 4, 7, 1, 7}, {});
  expectBox({7}, {7, 7, 7, 7, 7, 7, 7}, {});
  EXPECT_DOUBLE_EQ(quantileSorted({10, 20, 30, 40}, 0.1), 13.0);  // h = 0.3
}

TEST(StudyBoxPlot, UnitsTicksAndNames) {
  EXPECT_EQ(measureUnit("knot.completion_time_s"), "s");
  EXPECT_EQ(measureUnit("peak_force_n_t1"), "N");
  EXPECT_EQ(measureUnit("path_length_mm_t2"), "mm");
  EXPECT_EQ(measureUnit("activity_time_s_c12"), "s");
  EXPECT_EQ(measureUnit("entry_cff_hz"), "Hz");
  EXPECT_EQ(measureUnit("activity_count_c3"), "");
  EXPECT_EQ(measureUnit("s"), "");
  EXPECT_EQ(measureUnit("knot_quality"), "");
  // (9.7 - 0.3) / 6 = 1.57 -> step 2 from 0 to 10.
  EXPECT_EQ(axisTicks(0.3, 9.7, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  // One value: padded by 1 to [4, 6], step 0.5.
  EXPECT_EQ(axisTicks(5, 5, 6), (std::vector<double>{4, 4.5, 5, 5.5, 6}));
  // A range near the largest double: finite ticks that cover it, no overflow.
  const std::vector<double> huge = axisTicks(-1e308, 1e308, 6);
  ASSERT_GE(huge.size(), 2U);
  EXPECT_LE(huge.front(), -1e308);
  EXPECT_GE(huge.back(), 1e308);
  for (double t : huge) EXPECT_TRUE(std::isfinite(t)) << t;
  EXPECT_GE(axisTicks(1.7e308, 1.7e308, 6).size(), 2U);
  EXPECT_EQ(xmlEscape("<script>\"&'"), "&lt;script&gt;&quot;&amp;&#39;");
  const std::string longName(150, 'a');
  EXPECT_EQ(reportFileStems({"a/b", "a_b", "A_B", "knot.time_s", "tempo_\xc3\xbc", longName}),
            (std::vector<std::string>{"a_b", "a_b_2", "A_B_3", "knot.time_s", "tempo__", std::string(100, 'a')}));
}

// Values at the ends of the double range, or 1e-5 apart at 1000: coordinates stay finite, tick labels distinct.
TEST(StudyBoxPlot, ExtremeAndCloseValuesPlotFinitely) {
  Measure m{"x_mm", {"s1", "s2"}, {{-1.7e308, 1.7e308}, {1.7e308, -1.7e308}}};
  const std::string huge = boxPlotSvg({&m, {"a", "b"}, 0.0, 1.0});
  EXPECT_EQ(huge.find("nan"), std::string::npos) << huge;
  EXPECT_EQ(huge.find("inf"), std::string::npos) << huge;
  m.values = {{1000.00001, 1000.00002}, {1000.00003, 1000.00004}};
  const std::string close = boxPlotSvg({&m, {"a", "b"}, 0.0, 1.0});
  EXPECT_NE(close.find(">1000.00002</text>"), std::string::npos) << close;
  EXPECT_NE(close.find(">1000.00004</text>"), std::string::npos) << close;
  EXPECT_NE(close.find("x_mm [mm]"), std::string::npos);
}

class StudyReport : public StudyTempDir {
 protected:
  // svg_check.py's view of the files (empty when a file is not well-formed XML).
  nlohmann::json structure(const std::vector<fs::path>& files) {
    std::string cmd = std::string("/usr/bin/python3 ") + ARAMIS_STUDY_SVG_CHECK + " " + (dir_ / "check.json").string();
    for (const fs::path& f : files) cmd += " '" + f.string() + "'";
    const int rc = std::system((cmd + " 2>" + (dir_ / "check.err").string()).c_str());
    EXPECT_EQ(rc, 0) << read(dir_ / "check.err");
    return rc == 0 ? nlohmann::json::parse(read(dir_ / "check.json")) : nlohmann::json();
  }
  // No temporary sibling of a report left in dir_.
  void expectNoTemporaries() {
    for (const auto& e : fs::directory_iterator(dir_)) EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  }
};

// Names an attacker could write: markup, ampersands, quotes, a slash and a non-ASCII letter.
const char* kSubjects[] = {"<script>alert(1)</script>", "s&2", "s3", "s4", "s5"};
const char* kConditions[] = {"none", "x<1>", "x\"2\"&'"};
const char* kOddMeasure = "<b>&\"q\"</b>/\xc3\xa9";

std::string hostileStudy() {
  const double time[3][5] = {{10, 12, 11, 13, 14}, {20, 21, 22, 23, 40}, {5, 6, 7, 8, 9}};
  std::string csv = "subject,condition,measure,value\n";
  for (int s = 0; s < 5; ++s)
    for (int c = 0; c < 3; ++c) {
      csv += std::string(kSubjects[s]) + "," + kConditions[c] + ",time_s," + std::to_string(time[c][s]) + "\n";
      csv += std::string(kSubjects[s]) + "," + kConditions[c] + "," + kOddMeasure + "," + std::to_string(c + s) + "\n";
    }
  return csv;
}

TEST_F(StudyReport, WritesEscapedPlotsTablesAndTheStatsOfStudyStats) {
  const fs::path in = write("m.csv", hostileStudy()), out = dir_ / "report";
  const auto run = runCli("study report --in " + in.string() + " --out " + out.string() + " --title 'A & <B>'");
  ASSERT_EQ(run.code, 0) << test::cliStderr();
  EXPECT_EQ(nlohmann::json::parse(run.out).at("files"), 8);  // stats, 2 x box (svg, png, csv), page
  EXPECT_TRUE(fs::exists(out / "box_time_s.png"));
  ASSERT_EQ(runCli("study stats --in " + in.string() + " --out " + (dir_ / "stats.json").string()).code, 0);
  EXPECT_EQ(read(out / "stats.json"), read(dir_ / "stats.json"));
  // By hand (see BoxStatisticsFollowTheDefinition): 20..23 with 40 beyond the fence 23 + 1.5 * 2.
  EXPECT_EQ(read(out / "box_time_s.csv"),
            "condition,n,min,q1,median,q3,max,whisker_lo,whisker_hi,outliers\n"
            "none,5,10,11,12,13,14,10,14,\n"
            "x<1>,5,20,21,22,23,40,20,23,40\n"
            "x\"2\"&',5,5,6,7,8,9,5,9,\n");
  ASSERT_TRUE(fs::exists(out / "box__b___q___b___.svg"));
  ASSERT_TRUE(fs::exists(out / "box__b___q___b___.csv"));
  const fs::path svg = out / "box_time_s.svg", html = out / "report.html";
  const nlohmann::json s = structure({svg, out / "box__b___q___b___.svg", html});
  ASSERT_FALSE(s.is_null());
  const nlohmann::json boxes = nlohmann::json::parse(R"([["none", 5, 0], ["x<1>", 5, 1], ["x\"2\"&'", 5, 0]])");
  EXPECT_EQ(s.at(svg.string()).at("boxes"), boxes);
  EXPECT_NE(s.at(svg.string()).at("text").get<std::string>().find("time_s [s]"), std::string::npos);
  EXPECT_NE(s.at(svg.string()).at("text").get<std::string>().find("Friedman"), std::string::npos);
  // The page: both plots inlined, no element an attacker named, the names back as text once parsed.
  const nlohmann::json& page = s.at(html.string());
  EXPECT_EQ(page.at("boxes").size(), 6U);
  EXPECT_FALSE(page.at("elements").contains("script"));
  EXPECT_FALSE(page.at("elements").contains("b"));
  EXPECT_EQ(page.at("elements").at("table"), 4);
  const std::string text = page.at("text").get<std::string>();
  for (const std::string name : {"<script>alert(1)</script>", "s&2", "x\"2\"&'", "<b>&\"q\"</b>/\xc3\xa9", "A & <B>"})
    EXPECT_NE(text.find(name), std::string::npos) << name;
  const std::string raw = read(html);
  EXPECT_EQ(raw.find("<script"), std::string::npos);
  EXPECT_NE(raw.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_NE(raw.find("x&quot;2&quot;&amp;&#39;"), std::string::npos);
  EXPECT_NE(raw.find("<meta charset=\"utf-8\"/>"), std::string::npos);
  // An empty directory is taken; one with a file is not, and keeps its file.
  fs::create_directory(dir_ / "empty");
  EXPECT_EQ(runCli("study report --in " + in.string() + " --out " + (dir_ / "empty").string()).code, 0);
  EXPECT_TRUE(fs::exists(dir_ / "empty" / "report.html"));
  EXPECT_EQ(runCli("study report --in " + in.string() + " --out " + out.string()).code, 2);
  EXPECT_NE(test::cliStderr().find("not an empty directory"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(read(out / "stats.json"), read(dir_ / "stats.json"));
  expectNoTemporaries();
}

TEST_F(StudyReport, BadInputIsExitTwoNamingWhereAndLeavesNoDirectory) {
  const std::string head = "subject,condition,measure,value\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "s1,a,m,1\ns1,b,m,2\ns2,a,m,3\n", "subject 's2' has no value for condition 'b'"},
      {head + "s1,a,m,1\ns1,b,m,nan\n", ":3: value 'nan' is not a finite number"},
      {head + "s1,a,m,1\ns1,b,m\n", ":3: expected 4 cells"},
      {"subject,condition,value\n", ":1: header must be"},
  };
  const fs::path out = dir_ / "report";
  for (const auto& [text, needle] : cases) {
    const fs::path in = write("bad.csv", text);
    EXPECT_EQ(runCli("study report --in " + in.string() + " --out " + out.string()).code, 2) << needle;
    const std::string err = test::cliStderr();
    EXPECT_NE(err.find(needle), std::string::npos) << err;
    EXPECT_NE(err.find("bad.csv"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(out)) << needle;
  }
  EXPECT_EQ(runCli("study report --in " + (dir_ / "none.csv").string() + " --out " + out.string()).code, 2);
  EXPECT_NE(test::cliStderr().find("none.csv"), std::string::npos) << test::cliStderr();
  const fs::path good = write("good.csv", head + "s1,a,m,1\ns1,b,m,2\n");
  EXPECT_EQ(runCli("study report --in " + good.string() + " --out " + (dir_ / "no" / "report").string()).code, 2);
  EXPECT_NE(test::cliStderr().find("folder does not exist"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(runCli("study report --in " + good.string() + " --out " + good.string()).code, 2);
  EXPECT_EQ(read(good), head + "s1,a,m,1\ns1,b,m,2\n");
  EXPECT_EQ(runCli("study report --in " + good.string()).code, 2);
  EXPECT_FALSE(fs::exists(out));
  expectNoTemporaries();
}

}  // namespace
}  // namespace aramis::study
