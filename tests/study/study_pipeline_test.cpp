// A scripted study end to end, headless (docs/study.md): the schedule of a study file, each run played by
// aramis-cli teleop --study (the condition's program keys merged in, the session tagged), its measures
// collected from the tags, the statistics over them. The two conditions differ in the master-slave motion
// scale, so the right instrument's path must scale with it subject by subject: the program keys took effect.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "aramis/storage/store.hpp"
#include "aramis/study/measures.hpp"
#include "cli_runner.hpp"
#include "oracle_compare.hpp"
#include "study_temp_dir.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

class StudyPipeline : public StudyTempDir {};

// Subject k's stylus: a circle-ish stroke whose size depends on the subject (the subject-specific noise).
void writeScript(const fs::path& file, int subject) {
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  const double size = 10.0 + 3.0 * subject;
  for (int i = 0; i <= 150; ++i) {
    const double t = i / 100.0;
    out << t << ",phantom-right," << size * std::sin(2.0 * t) << "," << 0.5 * size * std::sin(3.0 * t)
        << ",0,1,0,0,0,0\n";
  }
}

TEST_F(StudyPipeline, ScheduledRunsAreTaggedMeasuredAndCompared) {
  const fs::path study = dir_ / "study.json", db = dir_ / "study.db", measures = dir_ / "measures.csv",
                 stats = dir_ / "stats.json", schedule = dir_ / "schedule.csv";
  std::ofstream(study) << R"({"schema": "aramis.study/1", "name": "scale", "subjects": {"count": 4},
      "tasks": ["stroke"], "conditions": [
        {"name": "fine", "program": {"mapping": {"motion_scale": 0.25}}},
        {"name": "coarse", "program": {"mapping": {"motion_scale": 0.5}}}]})";
  ASSERT_EQ(runCli("study schedule --study " + study.string() + " --seed 3 --out " + schedule.string()).code, 0)
      << test::cliStderr();
  for (int run = 1; run <= 8; ++run) {
    // The schedule says whose run it is; the script is that subject's.
    std::ifstream in(schedule);
    std::string line;
    for (int skip = 0; skip < 1 + run; ++skip) std::getline(in, line);
    std::getline(in, line);
    const int subject = std::stoi(line.substr(line.find(",s") + 2));
    const fs::path script = dir_ / ("run" + std::to_string(run) + ".csv"), out = dir_ / "out.csv";
    writeScript(script, subject);
    ASSERT_EQ(
        runCli("teleop --robots model --script " + script.string() + " --setup default --out " + out.string() +
               " --db sqlite:" + db.string() + " --study " + study.string() + " --seed 3 --run " + std::to_string(run))
            .code,
        0)
        << test::cliStderr();
  }
  const auto store = storage::openStore("sqlite:" + db.string());
  const auto sessions = store->listSessions();
  ASSERT_EQ(sessions.size(), 8U);
  for (const auto& s : sessions) {
    const nlohmann::json tags = nlohmann::json::parse(s.tags_json);
    EXPECT_EQ(tags.at("study"), "scale");
    EXPECT_EQ(tags.at("run"), s.id);
    EXPECT_EQ(s.name, "scale run " + std::to_string(s.id));
    // The operator's entries after the run: a knot quality that depends on the run, stored with the session.
    const std::string entries = "'{\"knot_quality\": " + std::to_string(s.id % 5) + ", \"cff_hz\": 38.5}'";
    ASSERT_EQ(runCli("study enter --db sqlite:" + db.string() + " --session " + std::to_string(s.id) + " --entries " +
                     entries)
                  .code,
              0)
        << test::cliStderr();
    ASSERT_EQ(runCli("study measures --db sqlite:" + db.string() + " --session " + std::to_string(s.id) + " --out " +
                     measures.string() + " --append")
                  .code,
              0)
        << test::cliStderr();
  }
  // Subject by subject, the coarse scale's path is twice the fine one's (the same stroke, scale 0.5 / 0.25).
  std::map<std::pair<std::string, std::string>, double> path;
  for (const MeasureRow& r : readMeasureRows(measures))
    if (r.measure == "stroke.path_length_mm_t1") path[{r.subject, r.condition}] = r.value;
  ASSERT_EQ(path.size(), 8U);
  // The entries come back as measures of their run, and they are kept in the session's tags.
  int entries = 0;
  for (const MeasureRow& r : readMeasureRows(measures))
    if (r.measure == "stroke.entry_knot_quality") {
      ++entries;
      EXPECT_GE(r.value, 0.0);
      EXPECT_LE(r.value, 4.0);
    }
  EXPECT_EQ(entries, 8);
  EXPECT_EQ(nlohmann::json::parse(store->listSessions().at(2).tags_json).at("entries").at("knot_quality"), 3);
  EXPECT_EQ(runCli("study enter --db sqlite:" + db.string() + " --session 99 --entries '{\"a\": 1}'").code, 2);
  EXPECT_EQ(runCli("study enter --db sqlite:" + db.string() + " --session 1 --entries '{\"a\": \"x\"}'").code, 2);
  for (int k = 1; k <= 4; ++k) {
    const std::string s = "s" + std::to_string(k);
    const double ratio = path[{s, "coarse"}] / path[{s, "fine"}];
    EXPECT_NEAR(ratio, 2.0, 0.05) << s;
  }
  ASSERT_EQ(runCli("study stats --in " + measures.string() + " --out " + stats.string()).code, 0) << test::cliStderr();
  std::ifstream in(stats);
  const nlohmann::json result = nlohmann::json::parse(in);
  const nlohmann::json& pair = result.at("stroke.path_length_mm_t1").at("wilcoxon").at(0);
  EXPECT_EQ(pair.at("n"), 4);
  EXPECT_EQ(pair.at("statistic"), 0.0);   // every subject's coarse path is the longer
  EXPECT_DOUBLE_EQ(pair.at("p"), 0.125);  // exact: 2 / 2^4
  EXPECT_DOUBLE_EQ(std::abs(pair.at("effect_size").get<double>()), 1.0);
  // A run outside the schedule, or --run without --study: exit 2.
  EXPECT_EQ(runCli("teleop --robots model --script " + (dir_ / "run1.csv").string() + " --setup default --out " +
                   (dir_ / "o.csv").string() + " --study " + study.string() + " --run 9")
                .code,
            2);
  EXPECT_EQ(runCli("teleop --robots model --script " + (dir_ / "run1.csv").string() + " --setup default --out " +
                   (dir_ / "o.csv").string() + " --run 1")
                .code,
            2);
}

// A run's stylus for the acceptance study: subject k's stroke size and duration, plus noise of its own run
// (seeded by the run, so the test is repeatable).
void writeNoisyScript(const fs::path& file, int subject, int run) {
  std::mt19937 rng(static_cast<unsigned>(1000 * subject + run));
  std::normal_distribution<double> noise(0.0, 1.5);
  const double size = 10.0 + 3.0 * subject + noise(rng);
  const int steps = 120 + static_cast<int>(rng() % 60U);
  std::ofstream out(file);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  for (int i = 0; i <= steps; ++i) {
    const double t = i / 100.0;
    out << t << ",phantom-right," << size * std::sin(2.0 * t) << "," << 0.5 * size * std::sin(3.0 * t)
        << ",0,1,0,0,0,0\n";
  }
}

// Cells of the schedule's data rows: run,subject,task,condition,repetition.
std::vector<std::vector<std::string>> scheduleRows(const fs::path& schedule) {
  std::ifstream in(schedule);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  for (int i = 0; std::getline(in, line); ++i) {
    if (i < 2) continue;  // the comment and the header
    std::vector<std::string> cells;
    std::stringstream cell(line);
    for (std::string c; std::getline(cell, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// The measures whose values differ somewhere between conditions (others give SciPy's NaN, here "no evidence").
std::set<std::string> varyingMeasures(const std::vector<MeasureRow>& rows) {
  std::map<std::pair<std::string, std::string>, std::set<double>> values;
  for (const MeasureRow& r : rows) values[{r.measure, r.subject}].insert(r.value);
  std::set<std::string> varying;
  for (const auto& [key, set] : values)
    if (set.size() > 1) varying.insert(key.first);
  return varying;
}

// Issue 20's acceptance: 6 subjects x 2 tasks x 3 conditions, every run played by teleop from a script with
// subject-specific noise, measured from its session, and `study report` on the measures: its Friedman and
// Wilcoxon figures equal SciPy's within 1e-9, and its page shows every measure's plot.
TEST_F(StudyPipeline, SixSubjectsTwoTasksThreeConditionsReportEqualsSciPy) {
  const fs::path study = dir_ / "study.json", db = dir_ / "study.db", measures = dir_ / "measures.csv",
                 schedule = dir_ / "schedule.csv", report = dir_ / "report";
  std::ofstream(study) << R"({"schema": "aramis.study/1", "name": "accept", "subjects": {"count": 6},
      "tasks": ["knot", "stenosis"], "conditions": [
        {"name": "fine", "program": {"mapping": {"motion_scale": 0.25}}},
        {"name": "mid", "program": {"mapping": {"motion_scale": 0.35}}},
        {"name": "coarse", "program": {"mapping": {"motion_scale": 0.5}}}]})";
  ASSERT_EQ(runCli("study schedule --study " + study.string() + " --seed 11 --out " + schedule.string()).code, 0)
      << test::cliStderr();
  const auto runs = scheduleRows(schedule);
  ASSERT_EQ(runs.size(), 36U);
  for (const auto& r : runs) {
    const fs::path script = dir_ / "script.csv", out = dir_ / "out.csv";
    writeNoisyScript(script, std::stoi(r.at(1).substr(1)), std::stoi(r.at(0)));
    ASSERT_EQ(runCli("teleop --robots model --script " + script.string() + " --setup default --out " + out.string() +
                     " --db sqlite:" + db.string() + " --study " + study.string() + " --seed 11 --run " + r.at(0))
                  .code,
              0)
        << test::cliStderr();
    ASSERT_EQ(runCli("study measures --db sqlite:" + db.string() + " --session " + r.at(0) + " --out " +
                     measures.string() + " --append")
                  .code,
              0)
        << test::cliStderr();
  }
  ASSERT_EQ(runCli("study report --in " + measures.string() + " --out " + report.string()).code, 0)
      << test::cliStderr();
  std::ifstream in(report / "stats.json");
  const nlohmann::json got = nlohmann::json::parse(in);
  // SciPy on the measures that vary (the oracle gets only those rows).
  const std::vector<MeasureRow> rows = readMeasureRows(measures);
  const std::set<std::string> varying = varyingMeasures(rows);
  ASSERT_TRUE(varying.count("knot.path_length_mm_t1") && varying.count("stenosis.path_length_mm_t1"));
  std::vector<MeasureRow> subset;
  for (const MeasureRow& r : rows)
    if (varying.count(r.measure)) subset.push_back(r);
  const fs::path subsetFile = dir_ / "varying.csv", oracleFile = dir_ / "oracle.json";
  {
    std::FILE* f = std::fopen(subsetFile.c_str(), "w");
    ASSERT_TRUE(f && writeMeasureRows(f, subset));
    std::fclose(f);
  }
  ASSERT_EQ(std::system(("/usr/bin/python3 " + std::string(ARAMIS_STUDY_ORACLE) + " " + subsetFile.string() + " " +
                         oracleFile.string())
                            .c_str()),
            0);
  std::ifstream oin(oracleFile);
  const nlohmann::json want = nlohmann::json::parse(oin);
  ASSERT_EQ(want.size(), varying.size());
  oracle::MethodCounts counts;
  for (const auto& [measure, w] : want.items()) {
    ASSERT_TRUE(got.contains(measure)) << measure;
    EXPECT_EQ(w["friedman"]["n"], 6) << measure;
    EXPECT_EQ(w["friedman"]["k"], 3) << measure;
    oracle::expectMeasureEqualsOracle(got.at(measure), w, measure, counts);
  }
  // Every subject's coarse path is longer than its fine one: Friedman finds it (6 subjects, 3 conditions).
  EXPECT_LT(got.at("knot.path_length_mm_t1").at("friedman").at("p").get<double>(), 0.05);
  for (const auto& [measure, g] : got.items())
    EXPECT_TRUE(fs::exists(report / ("box_" + measure + ".svg"))) << measure;  // names here are already safe
  std::ifstream page(report / "report.html");
  std::stringstream html;
  html << page.rdbuf();
  EXPECT_NE(html.str().find("Subjects (6)"), std::string::npos);
  EXPECT_NE(html.str().find("Conditions (3)"), std::string::npos);
}

}  // namespace
}  // namespace aramis::study
