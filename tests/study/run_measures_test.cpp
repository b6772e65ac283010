// Task measures of a recorded run (docs/study.md "Task measures"): on samples whose path, forces and
// annotation are known in closed form, and through aramis-cli study measures on a recorded teleop session,
// whose path length the test recomputes from the session's own export.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "aramis/io/trajectory_csv.hpp"
#include "aramis/study/measures.hpp"
#include "aramis/study/run_measures.hpp"
#include "cli_runner.hpp"

namespace aramis::study {
namespace {

namespace fs = std::filesystem;
using test::runCli;

storage::SampleRow sample(double t, double x, double fx, double fy, int activity = 0) {
  storage::SampleRow s;
  s.t = t;
  s.pose[0] = x;
  s.force[0] = fx;
  s.force[1] = fy;
  s.activity = activity;
  return s;
}

double measure(const std::vector<std::pair<std::string, double>>& m, const std::string& name) {
  for (const auto& [n, v] : m)
    if (n == name) return v;
  ADD_FAILURE() << "no measure " << name;
  return std::nan("");
}

TEST(RunMeasures, PathForceAndAnnotationOfKnownSamples) {
  std::map<int, std::vector<storage::SampleRow>> samples;
  // Track 1: 100 Hz for 2 s along x at 50 mm/s, a constant force (3, 4) N (|f| = 5). Activity 1 for the first
  // 0.5 s, 0 until 1 s, 3 until 1.5 s, then 1 again.
  for (int i = 0; i <= 200; ++i) {
    const double t = 0.01 * i;
    const int activity = t < 0.5 - 1e-9 ? 1 : t < 1.0 - 1e-9 ? 0 : t < 1.5 - 1e-9 ? 3 : 1;
    samples[1].push_back(sample(t, 50.0 * t, 3.0, 4.0, activity));
  }
  // Track 2 from 0.5 s to 3 s: at rest, its force ramps 0 -> 5 N over 2.5 s.
  for (int i = 0; i <= 250; ++i) {
    const double t = 0.5 + 0.01 * i;
    samples[2].push_back(sample(t, 0.0, 5.0 * (t - 0.5) / 2.5, 0.0));
  }
  const auto m = runMeasures(samples, MeasureOptions{2.0});
  EXPECT_NEAR(measure(m, "completion_time_s"), 3.0, 1e-12);
  EXPECT_NEAR(measure(m, "path_length_mm_t1"), 100.0, 1e-9);
  EXPECT_NEAR(measure(m, "path_length_mm_t2"), 0.0, 1e-12);
  EXPECT_NEAR(measure(m, "peak_force_n_t1"), 5.0, 1e-12);
  EXPECT_NEAR(measure(m, "mean_force_n_t1"), 5.0, 1e-12);
  EXPECT_NEAR(measure(m, "time_above_force_s_t1"), 2.0, 1e-9);
  EXPECT_NEAR(measure(m, "peak_force_n_t2"), 5.0, 1e-12);
  // Each sample's force holds until the next sample: the ramp's left Riemann sum 0.02 i * 0.01 over i < 250 is
  // 6.225 N s over 2.5 s; above 2 N (strictly) from the sample after t = 1.5 s: 149 intervals.
  EXPECT_NEAR(measure(m, "mean_force_n_t2"), 6.225 / 2.5, 1e-9);
  EXPECT_NEAR(measure(m, "time_above_force_s_t2"), 1.49, 1e-9);
  // The annotation is the operator's, the same on every track: it is read from the track with the most samples,
  // here track 2 (251 against 201), which has none yet; code 1 is entered twice on track 1 (0 .. 0.5 s and
  // 1.5 .. 2 s, 1 s in all), code 3 once (0.5 s).
  EXPECT_EQ(std::count_if(m.begin(), m.end(), [](const auto& p) { return p.first.rfind("activity_", 0) == 0; }), 0);
  samples[2].resize(100);  // now track 1 is the longest
  const auto a = runMeasures(samples, MeasureOptions{2.0});
  EXPECT_EQ(measure(a, "activity_count_c1"), 2.0);
  EXPECT_NEAR(measure(a, "activity_time_s_c1"), 1.0, 1e-9);
  EXPECT_EQ(measure(a, "activity_count_c3"), 1.0);
  EXPECT_NEAR(measure(a, "activity_time_s_c3"), 0.5, 1e-9);
  EXPECT_TRUE(runMeasures({}).empty());
}

TEST(RunMeasures, MeanForceWeighsTimeNotSamples) {
  // 1 N for 1 s at 1 kHz, then 3 N for 1 s at 10 Hz: the time-weighted mean is 2 N (the sample mean would be
  // 1.02 N).
  std::map<int, std::vector<storage::SampleRow>> samples;
  for (int i = 0; i < 1000; ++i) samples[1].push_back(sample(0.001 * i, 0.0, 1.0, 0.0));
  for (int i = 0; i <= 10; ++i) samples[1].push_back(sample(1.0 + 0.1 * i, 0.0, 3.0, 0.0));
  EXPECT_NEAR(measure(runMeasures(samples), "mean_force_n_t1"), 2.0, 1e-9);
}

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("aramis_measures_" + std::to_string(::getpid()) + "_" + name);
}

// Records one --robots model teleop session of `seconds` into `db`, the stylus moving along x.
void recordSession(const fs::path& db, double seconds, double speed) {
  const fs::path script = temp("script.csv"), run = temp("run.csv");
  std::ofstream out(script);
  out << "t,device,x,y,z,qw,qx,qy,qz,button\n0,phantom-left,0,0,0,1,0,0,0,0\n";
  for (int i = 0; i <= static_cast<int>(seconds * 100); ++i)
    out << i / 100.0 << ",phantom-right," << speed * std::sin(i / 100.0) << ",0,0,1,0,0,0,0\n";
  out.close();
  const auto r = runCli("teleop --robots model --script " + script.string() + " --setup default --out " + run.string() +
                        " --db sqlite:" + db.string());
  ASSERT_EQ(r.code, 0) << test::cliStderr();
}

TEST(StudyMeasuresCli, SessionsCollectIntoOneMeasuresFileThatStatsReads) {
  const fs::path db = temp("m.db"), file = temp("measures.csv"), exported = temp("export.csv"),
                 stats = temp("stats.json");
  fs::remove(db);
  fs::remove(file);
  recordSession(db, 1.0, 20.0);
  recordSession(db, 1.5, 40.0);
  const std::string base = "study measures --db sqlite:" + db.string() + " --out " + file.string();
  ASSERT_EQ(runCli(base + " --session 1 --subject s1 --condition slow").code, 0) << test::cliStderr();
  ASSERT_EQ(runCli(base + " --session 2 --subject s1 --condition fast --append").code, 0) << test::cliStderr();
  // The same run again, or without --append over a file of another run: refused / replaced as asked.
  EXPECT_EQ(runCli(base + " --session 2 --subject s1 --condition fast --append").code, 2);
  EXPECT_NE(test::cliStderr().find("is there already"), std::string::npos) << test::cliStderr();
  EXPECT_EQ(runCli(base + " --session 2 --subject 's,1' --condition fast --append").code, 2);
  const std::vector<MeasureRow> rows = readMeasureRows(file);
  // The path length of track 1 in session 2, recomputed from the session's own export.
  ASSERT_EQ(runCli("db export --db sqlite:" + db.string() + " --session 2 --out " + exported.string()).code, 0);
  const io::Recording rec = io::readTrajectoryCsv(exported);
  double path = 0.0;
  const auto& right = rec.tracks.at(1);
  for (std::size_t i = 1; i < right.size(); ++i) path += (right[i].position - right[i - 1].position).norm();
  bool found = false;
  for (const MeasureRow& r : rows)
    if (r.subject == "s1" && r.condition == "fast" && r.measure == "path_length_mm_t1") {
      EXPECT_NEAR(r.value, path, 1e-9 * std::max(1.0, path));
      EXPECT_GT(r.value, 10.0) << "the right instrument moved";
      found = true;
    }
  EXPECT_TRUE(found);
  // One subject under two conditions: a complete table that study stats reads.
  EXPECT_EQ(runCli("study stats --in " + file.string() + " --out " + stats.string()).code, 0) << test::cliStderr();
  EXPECT_EQ(runCli(base + " --session 9 --subject s1 --condition x --append").code, 2);
}

}  // namespace
}  // namespace aramis::study
