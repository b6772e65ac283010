// The default set-up (docs/kinematics.md "The default set-up") as shipped: it loads, and it reaches the
// required surgical workspace with full trocar + robot IK on every track.
#include "aramis/model/setup.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "aramis/kinematics/workspace_sampler.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;

TEST(DefaultSetup, HasTheFourPortsOfTheHardwareNotes) {
  const aramis::model::SetUp s = aramis::model::SetUp::loadNamed("default");
  ASSERT_EQ(s.tracks.size(), 4u);
  EXPECT_TRUE(s.track(1).port_mm.isApprox(Vector3(70, 1140, 60)));
  EXPECT_TRUE(s.track(2).port_mm.isApprox(Vector3(-70, 1140, 60)));
  EXPECT_TRUE(s.track(3).port_mm.isApprox(Vector3(0, 1150, -80)));
  EXPECT_TRUE(s.track(4).port_mm.isApprox(Vector3(0, 1160, 90)));
  EXPECT_TRUE(s.situs_center_mm.isApprox(Vector3(0, 1050, 0)));
  EXPECT_THROW((void)s.track(7), model::ConfigError);
}

class DefaultSetupReach : public ::testing::TestWithParam<int> {};

TEST_P(DefaultSetupReach, EveryRequiredTipPoseIsSolvedExactly) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const model::Track& track = setup.track(GetParam());
  const ArmKinematics arm = track.kinematics();
  // Tracks with a wristed instrument: jaw axis within 40 deg of the port line;
  // the camera (no wrist) looks along the port line.
  WorkspaceSampler sampler({setup.situs_center_mm, 60.0, deg2rad(40.0)}, track.port_mm,
                           aramis::test::testSeed() + static_cast<std::uint64_t>(GetParam()));
  ArmJoints current{track.home, {}};
  for (int i = 0; i < aramis::test::kPropertyCases; ++i) {
    const Transform tip = sampler.next(track.instrument.has_wrist);
    const ArmSolution s = arm.solve(tip, current);
    ASSERT_TRUE(s.ok) << "track " << track.id << " case " << i << ": " << s.message;
    const PoseError e = poseError(arm.tipPose(s.joints), tip);
    ASSERT_LT(e.position_mm, aramis::test::kPositionTolMm);
    ASSERT_LT(e.orientation_rad, track.instrument.has_wrist ? aramis::test::kAngleTolRad : 1e-7);
    ASSERT_TRUE(track.robot.chain.withinLimits(s.joints.robot));
  }
}

INSTANTIATE_TEST_SUITE_P(Tracks, DefaultSetupReach, ::testing::Values(1, 2, 3, 4));

TEST(SetupFiles, MalformedFilesNameFileAndKey) {
  const auto dir = std::filesystem::temp_directory_path() / "aramis_setup_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return dir / name;
  };
  const auto expectError = [](const std::filesystem::path& f, const std::string& needle) {
    try {
      (void)aramis::model::SetUp::load(f);
      ADD_FAILURE() << "no error for " << f;
    } catch (const model::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << e.what();
    }
  };
  expectError(write("syntax.json", "{\"schema\": "), "syntax");
  expectError(write("schema.json", R"({"schema": "other/1", "name": "x", "tracks": []})"), "schema");
  expectError(write("port.json", R"({"schema": "aramis.setup/1", "name": "x", "tracks": [
      {"id": 1, "name": "r", "port": [1, 2], "robot": "melfa6sl", "instrument": "endowrist",
       "mount": {"position": [0, 2000, 0]}}]})"),
              "tracks[0].port");
  expectError(write("robot.json", R"({"schema": "aramis.setup/1", "name": "x", "tracks": [
      {"id": 1, "name": "r", "port": [1, 2, 3], "robot": "puma", "instrument": "endowrist",
       "mount": {"position": [0, 2000, 0]}}]})"),
              "unknown robots 'puma'");
  expectError(write("home.json", R"({"schema": "aramis.setup/1", "name": "x", "tracks": [
      {"id": 1, "name": "r", "port": [1, 2, 3], "robot": "melfa6sl", "instrument": "endowrist",
       "mount": {"position": [0, 2000, 0]}, "home": [0, 0, 0, 0, 170, 0]}]})"),
              "joint 5");
  std::filesystem::remove_all(dir);
}
