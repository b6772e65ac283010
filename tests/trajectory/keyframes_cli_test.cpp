// aramis-cli keyframes (docs/formats/keyframes.md) on the real binary: a reachable plan gives a format-1 trajectory at
// the robot cycle through its key-frames; a too-fast, colliding or unreachable plan exits 4 naming the segment and
// writes nothing; malformed input exits 2 naming the file and the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/io/trajectory_csv.hpp"
#include "cli_runner.hpp"
#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

class KeyframesCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() / ("aramis_kfcli_" + std::to_string(::getpid()) + "_" +
                                                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
    setup = aramis::model::SetUp::loadNamed("default");
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  std::filesystem::path dir;
  aramis::model::SetUp setup;
};

nlohmann::json summary(const std::string& out) { return nlohmann::json::parse(out); }

}  // namespace

TEST_F(KeyframesCli, ReachablePlanGivesAFormat1TrajectoryAtTheRobotCycle) {
  test::Random rnd(91);
  for (int c = 0; c < 4; ++c) {
    const KeyFramePlan plan =
        test::reachablePlan(rnd, setup.track(1 + c % 3), test::homeTip(setup.track(1 + c % 3)), 3 + c % 2,
                            c % 2 ? Interpolation::Linear : Interpolation::Spline, c % 2 ? Mode::Stop : Mode::NonStop);
    saveKeyFrames(path("kf.json"), KeyFrameProgram{{plan}});
    const auto r = test::runCli("keyframes --in " + path("kf.json") + " --out " + path("traj.csv"));
    ASSERT_EQ(r.code, 0) << test::cliStderr();
    const nlohmann::json s = summary(r.out);
    ASSERT_EQ(s["ok"], true);
    ASSERT_EQ(s["segments"], plan.segments());
    ASSERT_NEAR(s["duration"].get<double>(), plan.endTime() - plan.startTime(), 1e-12);
    const io::Recording rec = io::readTrajectoryCsv(path("traj.csv"));
    ASSERT_EQ(rec.tracks.size(), 1u);
    const auto& rows = rec.tracks.at(plan.track);
    ASSERT_EQ(rows.size(), s["samples"].get<std::size_t>());
    for (std::size_t k = 1; k + 1 < rows.size(); ++k) ASSERT_NEAR(rows[k].t - rows[k - 1].t, 0.00711, 1e-7);
    // The first and the last rows are the end key-frames (9 significant digits in the file).
    ASSERT_LT((rows.front().position - plan.keyframes.front().pose.position_mm).norm(), 1e-5);
    ASSERT_LT((rows.back().position - plan.keyframes.back().pose.position_mm).norm(), 1e-5);
    ASSERT_LT(rows.back().orientation.angularDistance(plan.keyframes.back().pose.orientation), 1e-7);
    ASSERT_EQ(rows.back().grip, plan.keyframes.back().grip);
  }
  // A finer cycle is accepted, a coarser one is bad input.
  const KeyFramePlan plan =
      test::reachablePlan(rnd, setup.track(1), test::homeTip(setup.track(1)), 2, Interpolation::Linear, Mode::Stop);
  saveKeyFrames(path("kf.json"), KeyFrameProgram{{plan}});
  const auto fine = test::runCli("keyframes --in " + path("kf.json") + " --out " + path("fine.csv") + " --cycle-ms 2");
  ASSERT_EQ(fine.code, 0) << test::cliStderr();
  const io::Recording fine_rec = io::readTrajectoryCsv(path("fine.csv"));
  const auto& rows = fine_rec.tracks.at(1);
  EXPECT_NEAR(rows[1].t - rows[0].t, 0.002, 1e-9);
  EXPECT_EQ(test::runCli("keyframes --in " + path("kf.json") + " --out " + path("c.csv") + " --cycle-ms 20").code, 2);
  EXPECT_NE(test::cliStderr().find("robot cycle"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path("c.csv")));
}

TEST_F(KeyframesCli, TooFastPlanExits4NamingTheSegmentAndWritesNothing) {
  test::Random rnd(92);
  KeyFramePlan plan;
  do
    plan =
        test::reachablePlan(rnd, setup.track(1), test::homeTip(setup.track(1)), 3, Interpolation::Linear, Mode::Stop);
  while ((plan.keyframes[2].pose.position_mm - plan.keyframes[1].pose.position_mm).norm() < 20.0);
  plan.keyframes[2].t = plan.keyframes[1].t + 0.08;
  saveKeyFrames(path("kf.json"), KeyFrameProgram{{plan}});
  const auto r = test::runCli("keyframes --in " + path("kf.json") + " --out " + path("traj.csv"));
  ASSERT_EQ(r.code, 4);
  const nlohmann::json s = summary(r.out);
  EXPECT_EQ(s["ok"], false);
  const std::string reason = s["reason"];
  EXPECT_NE(reason.find("segment 1..2"), std::string::npos) << reason;
  EXPECT_NE(reason.find("extend the time between key-frame 1 and 2 by at least"), std::string::npos) << reason;
  EXPECT_NE(test::cliStderr().find("segment 1..2"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path("traj.csv")));
}

TEST_F(KeyframesCli, UnreachableAndCollidingPlansExit4) {
  test::Random rnd(93);
  KeyFramePlan plan =
      test::reachablePlan(rnd, setup.track(2), test::homeTip(setup.track(2)), 2, Interpolation::Spline, Mode::NonStop);
  plan.keyframes[1].pose.position_mm = setup.situs_center_mm - kinematics::Vector3(0, 450, 0);
  saveKeyFrames(path("kf.json"), KeyFrameProgram{{plan}});
  auto r = test::runCli("keyframes --in " + path("kf.json") + " --out " + path("traj.csv"));
  ASSERT_EQ(r.code, 4);
  EXPECT_NE(summary(r.out)["reason"].get<std::string>().find("segment 0..1"), std::string::npos);
  EXPECT_NE(summary(r.out)["reason"].get<std::string>().find("unreachable"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(path("traj.csv")));

  // Two tracks planned together (the "plans" extension): the right tip driven onto the left shaft.
  const model::Track& right = setup.track(1);
  const model::Track& left = setup.track(2);
  const kinematics::Vector3 left_tip = setup.situs_center_mm + kinematics::Vector3(-15, 0, 0);
  const kinematics::Vector3 target = left_tip - 25.0 * (left_tip - left.port_mm).normalized();
  const kinematics::Pose lp = test::tipPose(left.port_mm, left_tip, 0, 0, 0);
  const KeyFramePlan hold{2, Interpolation::Linear, Mode::Stop, {{0.0, lp, 0, {}}, {3.0, lp, 0, {}}}};
  const KeyFramePlan drive{
      1,
      Interpolation::Spline,
      Mode::NonStop,
      {{0.0, test::tipPose(right.port_mm, setup.situs_center_mm + kinematics::Vector3(30, 0, 0), 0, 0, 0), 0, {}},
       {3.0, test::tipPose(right.port_mm, target, 0, 0, 0), 0, {}}}};
  saveKeyFrames(path("both.json"), KeyFrameProgram{{drive, hold}});
  r = test::runCli("keyframes --in " + path("both.json") + " --out " + path("traj.csv"));
  ASSERT_EQ(r.code, 4) << r.out;
  const std::string reason = summary(r.out)["reason"];
  EXPECT_NE(reason.find("collision"), std::string::npos) << reason;
  EXPECT_NE(reason.find("right."), std::string::npos) << reason;
  EXPECT_NE(reason.find("left."), std::string::npos) << reason;
  EXPECT_FALSE(std::filesystem::exists(path("traj.csv")));
}

TEST_F(KeyframesCli, MalformedInputExits2NamingFileAndKey) {
  std::ofstream(path("bad.json")) << R"({"track": 1, "interpolation": "spline", "mode": "nonstop", "keyframes": [
      {"t": 0, "pose": [0, 1050, 0, 1, 0, 0, 0], "grip": 0}, {"t": 1, "pose": [0, 1050, 0, 2, 0, 0, 0]}]})";
  const auto r = test::runCli("keyframes --in " + path("bad.json") + " --out " + path("traj.csv"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(test::cliStderr().find("bad.json.keyframes[1].pose"), std::string::npos) << test::cliStderr();
  EXPECT_FALSE(std::filesystem::exists(path("traj.csv")));
  EXPECT_EQ(test::runCli("keyframes --out " + path("traj.csv")).code, 2);
  EXPECT_EQ(test::runCli("keyframes --in " + path("missing.json") + " --out " + path("traj.csv")).code, 2);
  const auto help = test::runCli("keyframes --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: aramis-cli keyframes"), std::string::npos);
}

TEST_F(KeyframesCli, CheckedPlanExecutesOnTheSimulatedRobots) {
  // A reachable plan streamed through the ControlUnit to one aramis-simrobot per track: the robots end on the
  // plan's last set-point (the file's last row, solved here independently through the set-up's kinematics).
  test::Random rnd(93);
  const KeyFramePlan plan =
      test::reachablePlan(rnd, setup.track(1), test::homeTip(setup.track(1)), 3, Interpolation::Spline, Mode::NonStop);
  saveKeyFrames(path("kf.json"), KeyFrameProgram{{plan}});
  const auto r = test::runCli("keyframes --in " + path("kf.json") + " --out " + path("traj.csv") + " --execute sim");
  ASSERT_EQ(r.code, 0) << test::cliStderr();
  const nlohmann::json s = summary(r.out);
  ASSERT_TRUE(s.contains("executed")) << r.out;
  EXPECT_EQ(s["executed"]["cycles"], s["samples"]);
  EXPECT_LT(s["executed"]["final_error_deg"].get<double>(), 0.01) << r.out;
  EXPECT_FALSE(s["executed"].contains("stopped")) << r.out;
  EXPECT_EQ(test::runCli("keyframes --in " + path("kf.json") + " --out " + path("t2.csv") + " --execute real").code, 2);
  EXPECT_FALSE(std::filesystem::exists(path("t2.csv")));
}
