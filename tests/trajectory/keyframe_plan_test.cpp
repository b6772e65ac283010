// Key-frame plan files (docs/formats/keyframes.md, with the "plans" extension): random plans survive a save/load round
// trip, malformed files are refused naming the file and the key, and inserting a stored part shifts times as
// documented.
#include "aramis/trajectory/keyframe_plan.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

std::filesystem::path tempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("aramis_kf_" + std::to_string(::getpid()) + "_" + name);
}

void expectSamePlan(const KeyFramePlan& a, const KeyFramePlan& b) {
  ASSERT_EQ(a.track, b.track);
  ASSERT_EQ(a.interpolation, b.interpolation);
  ASSERT_EQ(a.mode, b.mode);
  ASSERT_EQ(a.keyframes.size(), b.keyframes.size());
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const KeyFrame& x = a.keyframes[k];
    const KeyFrame& y = b.keyframes[k];
    ASSERT_EQ(x.t, y.t);
    ASSERT_EQ(x.pose.position_mm, y.pose.position_mm);
    ASSERT_LT((x.pose.orientation.coeffs() - y.pose.orientation.coeffs()).norm(), 1e-15);
    ASSERT_EQ(x.grip, y.grip);
    ASSERT_EQ(x.tcb.tension, y.tcb.tension);
    ASSERT_EQ(x.tcb.continuity, y.tcb.continuity);
    ASSERT_EQ(x.tcb.bias, y.tcb.bias);
  }
}

const char* kGood =
    R"({"track": 2, "interpolation": "linear", "mode": "stop", "keyframes": [
      {"t": 0.0, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0},
      {"t": 1.5, "pose": [10, 1050, 0, 0, 1, 0, 0], "grip": 1}]})";

// The message of the ConfigError a file with this text raises.
std::string loadError(const std::string& text) {
  const auto file = tempFile("bad.json");
  std::ofstream(file) << text;
  try {
    loadKeyFrames(file);
  } catch (const model::ConfigError& e) {
    std::filesystem::remove(file);
    return e.what();
  }
  std::filesystem::remove(file);
  return "no error";
}

}  // namespace

TEST(KeyFramePlanFile, RandomPlansSurviveASaveLoadRoundTrip) {
  test::Random rnd(61);
  const auto file = tempFile("round.json");
  for (int c = 0; c < 300; ++c) {
    KeyFrameProgram program;
    const int plans = 1 + c % 4;
    for (int p = 0; p < plans; ++p) {
      KeyFramePlan plan = test::freePlan(rnd, 2 + c % 7, c % 2 ? Interpolation::Linear : Interpolation::Spline,
                                         c % 3 ? Mode::NonStop : Mode::Stop);
      plan.track = p + 1;
      if (c % 5 == 0) plan.keyframes[1].tcb = {rnd.uniform(-1, 1), rnd.uniform(-1, 1), rnd.uniform(-1, 1)};
      program.plans.push_back(plan);
    }
    saveKeyFrames(file, program);
    const KeyFrameProgram back = loadKeyFrames(file);
    ASSERT_EQ(back.plans.size(), program.plans.size());
    for (std::size_t p = 0; p < back.plans.size(); ++p) expectSamePlan(program.plans[p], back.plans[p]);
    // A single plan is written as the plain format-5 object, several under "plans".
    std::ifstream in(file);
    const nlohmann::json j = nlohmann::json::parse(in);
    ASSERT_EQ(j.contains("plans"), plans > 1);
    if (plans == 1) {
      ASSERT_TRUE(j.contains("track") && j.contains("interpolation") && j.contains("mode") && j.contains("keyframes"));
      ASSERT_EQ(j["keyframes"][0]["pose"].size(), 7u);
    }
  }
  std::filesystem::remove(file);
}

TEST(KeyFramePlanFile, ReadsTheFormat5Example) {
  const auto file = tempFile("good.json");
  std::ofstream(file) << kGood;
  const KeyFrameProgram p = loadKeyFrames(file);
  std::filesystem::remove(file);
  ASSERT_EQ(p.plans.size(), 1u);
  EXPECT_EQ(p.plans[0].track, 2);
  EXPECT_EQ(p.plans[0].interpolation, Interpolation::Linear);
  EXPECT_EQ(p.plans[0].mode, Mode::Stop);
  ASSERT_EQ(p.plans[0].keyframes.size(), 2u);
  EXPECT_EQ(p.plans[0].keyframes[1].t, 1.5);
  EXPECT_EQ(p.plans[0].keyframes[1].pose.position_mm, kinematics::Vector3(10, 1050, 0));
  EXPECT_EQ(p.plans[0].keyframes[1].pose.orientation.x(), 1.0);
  EXPECT_EQ(p.plans[0].keyframes[1].grip, 1.0);
}

TEST(KeyFramePlanFile, MalformedFilesNameTheFileAndTheKey) {
  struct Case {
    std::string text, expect;
  };
  const std::string kf0 = R"({"t": 0, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0})";
  const std::string kf1 = R"({"t": 1, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0})";
  const auto plan = [&](const std::string& head, const std::string& kfs) {
    return "{" + head + R"(, "keyframes": [)" + kfs + "]}";
  };
  const std::string head = R"("track": 1, "interpolation": "spline", "mode": "nonstop")";
  const std::vector<Case> cases = {
      {"{\"track\": 1,", "JSON syntax error"},
      {plan(R"("interpolation": "spline", "mode": "nonstop")", kf0 + "," + kf1), "missing key 'track'"},
      {plan(R"("track": 5, "interpolation": "spline", "mode": "nonstop")", kf0 + "," + kf1), ".track"},
      {plan(R"("track": 1, "interpolation": "cubic", "mode": "nonstop")", kf0 + "," + kf1), ".interpolation"},
      {plan(R"("track": 1, "interpolation": "spline", "mode": "sometimes")", kf0 + "," + kf1), ".mode"},
      {plan(head, kf0), "at least two key-frames"},
      {plan(head, kf0 + "," + kf0), ".keyframes[1].t"},
      {plan(head, kf0 + R"(,{"t": 1, "pose": [0, 1050, 0, 1, 0, 0], "grip": 0})"), ".keyframes[1].pose"},
      {plan(head, kf0 + R"(,{"t": 1, "pose": [0, 1050, 0, 1, 0.1, 0, 0], "grip": 0})"), ".keyframes[1].pose"},
      {plan(head, kf0 + R"(,{"t": 1, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 2})"), ".keyframes[1].grip"},
      {plan(head, kf0 + R"(,{"t": "x", "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0})"), ".keyframes[1].t"},
      {plan(head, kf0 + R"(,{"t": 1, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0, "speed": 3})"),
       ".keyframes[1]: unknown key 'speed'"},
      {plan(head, kf0 + R"(,{"t": 1, "pose": [0, 1050, 0, 1, 0, 0, 0], "tcb": [0, 2, 0]})"), ".keyframes[1].tcb"},
      {R"({"plans": []})", ".plans"},
      {R"({"plans": [)" + plan(head, kf0 + "," + kf1) + "," + plan(head, kf0 + "," + kf1) + "]}",
       ".plans[1].track: track 1 already planned"},
  };
  for (const Case& c : cases) {
    const std::string msg = loadError(c.text);
    EXPECT_NE(msg.find("aramis_kf_"), std::string::npos) << c.text << "\n -> " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.text << "\n -> " << msg;
  }
  try {
    loadKeyFrames(tempFile("missing.json"));
    FAIL() << "no error";
  } catch (const model::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
  }
}

TEST(KeyFramePlanFile, InsertingAStoredPartShiftsItAndTheLaterKeyFrames) {
  test::Random rnd(62);
  for (int c = 0; c < 500; ++c) {
    const KeyFramePlan into = test::freePlan(rnd, 2 + c % 6, Interpolation::Spline, Mode::NonStop);
    const KeyFramePlan part = test::freePlan(rnd, 2 + c % 5, Interpolation::Linear, Mode::Stop);
    // A sub-range of the part's key-frames and a place between two key-frames of `into`.
    const std::size_t first =
        static_cast<std::size_t>(rnd.uniform(0.0, static_cast<double>(part.keyframes.size()) - 1e-9));
    const std::size_t last =
        first + static_cast<std::size_t>(rnd.uniform(0.0, static_cast<double>(part.keyframes.size() - first) - 1e-9));
    const double from = part.keyframes[first].t, to = part.keyframes[last].t;
    const std::size_t after =
        static_cast<std::size_t>(rnd.uniform(0.0, static_cast<double>(into.keyframes.size()) - 1e-9));
    const double room = after + 1 < into.keyframes.size() ? into.keyframes[after + 1].t - into.keyframes[after].t : 1.0;
    const double at = into.keyframes[after].t + rnd.uniform(0.05, 0.95) * room;
    const double gap = rnd.uniform(0.1, 1.0);
    const KeyFramePlan out = insertPart(into, part, from, to, at, gap);
    ASSERT_EQ(out.track, into.track);
    ASSERT_EQ(out.interpolation, into.interpolation);
    ASSERT_EQ(out.keyframes.size(), into.keyframes.size() + (last - first + 1));
    std::size_t k = 0;
    for (; k <= after; ++k) ASSERT_EQ(out.keyframes[k].t, into.keyframes[k].t);
    for (std::size_t p = first; p <= last; ++p, ++k) {
      ASSERT_NEAR(out.keyframes[k].t, at + (part.keyframes[p].t - from), 1e-12);
      ASSERT_EQ(out.keyframes[k].pose.position_mm, part.keyframes[p].pose.position_mm);
    }
    for (std::size_t i = after + 1; i < into.keyframes.size(); ++i, ++k)
      ASSERT_NEAR(out.keyframes[k].t, into.keyframes[i].t + (to - from) + gap, 1e-12);
    ASSERT_NO_THROW(out.validate());
  }
  test::Random rnd2(63);
  const KeyFramePlan a = test::freePlan(rnd2, 3, Interpolation::Spline, Mode::Stop);
  EXPECT_THROW(insertPart(a, a, a.endTime() + 1, a.endTime() + 2, 0.0, 0.1), model::ConfigError);  // empty part
  // No gap where a key-frame of `into` sits at the insertion time: two key-frames at one time.
  EXPECT_THROW(insertPart(a, a, a.startTime(), a.endTime(), a.keyframes[1].t, 0.0), model::ConfigError);
  EXPECT_THROW(insertPart(a, a, a.startTime(), a.endTime(), a.keyframes[1].t, -1.0), model::ConfigError);
}
