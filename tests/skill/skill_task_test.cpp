// Task patterns (docs/formats/task.md): the shipped knot-tying task and the refusal of
// self-contradictory tasks with the file and element named.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/model/config_error.hpp"
#include "aramis/skill/task.hpp"

namespace aramis::skill {
namespace {

nlohmann::json shippedKnot() {
  std::ifstream in(resolveModel("tasks", "knot-tying"));
  return nlohmann::json::parse(in);
}

std::string refusal(const nlohmann::json& doc) {
  // One file per test process: ctest runs this file's tests in parallel processes.
  const auto file = std::filesystem::temp_directory_path() /
                    ("aramis_skill_task_test_" + std::to_string(::getpid()) + "_" +
                     ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".json");
  std::ofstream(file) << doc.dump(2);
  try {
    loadTask(file);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;  // the file is named
    return what;
  }
  ADD_FAILURE() << "task was accepted";
  return {};
}

TEST(SkillTask, KnotTyingShipsUnderItsName) {
  const Task t = loadTaskNamed("knot-tying");
  EXPECT_EQ(t.name, "knot-tying");
  ASSERT_EQ(t.tracks.size(), 3U);
  EXPECT_EQ(t.tracks[0].tasklets.size(), 6U);
  EXPECT_EQ(t.tracks[1].tasklets.size(), 4U);
  EXPECT_FALSE(t.tracks[2].learned);
  EXPECT_EQ(t.tracks[0].initial_grip, 1);
  EXPECT_EQ(t.tracks[1].initial_grip, 0);
  EXPECT_EQ(t.tasklet({2, 2})->type, TaskletType::kSync);
  EXPECT_EQ(*t.tasklet({2, 2})->partner, (TaskletRef{1, 3}));
  EXPECT_EQ(t.tasklet({1, 4})->end, EventType::kSynced);
  EXPECT_EQ(t.relations.size(), 7U);  // 3.2 < 2.3: the assistant delivers before the left jaw grasps
  EXPECT_DOUBLE_EQ(t.thresholds.cluster_radius_mm, 1.5);
  EXPECT_DOUBLE_EQ(t.thresholds.cluster_min_s, 0.2);
  EXPECT_EQ(t.thresholds.turn_runs, 10);
  EXPECT_EQ(t.thresholds.turn_disturbances, 3);
}

TEST(SkillTask, CyclicPrecedenceIsRefused) {
  nlohmann::json d = shippedKnot();
  d["relations"].push_back({"1.6", "<", "2.1"});  // with 2.1 < 1.2 < ... < 1.6
  EXPECT_NE(refusal(d).find("cyclic precedence"), std::string::npos);
}

TEST(SkillTask, SyncWithoutTwoDPartnerIsRefused) {
  nlohmann::json d = shippedKnot();
  d["tracks"][1]["tasklets"][1]["partner"] = "1.1";
  const std::string why = refusal(d);
  EXPECT_NE(why.find("not a 2d tasklet"), std::string::npos) << why;
  EXPECT_NE(why.find("tracks[1].tasklets[1]"), std::string::npos) << why;
  d["tracks"][1]["tasklets"][1].erase("partner");
  EXPECT_NE(refusal(d).find("needs a \"partner\""), std::string::npos);
}

TEST(SkillTask, UnknownEventsTypesAndTaskletsAreRefused) {
  nlohmann::json d = shippedKnot();
  d["tracks"][0]["tasklets"][0]["end"] = "wiggle";
  std::string why = refusal(d);
  EXPECT_NE(why.find("unknown event 'wiggle'"), std::string::npos) << why;
  EXPECT_NE(why.find("tracks[0].tasklets[0].end"), std::string::npos) << why;
  d = shippedKnot();
  d["tracks"][0]["tasklets"][3]["end"] = {{"synced", "2.9"}};
  EXPECT_NE(refusal(d).find("unknown tasklet 2.9"), std::string::npos);
  d = shippedKnot();
  d["relations"].push_back({"1.1", "<", "5.1"});
  EXPECT_NE(refusal(d).find("unknown tasklet 5.1"), std::string::npos);
  d = shippedKnot();
  d["relations"].push_back({"1.1", "<", "1.2"});
  EXPECT_NE(refusal(d).find("different tracks"), std::string::npos);
  d = shippedKnot();
  d["tracks"][0]["tasklets"][1]["type"] = "spiral";
  EXPECT_NE(refusal(d).find("unknown tasklet type 'spiral'"), std::string::npos);
  d = shippedKnot();
  d["relations"][0][1] = "<<";
  EXPECT_NE(refusal(d).find("unknown relation '<<'"), std::string::npos);
  d = shippedKnot();
  d["thresholds"]["cluster_radius"] = 2;
  EXPECT_NE(refusal(d).find("unknown threshold 'cluster_radius'"), std::string::npos);
  d = shippedKnot();
  d["tracks"][0]["tasklets"][2]["id"] = "1.4";
  EXPECT_NE(refusal(d).find("must be numbered 1.3"), std::string::npos);
  d = shippedKnot();
  d["schema"] = "aramis.task/9";
  refusal(d);
}

TEST(SkillTask, EqualEndsThatForceZeroDurationAreRefused) {
  nlohmann::json d = shippedKnot();
  d["relations"].push_back({"1.4", "=", "2.4"});  // 2.4 follows 2.3 = 1.4: it would end where it starts
  refusal(d);
}

TEST(SkillTask, OtherTasksLoadWithoutCodeChanges) {
  const nlohmann::json d = {{"schema", "aramis.task/1"},
                            {"name", "reach-and-circle"},
                            {"tracks",
                             {{{"track", 1},
                               {"initial", {{"grip", 0}}},
                               {"tasklets",
                                {{{"id", "1.1"}, {"type", "linear"}, {"end", "grip_close"}},
                                 {{"id", "1.2"}, {"type", "2d"}, {"end", "cluster"}},
                                 {{"id", "1.3"}, {"type", "linear"}, {"end", "recording_end"}}}}}}}};
  const Task t = parseTask(d, "inline");
  EXPECT_EQ(t.tracks.size(), 1U);
  EXPECT_EQ(t.tasklet({1, 2})->type, TaskletType::k2d);
}

}  // namespace
}  // namespace aramis::skill
