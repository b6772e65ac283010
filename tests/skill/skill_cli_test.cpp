// aramis-cli skill (docs/cli.md "skill") on the real binary, the knowledge base in SQLite,
// and the JIGSAWS importer on a hand-made 76-column fixture (tests/data/skill).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/jigsaws.hpp"
#include "aramis/skill/knowledge_base.hpp"
#include "aramis/skill/learner.hpp"
#include "aramis/storage/store.hpp"
#include "cli_runner.hpp"

namespace aramis::skill {
namespace {

namespace fs = std::filesystem;
using test::runCli;

class SkillCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aramis_skill_cli_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string db() const { return "sqlite:" + path("kb.sqlite"); }
  std::string demo(const std::string& name, const SynthOptions& o) const {
    io::writeTrajectoryCsv(path(name), synthesizeKnotDemo(o).recording);
    return path(name);
  }
  fs::path dir_;
};

TEST_F(SkillCli, LearnAcceptsAValidDemonstrationAndStoresIt) {
  SynthOptions o;
  o.seed = 3;
  o.rate_hz = 250;
  o.time_offset_s = 1234.5;
  const SynthDemo truth = synthesizeKnotDemo(o);
  const std::string file = demo("demo.csv", o);
  const auto r = runCli("skill learn --task knot-tying --demo " + file + " --db " + db() + " --name first");
  ASSERT_EQ(r.code, 0) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("accepted"), true);
  EXPECT_GT(j.at("demonstration").get<long>(), 0);
  ASSERT_EQ(j.at("primitives").size(), 10U);
  const auto& p0 = j.at("primitives")[0];
  EXPECT_EQ(p0.at("track"), 1);
  EXPECT_EQ(p0.at("index"), 1);
  EXPECT_EQ(p0.at("type"), "linear");
  EXPECT_GT(p0.at("t0").get<double>(), 1234.5);  // the CSV's own time base
  for (const auto& p : j.at("primitives")) {
    EXPECT_LT(p.at("t0").get<double>(), p.at("t1").get<double>());
    for (const TruthWindow& w : truth.truth)
      if (w.id.track == p.at("track") && w.id.index == p.at("index")) {
        EXPECT_GE(p.at("t1").get<double>(), w.lo);
        EXPECT_LE(p.at("t1").get<double>(), w.hi);
      }
  }
  EXPECT_EQ(j.at("primitives")[7].at("type"), "sync");  // 2.2
  const auto list = runCli("skill list --db " + db());
  ASSERT_EQ(list.code, 0);
  const auto l = nlohmann::json::parse(list.out);
  ASSERT_EQ(l.at("demonstrations").size(), 1U);
  EXPECT_EQ(l.at("demonstrations")[0].at("primitives"), 10);
  EXPECT_EQ(l.at("demonstrations")[0].at("task"), "knot-tying");
  // The features are in the store.
  const auto store = storage::openStore(db());
  const auto demos = store->loadKnowledge("knot-tying");
  ASSERT_EQ(demos.size(), 1U);
  ASSERT_EQ(demos[0].primitives.size(), 10U);
  EXPECT_TRUE(nlohmann::json::parse(demos[0].primitives[2].features_json).contains("plane"));
  const auto k = runCli("skill knowledge --task knot-tying --db " + db());
  ASSERT_EQ(k.code, 0) << test::cliStderr();
  EXPECT_EQ(nlohmann::json::parse(k.out).at("demonstrations"), 1);
}

TEST_F(SkillCli, RejectedDemonstrationExitsThreeAndStoresNothing) {
  SynthOptions o;
  o.seed = 4;
  o.missing_grasp = true;
  const auto r = runCli("skill learn --task knot-tying --demo " + demo("bad.csv", o) + " --db " + db());
  ASSERT_EQ(r.code, 3) << r.out << test::cliStderr();
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("accepted"), false);
  const std::string reason = j.at("reason");
  EXPECT_NE(reason.find("track 2"), std::string::npos) << reason;
  EXPECT_NE(reason.find("tasklet 2.3"), std::string::npos) << reason;
  EXPECT_NE(reason.find("grip_close"), std::string::npos) << reason;
  EXPECT_FALSE(fs::exists(path("kb.sqlite")));  // not even opened
}

TEST_F(SkillCli, MalformedInputExitsTwo) {
  std::ofstream(path("broken.csv")) << "t,track,x,y,z,qw,qx,qy,qz,grip,fx,fy,fz\n0,1,0,0,0,1,0,0,0,1,0,0\n";
  auto r = runCli("skill learn --task knot-tying --demo " + path("broken.csv") + " --db " + db());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("broken.csv:2"), std::string::npos) << test::cliStderr();
  SynthOptions o;
  const std::string good = demo("good.csv", o);
  r = runCli("skill learn --task no-such-task --demo " + good + " --db " + db());
  EXPECT_EQ(r.code, 2);
  r = runCli("skill learn --task knot-tying --demo " + good + " --db nosuch:x");
  EXPECT_EQ(r.code, 2);
  r = runCli("skill learn --task knot-tying --db " + db());
  EXPECT_EQ(r.code, 2);
  r = runCli("skill frobnicate --db " + db());
  EXPECT_EQ(r.code, 2);
  std::ofstream(path("cyclic.json")) << R"({"schema":"aramis.task/1","name":"c","tracks":[
    {"track":1,"initial":{"grip":0},"tasklets":[{"id":"1.1","type":"linear","end":"cluster"}]},
    {"track":2,"initial":{"grip":0},"tasklets":[{"id":"2.1","type":"linear","end":"cluster"}]}],
    "relations":[["1.1","<","2.1"],["2.1","<","1.1"]]})";
  r = runCli("skill learn --task " + path("cyclic.json") + " --demo " + good + " --db " + db());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("cyclic precedence"), std::string::npos) << test::cliStderr();
  EXPECT_FALSE(fs::exists(path("kb.sqlite")));
}

TEST_F(SkillCli, JigsawsFixtureImportsAndLearningEndsCleanly) {
  const std::string fixture = std::string(ARAMIS_TEST_DATA_DIR) + "/skill/jigsaws_fixture.csv";
  const io::Recording rec = importJigsaws(fixture);
  ASSERT_EQ(rec.tracks.size(), 2U);
  EXPECT_EQ(rec.tracks.at(1).size(), 90U);
  // Row 0 of SLAVE_RIGHT: x = 0.05 * 1.5 m = 75 mm; t = row / 30 Hz.
  EXPECT_NEAR(rec.tracks.at(1)[0].position.x(), 75.0, 1e-3);
  EXPECT_NEAR(rec.tracks.at(1)[30].t, 1.0, 1e-12);
  EXPECT_EQ(rec.tracks.at(2)[0].grip, 1.0);   // angle -0.5 rad: closed
  EXPECT_EQ(rec.tracks.at(2)[31].grip, 0.0);  // angle 0.5 rad: open
  const auto r = runCli("skill import-jigsaws --in " + fixture + " --out " + path("j.csv"));
  ASSERT_EQ(r.code, 0) << test::cliStderr();
  const io::Recording back = io::readTrajectoryCsv(path("j.csv"));
  EXPECT_EQ(back.rowCount(), 180U);
  const auto learn = runCli("skill learn --task knot-tying --demo " + path("j.csv") + " --db " + db());
  ASSERT_TRUE(learn.code == 0 || learn.code == 3) << learn.code << test::cliStderr();
  const auto j = nlohmann::json::parse(learn.out);
  if (learn.code == 3) {
    EXPECT_FALSE(j.at("reason").get<std::string>().empty());
  }
  // Malformed JIGSAWS rows are named.
  std::ofstream(path("short.csv")) << "1,2,3\n";
  EXPECT_EQ(runCli("skill import-jigsaws --in " + path("short.csv") + " --out " + path("x.csv")).code, 2);
  EXPECT_NE(test::cliStderr().find("short.csv:1"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("x.csv")));
}

TEST_F(SkillCli, KnowledgeBaseRoundTripThroughTheStore) {
  const Task task = loadTaskNamed("knot-tying");
  const auto store = storage::openStore(db());
  KnowledgeBase kb(*store);
  for (std::uint64_t seed = 30; seed < 33; ++seed) {
    SynthOptions o;
    o.seed = seed;
    const SynthDemo d = synthesizeKnotDemo(o);
    const LearnOutcome out = learnDemonstration(task, d.recording);
    ASSERT_TRUE(out.accepted) << out.reason;
    EXPECT_GT(kb.save(task, "demo" + std::to_string(seed), d.recording, out), 0);
  }
  EXPECT_EQ(kb.list().size(), 3U);
  const nlohmann::json k = kb.knowledge(task);
  EXPECT_EQ(k.at("demonstrations"), 3);
  EXPECT_EQ(k.at("tasklets").at("1.5").at("from_demonstrations"), 3);
}

}  // namespace
}  // namespace aramis::skill
