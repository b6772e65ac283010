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
#include <string>

#include "../cli/cli_runner.hpp"
#include "aramis/storage/store.hpp"
#include "aramis/study/measures.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

class StudyPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aramis_study_pipeline_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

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

}  // namespace
}  // namespace aramis::study
