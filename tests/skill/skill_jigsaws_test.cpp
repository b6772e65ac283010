// The shipped jigsaws-knot-tying task on the four JIGSAWS sample trials (tests/data/jigsaws,
// copied from the public release): the real aramis-cli imports each trial and learns it;
// the primitive ends are scored against the human gesture transcriptions with this test's
// own code (docs/skill.md, "JIGSAWS knot tying").
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "aramis/model/config_error.hpp"
#include "aramis/skill/decomposition.hpp"
#include "aramis/skill/events.hpp"
#include "aramis/skill/jigsaws.hpp"
#include "cli_runner.hpp"

namespace aramis::skill {
namespace {

namespace fs = std::filesystem;
using test::runCli;

constexpr double kFrameRate = 30.0;  // JIGSAWS kinematics and transcriptions
constexpr double kMergeS = 0.2;      // primitive ends of both tracks closer than this are one boundary
constexpr double kToleranceS = 0.5;  // a detected boundary matches a transcribed one within this

const fs::path kData = fs::path(ARAMIS_TEST_DATA_DIR) / "jigsaws";

// Transcribed boundaries: the end of every gesture but the last. A line is `FIRST LAST
// GESTURE`, frames counted from 1 at 30 Hz; the next gesture starts at frame LAST + 1, i.e.
// t = LAST / 30 in the importer's time base (t = row / 30, rows from 0).
std::vector<double> transcribedBoundaries(const std::string& trial) {
  std::ifstream in(kData / "transcriptions" / (trial + ".txt"));
  EXPECT_TRUE(in.good()) << trial;
  std::vector<double> ends;
  int first = 0, last = 0;
  std::string gesture;
  while (in >> first >> last >> gesture) ends.push_back(last / kFrameRate);
  if (!ends.empty()) ends.pop_back();
  return ends;
}

// The t1 of every primitive, both tracks, merged where closer than kMergeS.
std::vector<double> detectedBoundaries(const nlohmann::json& learned) {
  std::vector<double> t1;
  for (const auto& p : learned.at("primitives")) t1.push_back(p.at("t1").get<double>());
  std::sort(t1.begin(), t1.end());
  std::vector<double> merged;
  for (double t : t1)
    if (merged.empty() || t - merged.back() > kMergeS) merged.push_back(t);
  return merged;
}

struct Score {
  std::size_t matched = 0, detected = 0, transcribed = 0;
  double recall() const { return transcribed ? static_cast<double>(matched) / static_cast<double>(transcribed) : 0; }
  double precision() const { return detected ? static_cast<double>(matched) / static_cast<double>(detected) : 0; }
};

// One-to-one matching within kToleranceS, closest pairs first.
Score score(const std::vector<double>& detected, const std::vector<double>& truth) {
  struct Pair {
    double d;
    std::size_t i, k;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < detected.size(); ++i)
    for (std::size_t k = 0; k < truth.size(); ++k)
      if (std::abs(detected[i] - truth[k]) <= kToleranceS) pairs.push_back({std::abs(detected[i] - truth[k]), i, k});
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d < b.d; });
  std::vector<char> used_d(detected.size(), 0), used_t(truth.size(), 0);
  Score s{0, detected.size(), truth.size()};
  for (const Pair& p : pairs)
    if (!used_d[p.i] && !used_t[p.k]) {
      used_d[p.i] = used_t[p.k] = 1;
      ++s.matched;
    }
  return s;
}

class SkillJigsaws : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("aramis_skill_jigsaws_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // import-jigsaws with its defaults, then learn with the shipped task; the learn output.
  nlohmann::json importAndLearn(const std::string& trial) const {
    const std::string demo = (dir_ / (trial + ".csv")).string();
    const auto imported = runCli("skill import-jigsaws --in " + (kData / (trial + ".csv")).string() + " --out " + demo);
    EXPECT_EQ(imported.code, 0) << trial << ": " << test::cliStderr();
    const auto learned = runCli("skill learn --task jigsaws-knot-tying --demo " + demo +
                                " --db sqlite:" + (dir_ / "kb.sqlite").string());
    EXPECT_EQ(learned.code, 0) << trial << ": " << learned.out << test::cliStderr();
    return nlohmann::json::parse(learned.out);
  }

  fs::path dir_;
};

TEST_F(SkillJigsaws, SampleTrialsAreAcceptedWithPrimitiveEndsOnTheGestureBoundaries) {
  Score all;
  for (const std::string trial : {"Knot_Tying_B001", "Knot_Tying_C002", "Knot_Tying_E003", "Knot_Tying_G003"}) {
    const nlohmann::json learned = importAndLearn(trial);
    ASSERT_EQ(learned.at("accepted"), true) << trial << ": " << learned.dump();
    const Score s = score(detectedBoundaries(learned), transcribedBoundaries(trial));
    std::printf("%s: recall %.2f precision %.2f (%zu matched, %zu detected, %zu transcribed)\n", trial.c_str(),
                s.recall(), s.precision(), s.matched, s.detected, s.transcribed);
    all.matched += s.matched;
    all.detected += s.detected;
    all.transcribed += s.transcribed;
  }
  std::printf("all four: recall %.2f precision %.2f\n", all.recall(), all.precision());
  // Issue 17 aims at 0.8 each on trials kept back; these four reach 0.81 / 0.83 pooled (29 matched,
  // 35 detected, 36 transcribed; docs/skill.md gives the figures per trial and what is missed). The
  // floors keep what is reached: one boundary fewer matched falls below either.
  EXPECT_GE(all.recall(), 0.80);
  EXPECT_GE(all.precision(), 0.82);
}

// The rests the tasklets end on depend on the cluster thresholds (radius, duration). The shipped task carries a
// list of retries (docs/formats/task.md "Retries"): with its base thresholds changed to settings under which some
// trials are rejected, the retries still accept every trial, and the pooled recall does not fall.
TEST_F(SkillJigsaws, ThresholdVariationsAreCarriedByTheTasksRetries) {
  const std::vector<std::string> trials = {"Knot_Tying_B001", "Knot_Tying_C002", "Knot_Tying_E003", "Knot_Tying_G003"};
  for (const std::string& trial : trials)
    ASSERT_EQ(runCli("skill import-jigsaws --in " + (kData / (trial + ".csv")).string() + " --out " +
                     (dir_ / (trial + ".csv")).string())
                  .code,
              0);
  const nlohmann::json shipped =
      nlohmann::json::parse(std::ifstream(model::resolveModel("tasks", "jigsaws-knot-tying")));
  ASSERT_TRUE(shipped.at("thresholds").contains("retry"));
  struct RetryTally {
    int accepted = 0;
    Score score;
  };
  const auto run = [&](double radius, double duration, bool retries) {
    nlohmann::json task = shipped;
    task["thresholds"]["cluster_radius_mm"] = radius;
    task["thresholds"]["cluster_min_s"] = duration;
    if (!retries) task["thresholds"].erase("retry");
    const fs::path file = dir_ / "varied.json";
    std::ofstream(file) << task.dump();
    RetryTally tally;
    for (const std::string& trial : trials) {
      const auto learned =
          runCli("skill learn --task " + file.string() + " --demo " + (dir_ / (trial + ".csv")).string() +
                 " --db sqlite:" + (dir_ / "varied.sqlite").string());
      const std::vector<double> truth = transcribedBoundaries(trial);
      tally.score.transcribed += truth.size();
      if (learned.code != 0) continue;
      ++tally.accepted;
      const Score s = score(detectedBoundaries(nlohmann::json::parse(learned.out)), truth);
      tally.score.matched += s.matched;
      tally.score.detected += s.detected;
    }
    return tally;
  };
  int with = 0, without = 0;
  double recall_with = 0.0, recall_without = 0.0;
  for (const auto& [radius, duration] :
       std::vector<std::pair<double, double>>{{1.5, 0.15}, {2.0, 0.2}, {2.5, 0.15}, {1.0, 0.3}}) {
    const RetryTally a = run(radius, duration, true), b = run(radius, duration, false);
    std::printf("cluster %.1f mm / %.2f s: with retries %d of 4 accepted, recall %.2f; without %d, recall %.2f\n",
                radius, duration, a.accepted, a.score.recall(), b.accepted, b.score.recall());
    EXPECT_EQ(a.accepted, 4) << radius << " mm, " << duration << " s";
    with += a.accepted;
    without += b.accepted;
    recall_with += a.score.recall();
    recall_without += b.score.recall();
  }
  EXPECT_LT(without, with) << "these settings reject some trials without the retries";
  EXPECT_GE(recall_with, recall_without);
}

TEST_F(SkillJigsaws, TheScoringCountsEachBoundaryOnce) {
  // Two detections within the tolerance of one boundary: one matches, the other is a false one.
  const Score s = score({1.0, 1.3, 5.0}, {1.1, 3.0});
  EXPECT_EQ(s.matched, 1U);
  EXPECT_DOUBLE_EQ(s.recall(), 0.5);
  EXPECT_NEAR(s.precision(), 1.0 / 3.0, 1e-12);
  nlohmann::json learned = {{"primitives", {{{"t1", 2.0}}, {{"t1", 2.15}}, {{"t1", 2.5}}}}};
  EXPECT_EQ(detectedBoundaries(learned).size(), 2U);  // 2.0 and 2.15 merge
  EXPECT_EQ(transcribedBoundaries("Knot_Tying_C002").size(), 9U);
  EXPECT_NEAR(transcribedBoundaries("Knot_Tying_C002").front(), 82 / 30.0, 1e-12);
}

TEST(SkillJigsawsGrip, RangeRelativeWithHysteresisOrAFixedThreshold) {
  // Range -1.0 .. 0.5 rad: closed below -0.625, open again above -0.1.
  const std::vector<double> angle = {0.2, -1.0, -0.5, -0.2, 0.0, 0.5, -0.3, -0.7, 0.5};
  EXPECT_EQ(jigsawsGrip(angle, {}), (std::vector<int>{0, 1, 1, 1, 0, 0, 0, 1, 0}));
  JigsawsOptions fixed;
  fixed.grip_closed_below_rad = -0.4;
  EXPECT_EQ(jigsawsGrip(angle, fixed), (std::vector<int>{0, 1, 1, 0, 0, 0, 0, 1, 0}));
  EXPECT_EQ(jigsawsGrip({-0.9, -0.9}, {}), (std::vector<int>{0, 0}));  // no range, no gripper action: open
}

TEST_F(SkillJigsaws, GripFractionsOutOfOrderExitTwo) {
  const auto r = runCli("skill import-jigsaws --in " + (kData / "Knot_Tying_C002.csv").string() + " --out " +
                        (dir_ / "x.csv").string() + " --grip-close-fraction 0.7 --grip-open-fraction 0.3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("grip fractions"), std::string::npos) << test::cliStderr();
  EXPECT_FALSE(fs::exists(dir_ / "x.csv"));
}

// A hand-made two-track demonstration on a 10 ms grid for the tasklet checks.
Signal gridSignal(int track, double seconds) {
  Signal s;
  s.track = track;
  for (double t = 0; t <= seconds + 1e-9; t += s.dt) {
    s.t.push_back(t);
    s.p.emplace_back(Eigen::Vector3d::Zero());
    s.q.emplace_back(Eigen::Quaterniond::Identity());
    s.grip.push_back(0);
    s.f.emplace_back(Eigen::Vector3d::Zero());
  }
  return s;
}

TEST(SkillJigsawsLanguage, GripRulesLoopsAgainstAnUnregisteredTrackAndDepartures) {
  const Task task = parseTask(nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t", "tracks": [
      {"track": 1, "initial": {"grip": 0}, "tasklets": [{"label": "a", "type": "2d", "end": "cluster"}]},
      {"track": 2, "initial": {"grip": 0}, "tasklets": [{"label": "b", "type": "linear", "end": "cluster"}]}]})"),
                              "inline");
  Prepared demo;
  Signal right = gridSignal(1, 2.0), left = gridSignal(2, 2.0);
  for (std::size_t i = 0; i < right.size(); ++i) {
    const double a = 2 * 3.14159265358979 * right.t[i] / 2.0;  // one loop in 2 s
    left.p[i] = Eigen::Vector3d(10.0 * right.t[i], 0, 0);      // the left tip moves along x
    // The loop is laid round the left tip, but the left's frame is 30 mm off (not registered).
    right.p[i] = left.p[i] + Eigen::Vector3d(30.0 + 8.0 * std::cos(a), 8.0 * std::sin(a), 0);
    right.grip[i] = right.t[i] >= 1.5 ? 1 : 0;  // closes at 1.5 s
  }
  demo.signals = {{1, right}, {2, left}};
  TaskletDef loop = task.tracks[0].tasklets[0];
  loop.min_loops = 0.8;
  loop.loops_around = 2;
  loop.grip = GripRule::kAny;
  EXPECT_FALSE(checkTasklet(task, loop, demo, 0.0, 2.0).ok);  // around the recorded left tip: none
  loop.loops_registered = false;
  const TaskletCheck relative = checkTasklet(task, loop, demo, 0.0, 2.0);
  EXPECT_TRUE(relative.ok) << relative.detail;
  loop.min_loops = 0.0;         // the grip rules alone
  loop.grip = GripRule::kHeld;  // closed for a quarter of the time: allowed, at a cost
  EXPECT_TRUE(checkTasklet(task, loop, demo, 0.0, 2.0).ok);
  EXPECT_NE(checkTasklet(task, loop, demo, 1.2, 2.0).detail.find("does not hold the gripper"), std::string::npos);
  loop.grip = GripRule::kEndsClosed;
  EXPECT_TRUE(checkTasklet(task, loop, demo, 1.2, 2.0).ok);
  EXPECT_NE(checkTasklet(task, loop, demo, 0.0, 1.2).detail.find("does not end with the gripper closed"),
            std::string::npos);
  loop.grip = GripRule::kEndsOpen;
  EXPECT_FALSE(checkTasklet(task, loop, demo, 0.0, 2.0).ok);
  EXPECT_TRUE(checkTasklet(task, loop, demo, 0.0, 1.2).ok);
  loop.grip = GripRule::kEndsClosed;  // a synced end: closed within the sync tolerance (0.5 s) after it
  loop.end = EventType::kSynced;
  EXPECT_TRUE(checkTasklet(task, loop, demo, 0.0, 1.2).ok);
  EXPECT_FALSE(checkTasklet(task, loop, demo, 0.0, 0.9).ok);
  const std::vector<Event> d = departures({{EventType::kCluster, 1.0, 1.4}, {EventType::kGripOpen, 2.0, 2.0}});
  ASSERT_EQ(d.size(), 1U);
  EXPECT_EQ(d[0].type, EventType::kDeparture);
  EXPECT_DOUBLE_EQ(d[0].t, 1.4);
}

TEST(SkillJigsawsLanguage, AnEndEventDuringARestMovesToTheDepartureWithinTheLimit) {
  auto endWith = [](double until_s) {
    nlohmann::json doc = nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t", "tracks": [
        {"track": 1, "initial": {"grip": 1}, "tasklets": [{"type": "linear", "end": "grip_open"}]}]})");
    doc["tracks"][0]["tasklets"][0]["until_departure_s"] = until_s;
    const Task task = parseTask(doc, "inline");
    Prepared demo;
    Signal s = gridSignal(1, 2.0);
    for (std::size_t i = 0; i < s.size(); ++i) s.grip[i] = s.t[i] < 1.0 ? 1 : 0;
    demo.signals = {{1, s}};
    demo.spans = {{1, TrackSpan{0.0, 2.0}}};
    demo.events = {{1, {{EventType::kCluster, 0.8, 1.3}, {EventType::kGripOpen, 1.0, 1.0}}}};
    const Decomposition d = decompose(task, demo);
    EXPECT_TRUE(d.accepted) << d.reason;
    return d.primitives.empty() ? -1.0 : d.primitives[0].t1;
  };
  EXPECT_DOUBLE_EQ(endWith(0.0), 1.0);
  EXPECT_DOUBLE_EQ(endWith(0.5), 1.3);  // the hand rests while it opens, then moves on
  EXPECT_DOUBLE_EQ(endWith(0.2), 1.0);  // the departure comes too late
}

// min_hold_s: a grip end counts only where the gripper keeps its new state that long (a failed grasp
// reopens at once); waits_for: the end moves to the other track's event that follows within the limit.
TEST(SkillJigsawsLanguage, AGraspThatReopensAtOnceIsNoEndAndAnEndWaitsForTheOtherHand) {
  auto closeEnd = [](double hold_s) {
    nlohmann::json doc = nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t", "tracks": [
        {"track": 1, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "grip_close", "grip": "any"}]}]})");
    doc["tracks"][0]["tasklets"][0]["min_hold_s"] = hold_s;
    const Task task = parseTask(doc, "inline");
    Prepared demo;
    Signal s = gridSignal(1, 3.0);
    for (std::size_t i = 0; i < s.size(); ++i) s.grip[i] = (s.t[i] >= 0.5 && s.t[i] < 0.9) || s.t[i] >= 1.2 ? 1 : 0;
    demo.signals = {{1, s}};
    demo.spans = {{1, TrackSpan{0.0, 3.0}}};
    demo.events = {{1, gripChanges(s)}};
    const Decomposition d = decompose(task, demo);
    EXPECT_TRUE(d.accepted) << d.reason;
    return d.primitives.empty() ? -1.0 : d.primitives[0].t1;
  };
  EXPECT_NEAR(closeEnd(0.0), 0.5, 1e-9);  // the first close: the cheapest end
  EXPECT_NEAR(closeEnd(0.3), 0.5, 1e-9);  // held 0.4 s
  EXPECT_NEAR(closeEnd(1.0), 1.2, 1e-9);  // reopened after 0.4 s: a failed try; 1.2 s is held to the end

  auto waited = [](double other_close_s, double until_s) {
    nlohmann::json doc = nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t", "tracks": [
        {"track": 1, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "departure",
          "waits_for": {"track": 2, "event": "grip_close", "within_s": 1.0}}]},
        {"track": 2, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "grip_close", "grip": "any"}]}]})");
    doc["tracks"][0]["tasklets"][0]["until_departure_s"] = until_s;
    const Task task = parseTask(doc, "inline");
    Prepared demo;
    Signal right = gridSignal(1, 4.0), left = gridSignal(2, 4.0);
    for (std::size_t i = 0; i < left.size(); ++i) left.grip[i] = left.t[i] >= other_close_s ? 1 : 0;
    demo.signals = {{1, right}, {2, left}};
    demo.spans = {{1, TrackSpan{0.0, 4.0}}, {2, TrackSpan{0.0, 4.0}}};
    demo.events = {
        {1, {{EventType::kCluster, 0.5, 1.0}, {EventType::kDeparture, 1.0, 1.0}, {EventType::kCluster, 1.4, 1.8}}},
        {2, gripChanges(left)}};
    const Decomposition d = decompose(task, demo);
    EXPECT_TRUE(d.accepted) << d.reason;
    for (const PrimitiveSpan& p : d.primitives)
      if (p.id == TaskletRef{1, 1}) return p.t1;
    return -1.0;
  };
  EXPECT_NEAR(waited(1.6, 0.0), 1.6, 1e-9);  // the left closes 0.6 s after the right's departure
  EXPECT_NEAR(waited(1.6, 0.5), 1.8, 1e-9);  // ... while the right rests: it ends when the right moves on
  EXPECT_NEAR(waited(2.5, 0.5), 1.0, 1e-9);  // 1.5 s after: not waited for
  EXPECT_NEAR(waited(0.8, 0.5), 1.0, 1e-9);  // before the departure: nothing to wait for

  auto refusal = [](const std::string& extra) {
    const std::string text = R"({"schema": "aramis.task/1", "name": "t", "tracks": [
        {"track": 1, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "departure", )" +
                             extra + R"(}]},
        {"track": 2, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "grip_close"}]}]})";
    try {
      parseTask(nlohmann::json::parse(text), "inline");
    } catch (const model::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(R"("min_hold_s": 1.0)").find("only a grip_open or grip_close end is held"), std::string::npos);
  EXPECT_NE(refusal(R"("waits_for": {"track": 1, "event": "grip_close"})").find("another learned track"),
            std::string::npos);
  EXPECT_NE(refusal(R"("waits_for": {"track": 3, "event": "grip_close"})").find("another learned track"),
            std::string::npos);
  EXPECT_NE(refusal(R"("waits_for": {"track": 2, "event": "grip_close", "within": 1})").find("unknown key 'within'"),
            std::string::npos);
  EXPECT_NE(refusal(R"("waits_for": {"track": 2, "event": "turning_point"})").find("expected grip_open"),
            std::string::npos);
  EXPECT_NE(refusal(R"("waits_for": {"track": 2, "event": "grip_close", "within_s": -1})").find("within_s"),
            std::string::npos);
  EXPECT_EQ(refusal(R"("waits_for": {"track": 2, "event": "grip_close"})"), "accepted");
}

// Two tracks: track 1, open, moves along y from 2.5 s to 5 s; track 2 (initial grip `closed`) rests 0.5 s, then moves
// along x at 20 mm/s, its gripper closed from `closes_at` on (from the start where negative), and
// opens at 4 s.
io::Recording leadInRecording(double closes_at) {
  io::Recording rec;
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.01 * k;
    io::TrajectorySample still, moving;
    still.t = moving.t = t;
    still.position = Eigen::Vector3d(0, 20.0 * std::clamp(t - 2.5, 0.0, 2.5), 50);
    moving.position = Eigen::Vector3d(20.0 * std::clamp(t - 0.5, 0.0, 5.0), 0, 0);
    moving.grip = (t >= closes_at && t < 4.0) ? 1.0 : 0.0;
    rec.tracks[1].push_back(still);
    rec.tracks[2].push_back(moving);
  }
  return rec;
}

Task leadInTask(bool with_lead_in) {
  nlohmann::json doc = nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t", "tracks": [
      {"track": 1, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "recording_end"}]},
      {"track": 2, "initial": {"grip": 1}, "tasklets": [{"type": "linear", "end": "grip_open"}]}]})");
  if (with_lead_in) doc["tracks"][1]["initial"]["lead_in"] = {{"label", "take_suture"}, {"min_duration_s", 0.3}};
  return parseTask(doc, "inline");
}

// The primitive TRACK.0 of a decomposition, if any.
const PrimitiveSpan* leadInOf(const Decomposition& d, int track) {
  for (const PrimitiveSpan& p : d.primitives)
    if (p.id == TaskletRef{track, 0}) return &p;
  return nullptr;
}

TEST(SkillJigsawsLanguage, ALeadInIsLearntOnlyWhereTheDemonstrationStartsOutsideTheInitialCondition) {
  const Task task = leadInTask(true);
  ASSERT_TRUE(task.trackAt(2).lead_in.has_value());
  EXPECT_EQ(task.trackAt(2).lead_in->label, "take_suture");
  EXPECT_EQ(task.trackAt(2).lead_in->end, EventType::kGripClose);
  for (const double closes_at : {1.5, 2.25}) {
    const PrepareResult prepared = prepare(task, leadInRecording(closes_at));
    ASSERT_TRUE(prepared.reason.empty()) << prepared.reason;
    const Decomposition d = decompose(task, prepared.prepared);
    ASSERT_TRUE(d.accepted) << d.reason;
    const PrimitiveSpan* lead = leadInOf(d, 2);
    ASSERT_NE(lead, nullptr) << "closes at " << closes_at;
    EXPECT_NEAR(lead->t1, closes_at, 0.011);  // where the initial condition first holds
    EXPECT_NEAR(lead->t0, 0.5, 0.05);         // the departure out of the first rest
    const Decomposition greedy = decomposeGreedy(task, prepared.prepared);
    const PrimitiveSpan* greedy_lead = leadInOf(greedy, 2);
    ASSERT_NE(greedy_lead, nullptr) << greedy.reason;
    EXPECT_EQ(greedy_lead->t1, lead->t1);
    // The tasklets proper start where the condition holds, as without a lead-in.
    for (const PrimitiveSpan& p : d.primitives) {
      if (p.id.index > 0) {
        EXPECT_GE(p.t0, closes_at - 1e-9) << p.id.str();
      }
    }
  }
  // Closed from the first sample: the condition holds at the start, no lead-in.
  EXPECT_EQ(leadInOf(decompose(task, prepare(task, leadInRecording(-1.0)).prepared), 2), nullptr);
  // A reach shorter than the minimum duration (0.3 s after the departure at 0.5 s) is no lead-in.
  EXPECT_EQ(leadInOf(decompose(task, prepare(task, leadInRecording(0.7)).prepared), 2), nullptr);
  // Without `lead_in` the time before the condition is cut, as always.
  const Task plain = leadInTask(false);
  EXPECT_EQ(leadInOf(decompose(plain, prepare(plain, leadInRecording(1.5)).prepared), 2), nullptr);
}

TEST(SkillJigsawsLanguage, ALeadInWithUnknownKeysOrBadValuesIsRefusedNamingTheKey) {
  auto refusal = [](const std::string& initial) {
    const std::string text = R"({"schema": "aramis.task/1", "name": "t", "tracks": [{"track": 1, "initial": )" +
                             initial + R"(, "tasklets": [{"type": "linear", "end": "grip_open"}]}]})";
    try {
      parseTask(nlohmann::json::parse(text), "inline");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(refusal(R"({"grip": 1, "lead_in": {"lable": "x"}})").find("unknown key 'lable'"), std::string::npos);
  EXPECT_NE(refusal(R"({"grip": 1, "lead_in": true})").find("lead_in"), std::string::npos);
  EXPECT_NE(refusal(R"({"grip": 1, "lead_in": {"min_duration_s": -1}})").find("min_duration_s"), std::string::npos);
  EXPECT_NE(refusal(R"({"grip": 1, "hold": 2})").find("unknown key 'hold'"), std::string::npos);
  EXPECT_EQ(refusal(R"({"grip": 1, "lead_in": {}})"), "accepted");
}

// thresholds.retry: each element the task's thresholds with some keys changed (checked like them); the learner
// tries them in order after a rejection and says which one accepted.
TEST(SkillTaskRetries, RetriesAreThresholdSetsCheckedLikeTheTasksAndTriedInOrder) {
  nlohmann::json doc = nlohmann::json::parse(R"({"schema": "aramis.task/1", "name": "t",
      "thresholds": {"cluster_radius_mm": 1.5, "retry": [{"cluster_radius_mm": 2.5}, {"cluster_min_s": 0.4}]},
      "tracks": [{"track": 1, "initial": {"grip": 0}, "tasklets": [{"type": "linear", "end": "recording_end"}]}]})");
  const Task task = parseTask(doc, "inline");
  ASSERT_EQ(task.retries.size(), 2U);
  EXPECT_EQ(task.retries[0].cluster_radius_mm, 2.5);
  EXPECT_EQ(task.retries[0].cluster_min_s, task.thresholds.cluster_min_s) << "the other keys are the task's";
  EXPECT_EQ(task.retries[1].cluster_radius_mm, 1.5);
  EXPECT_EQ(task.retries[1].cluster_min_s, 0.4);
  const auto refused = [&](const nlohmann::json& retry, const std::string& what) {
    nlohmann::json bad = doc;
    bad["thresholds"]["retry"] = retry;
    try {
      parseTask(bad, "inline");
      ADD_FAILURE() << "accepted " << retry.dump();
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused(nlohmann::json::object(), "thresholds.retry: expected an array");
  refused(nlohmann::json::array({{{"retry", nlohmann::json::array()}}}), "retries do not nest");
  refused(nlohmann::json::array({{{"cluster_radius", 2.0}}}), "unknown threshold 'cluster_radius'");
  refused(nlohmann::json::array({{{"cluster_radius_mm", -1.0}}}), "cluster_radius_mm");
  refused(nlohmann::json::array({17}), "expected an object");
}

}  // namespace
}  // namespace aramis::skill
