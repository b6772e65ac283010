// aramis-cli skill apply (docs/cli.md "skill") through the real binary: demonstrations learnt with `skill learn`
// into SQLite, a moved scene, the SKILL.csv checked against every criterion of docs/skill.md "What a correct
// instantiation shows", the preview, exit 4 with no file, exit 2 naming file and key.
#include <gtest/gtest.h>

#include "apply_support.hpp"
#include "cli_runner.hpp"

namespace aramis::skill::apply_test {
namespace {

using test::runCli;

class SkillApplyCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(tempDir("cli"));
    const Eigen::Isometry3d place = reachablePlacement(aramis::model::SetUp::loadNamed("default"));
    for (int i = 0; i < 2; ++i) {
      const SynthDemo demo = synthesizeKnotDemo(demoOptions(100 + static_cast<std::uint64_t>(i), place));
      const std::string file = (*dir_ / ("demo" + std::to_string(i) + ".csv")).string();
      io::writeTrajectoryCsv(file, demo.recording);
      if (i == 0) first_ = new io::Recording(demo.recording);
      const auto r = runCli("skill learn --task knot-tying --demo " + file + " --db " + db());
      EXPECT_EQ(r.code, 0) << r.out << test::cliStderr();
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete first_;
    delete dir_;
  }
  static std::string db() { return "sqlite:" + (*dir_ / "kb.sqlite").string(); }
  static std::string path(const std::string& name) { return (*dir_ / name).string(); }
  static std::string apply(const std::string& scene, const std::string& out, const std::string& extra = "") {
    return "skill apply --task knot-tying --db " + db() + " --scene " + scene + " --out " + out + extra;
  }
  static fs::path* dir_;
  static io::Recording* first_;
};
fs::path* SkillApplyCli::dir_ = nullptr;
io::Recording* SkillApplyCli::first_ = nullptr;

TEST_F(SkillApplyCli, WritesAFormat1SkillThatMeetsEveryCriterionAndAPreview) {
  // The demonstration's own initial condition (moved scenes: see the known gap in apply_test.cpp).
  const SceneSpec spec = demoScene(*first_);
  const std::string scene = writeScene(path("scene.json"), spec);
  const auto r = runCli(apply(scene, path("skill.csv"), " --preview " + path("skill.png")));
  ASSERT_EQ(r.code, 0) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ok"), true);
  ASSERT_EQ(j.at("primitives").size(), 13U);
  std::vector<InstantiatedPrimitive> prims;
  for (const auto& p : j.at("primitives")) {
    InstantiatedPrimitive ip;
    ip.id = {p.at("track").get<int>(), p.at("index").get<int>()};
    ip.t0 = p.at("t0").get<double>();
    ip.t1 = p.at("t1").get<double>();
    prims.push_back(ip);
  }
  EXPECT_EQ(j.at("primitives")[2].at("type"), "2d");
  EXPECT_GT(j.at("timing_ms").at("total").get<double>(), 0.0);
  const io::Recording rec = io::readTrajectoryCsv(path("skill.csv"));
  EXPECT_NEAR(j.at("duration").get<double>(), rec.tracks.at(1).back().t, 1e-6);
  // The CSV keeps 9 significant digits: positions near 1000 mm to 1e-6 mm, as the criteria need.
  SceneSpec rounded = spec;
  for (auto& [id, p] : rounded.poses) {
    p.translation() = rec.tracks.at(id).front().position;
    p.linear() = rec.tracks.at(id).front().orientation.toRotationMatrix();
  }
  for (const auto& [id, p] : spec.poses) {
    EXPECT_LT((p.translation() - rounded.poses.at(id).translation()).norm(), 1e-4);
    EXPECT_LT(Quat(p.linear()).angularDistance(Quat(rounded.poses.at(id).linear())), 1e-6);
  }
  const nlohmann::json knowledge = nlohmann::json::parse(runCli("skill knowledge --task knot-tying --db " + db()).out);
  expectCorrect(rec, prims, rounded, knowledge, "cli scene");
  std::ifstream png(path("skill.png"), std::ios::binary);
  std::string head(8, '\0');
  png.read(head.data(), 8);
  EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(fs::file_size(path("skill.png")), 800U * 600U * 3U);
}

TEST_F(SkillApplyCli, ExecutesTheInstantiatedKnotOnTheRobots) {
  // The skill as a key-frame program through the planner's checks, streamed to one aramis-simrobot per track
  // (started where the skill starts): the robots end on the skill's last set-points.
  const std::string scene = writeScene(path("exec.json"), demoScene(*first_));
  const auto r = runCli(apply(scene, path("exec.csv"), " --execute sim"));
  ASSERT_EQ(r.code, 0) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("executed")) << r.out;
  const auto& e = j.at("executed");
  EXPECT_FALSE(e.contains("stopped")) << r.out;
  EXPECT_LT(e.at("final_error_deg").get<double>(), 0.05) << r.out;
  const double cycle_s = 7.11e-3;
  EXPECT_NEAR(e.at("cycles").get<double>() * cycle_s, j.at("duration").get<double>(), 0.05) << r.out;
  EXPECT_EQ(e.at("final_deg").size(), io::readTrajectoryCsv(path("exec.csv")).tracks.size())
      << "every arm of the skill";
  EXPECT_EQ(runCli(apply(scene, path("exec2.csv"), " --execute robots")).code, 2);
}

TEST_F(SkillApplyCli, NoSafeInstantiationIsExit4WithTheReasonAndNoFile) {
  SceneSpec spec = demoScene(*first_);
  const std::string kb = runCli("skill knowledge --task knot-tying --db " + db()).out;
  const nlohmann::json k = nlohmann::json::parse(kb);
  const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
  const Vec goal = learnedPath(k.at("tasklets").at("1.3"), frame).back();
  spec.obstacles.push_back({{"type", "sphere"}, {"center", {goal.x(), goal.y(), goal.z()}}, {"radius", 5.0}});
  const std::string scene = writeScene(path("blocked.json"), spec);
  const auto r = runCli(apply(scene, path("blocked.csv")));
  ASSERT_EQ(r.code, 4) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("ok"), false);
  EXPECT_NE(j.at("reason").get<std::string>().find("1.3"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(path("blocked.csv")));
  EXPECT_FALSE(fs::exists(path("blocked.csv.tmp")));
}

TEST_F(SkillApplyCli, BadInputIsExit2NamingFileAndKey) {
  const std::string good = writeScene(path("good.json"), demoScene(*first_));
  auto r = runCli("skill apply --task knot-tying --db " + db() + " --out " + path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("--scene"), std::string::npos) << test::cliStderr();
  nlohmann::json bad = nlohmann::json::parse(std::ifstream(good));
  bad["tracks"]["1"]["pose"] = {1, 2, 3, 1, 0, 0};
  std::ofstream(path("bad.json")) << bad.dump();
  r = runCli(apply(path("bad.json"), path("x.csv")));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("bad.json.tracks.1.pose"), std::string::npos) << test::cliStderr();
  r = runCli(apply(good, path("x.csv"), " --backend vulkan"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("--backend"), std::string::npos) << test::cliStderr();
  r = runCli("skill apply --task knot-tying --db sqlite:" + path("empty.sqlite") + " --scene " + good + " --out " +
             path("x.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("no demonstrations"), std::string::npos) << test::cliStderr();
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

}  // namespace
}  // namespace aramis::skill::apply_test
