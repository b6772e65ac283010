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
  std::ifstream in(model::resolveModel("tasks", "knot-tying"));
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
  } catch (const model::ConfigError& e) {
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

// Two tracks, a repeated throw on each, labels for the references (docs/formats/task.md
// "Repeats and labels").
nlohmann::json repeatedThrows() {
  return nlohmann::json::parse(R"({
    "schema": "aramis.task/1", "name": "throws",
    "tracks": [
      {"track": 1, "initial": {"grip": 0}, "tasklets": [
        {"repeat": 2, "tasklets": [
          {"label": "take", "type": "linear", "end": "departure", "grip": "ends_closed"},
          {"label": "loop", "type": "2d", "end": {"synced": "hold"}, "min_loops": 0.4,
           "loops_around": {"track": 2, "registered": false}},
          {"label": "pull_r", "type": "linear", "end": "grip_open"}]},
        {"label": "rest", "type": "linear", "end": "recording_end"}]},
      {"track": 2, "initial": {"grip": 1}, "tasklets": [
        {"repeat": 2, "tasklets": [
          {"label": "hold", "type": "linear", "end": "grip_open", "grip": "any"},
          {"label": "pull_l", "type": "linear", "end": "grip_open"}]}]}],
    "relations": [["pull_r", "=", "pull_l"], ["loop#2", "<", "pull_l#2"], ["rest", "!=", "2.1"]]})");
}

TEST(SkillTask, RepeatBlocksExpandIntoNumberedTaskletsAndOneRelationPerCopy) {
  const Task t = parseTask(repeatedThrows(), "inline");
  ASSERT_EQ(t.tracks[0].tasklets.size(), 7U);
  ASSERT_EQ(t.tracks[1].tasklets.size(), 4U);
  EXPECT_EQ(t.tasklet({1, 4})->label, "take#2");
  EXPECT_EQ(t.tasklet({1, 7})->label, "rest");
  EXPECT_EQ(t.tasklet({1, 1})->end, EventType::kDeparture);
  EXPECT_EQ(t.tasklet({1, 1})->grip, GripRule::kEndsClosed);
  EXPECT_EQ(t.tasklet({2, 1})->grip, GripRule::kAny);
  EXPECT_EQ(t.tasklet({2, 2})->grip, GripRule::kHeld);
  // A label inside a repeat names the copy of the same repetition.
  EXPECT_EQ(*t.tasklet({1, 2})->end_ref, (TaskletRef{2, 1}));
  EXPECT_EQ(*t.tasklet({1, 5})->end_ref, (TaskletRef{2, 3}));
  EXPECT_EQ(t.tasklet({1, 5})->loops_around, 2);
  EXPECT_FALSE(t.tasklet({1, 5})->loops_registered);
  ASSERT_EQ(t.relations.size(), 4U);
  EXPECT_EQ(t.relations[0].str(), "1.3 = 2.2");
  EXPECT_EQ(t.relations[1].str(), "1.6 = 2.4");
  EXPECT_EQ(t.relations[2].str(), "1.5 < 2.4");
  EXPECT_EQ(t.relations[3].str(), "1.7 != 2.1");
  // Written out by hand, the same task parses to the same tasklets.
  const Task shipped = loadTaskNamed("knot-tying");
  EXPECT_TRUE(shipped.tasklet({1, 3})->loops_registered);
  EXPECT_EQ(shipped.tasklet({1, 3})->grip, GripRule::kHeld);
}

TEST(SkillTask, JigsawsKnotTyingShipsTwoThrowsOnTwoTracks) {
  const Task t = loadTaskNamed("jigsaws-knot-tying");
  ASSERT_EQ(t.tracks.size(), 2U);
  ASSERT_EQ(t.tracks[0].tasklets.size(), 6U);
  ASSERT_EQ(t.tracks[1].tasklets.size(), 6U);
  EXPECT_EQ(t.tracks[0].initial_grip, 0);
  EXPECT_EQ(t.tracks[1].initial_grip, 1);
  for (int copy = 0; copy < 2; ++copy) {
    const TaskletDef& loop = *t.tasklet({1, 2 + 3 * copy});
    EXPECT_EQ(loop.type, TaskletType::k2d);
    EXPECT_FALSE(loop.loops_registered);
    EXPECT_EQ(*loop.end_ref, (TaskletRef{2, 1 + 3 * copy}));
  }
  EXPECT_EQ(t.relations.size(), 2U);
}

TEST(SkillTask, MalformedRepeatsAndLabelsAreNamedByKey) {
  auto refusedWith = [](const nlohmann::json& d, const std::string& key, const std::string& what) {
    const std::string why = refusal(d);
    EXPECT_NE(why.find(key), std::string::npos) << why;
    EXPECT_NE(why.find(what), std::string::npos) << why;
  };
  nlohmann::json d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["repeat"] = 0;
  refusedWith(d, "tracks[0].tasklets[0].repeat", "at least 1");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["repeat"] = "twice";
  refusedWith(d, "tracks[0].tasklets[0].repeat", "integer");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"] = nlohmann::json::array();
  refusedWith(d, "tracks[0].tasklets[0].tasklets", "non-empty");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["times"] = 2;
  refusedWith(d, "tracks[0].tasklets[0]", "unknown key 'times'");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"][0]["id"] = "1.1";
  refusedWith(d, "tracks[0].tasklets[0].tasklets[0].id", "give a \"label\"");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"].push_back(d["tracks"][1]["tasklets"][0]);
  refusedWith(d, "tracks[0].tasklets[0].tasklets[3]", "do not nest");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"][1]["end"]["synced"] = "grasp";
  refusedWith(d, "tracks[0].tasklets[0].tasklets[1].end.synced", "unknown tasklet or label 'grasp'");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][1]["end"] = {{"synced", "hold"}};
  refusedWith(d, "tracks[0].tasklets[1].end.synced", "name the copy as hold#K");
  d = repeatedThrows();
  d["relations"].push_back({"loop#3", "<", "2.4"});
  refusedWith(d, "relations[3][0]", "has 2 copies");
  d = repeatedThrows();
  d["relations"].push_back({"rest#1", "<", "2.4"});
  refusedWith(d, "relations[3][0]", "not repeated");
  d = repeatedThrows();
  d["tracks"][1]["tasklets"][0]["tasklets"][1]["label"] = "hold";
  refusedWith(d, "tracks[1].tasklets[0].tasklets[1].label", "used twice");
  d = repeatedThrows();
  d["tracks"][1]["tasklets"][0]["tasklets"][1]["label"] = "2.2";
  refusedWith(d, "tracks[1].tasklets[0].tasklets[1].label", "without '.' or '#'");
  d = repeatedThrows();
  d["tracks"][1]["tasklets"][0]["repeat"] = 3;
  refusedWith(d, "tracks[0].tasklets[0].tasklets[1].end.synced", "repeated 3 times, this tasklet's repeat block 2");
  d["tracks"][0]["tasklets"][0]["tasklets"][1]["end"] = "cluster";
  refusedWith(d, "relations[0]", "repeated 2 and 3 times");
  d = repeatedThrows();
  d["tracks"][1]["tasklets"][0]["tasklets"][0]["grip"] = "tight";
  refusedWith(d, "tracks[1].tasklets[0].grip", "unknown grip rule 'tight'");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"][1]["loops_around"] = {{"track", 2}, {"frame", "own"}};
  refusedWith(d, "loops_around", "unknown key 'frame'");
  d = repeatedThrows();
  d["tracks"][0]["tasklets"][0]["tasklets"][1]["loops_around"] = {{"track", 2}, {"registered", "no"}};
  refusedWith(d, "loops_around.registered", "true or false");
}

}  // namespace
}  // namespace aramis::skill
