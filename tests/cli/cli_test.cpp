// aramis-cli contracts (docs/cli.md "Exit codes (every command)", "ik") exercised on the real binary.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "aramis/io/csv.hpp"
#include "aramis/model/robot_description.hpp"
#include "cli_runner.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;

namespace {

using aramis::test::CliRun;
CliRun run(const std::string& args) { return aramis::test::runCli(args); }
std::string stderrText() { return aramis::test::cliStderr(); }

class CliDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = std::filesystem::temp_directory_path() /
          ("aramis_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  std::string path(const std::string& name) const { return (dir / name).string(); }
  void write(const std::string& name, const std::string& text) const { std::ofstream(dir / name) << text; }
  std::filesystem::path dir;
};

}  // namespace

TEST(Cli, HelpEverywhereAndExitCodes) {
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  for (const char* c : {"ik", "reach"}) {
    const CliRun r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("usage: aramis-cli"), std::string::npos) << c;
  }
  EXPECT_EQ(run("ik --robot melfa6sl --bogus 1").code, 2);
  EXPECT_NE(stderrText().find("--bogus"), std::string::npos);
}

class CliIk : public CliDir, public ::testing::WithParamInterface<std::string> {};

TEST_P(CliIk, JointsReproduceEveryReachablePose) {
  const model::RobotDescription robot = model::RobotDescription::loadNamed(GetParam());
  aramis::test::Random rnd(40);
  std::ostringstream poses;
  poses << "# random in-limit postures\nx,y,z,qw,qx,qy,qz\n";
  std::vector<Transform> expected;
  for (int i = 0; i < 2000; ++i) {
    const Transform t = robot.chain.forward(rnd.jointsWithin(robot.chain));
    expected.push_back(t);
    const Pose p = Pose::fromTransform(t);
    char line[512];
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", p.position_mm.x(),
                  p.position_mm.y(), p.position_mm.z(), p.orientation.w(), p.orientation.x(), p.orientation.y(),
                  p.orientation.z());
    poses << line;
  }
  poses << "5000,0,0,1,0,0,0\n";  // unreachable
  write("poses.csv", poses.str());
  const CliRun r = run("ik --robot " + GetParam() + " --in " + path("poses.csv") + " --out " + path("joints.csv"));
  ASSERT_EQ(r.code, 0) << stderrText();
  EXPECT_NE(r.out.find("\"solved\":2000"), std::string::npos) << r.out;
  std::ifstream in(path("joints.csv"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ok,j1,j2,j3,j4,j5,j6");
  for (std::size_t i = 0; i <= expected.size(); ++i) {
    ASSERT_TRUE(std::getline(in, line));
    const auto cells = io::splitCsvLine(line);
    ASSERT_EQ(cells.size(), 7u) << line;
    if (i == expected.size()) {
      EXPECT_EQ(cells[0], "0");
      EXPECT_TRUE(cells[1].empty());
      break;
    }
    ASSERT_EQ(cells[0], "1") << "pose " << i;
    Joints q;
    for (int j = 0; j < 6; ++j) ASSERT_TRUE(io::parseFinite(cells[static_cast<std::size_t>(j) + 1], q[j]));
    ASSERT_TRUE(robot.chain.withinLimits(q, 1e-9));
    const PoseError e = poseError(robot.chain.forward(q), expected[i]);
    ASSERT_LT(e.position_mm, 1e-6) << "pose " << i;
    ASSERT_LT(e.orientation_rad, 1e-8) << "pose " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, CliIk, ::testing::Values("melfa6sl", "kr6"));

TEST_F(CliDir, MalformedPosesAreRefusedWithFileAndLineAndNothingIsWritten) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"x,y,z,qw,qx,qy\n1,2,3,1,0,0\n", "header"},
      {"x,y,z,qw,qx,qy,qz\n1,2,3,1,0,0\n", ":2: expected 7 columns"},
      {"x,y,z,qw,qx,qy,qz\n1,2,abc,1,0,0,0\n", "column 'z'"},
      {"x,y,z,qw,qx,qy,qz\n1,2,nan,1,0,0,0\n", "not a finite number"},
      {"x,y,z,qw,qx,qy,qz\n# fine\n1,2,3,1,0,0,0\n1,2,3,0.9,0,0,0\n", ":4: quaternion"},
  };
  for (const auto& [text, needle] : cases) {
    write("bad.csv", text);
    const CliRun r = run("ik --robot melfa6sl --in " + path("bad.csv") + " --out " + path("out.csv"));
    EXPECT_EQ(r.code, 2) << text;
    EXPECT_NE(stderrText().find(needle), std::string::npos) << stderrText();
    EXPECT_NE(stderrText().find("bad.csv"), std::string::npos) << stderrText();
    EXPECT_FALSE(std::filesystem::exists(path("out.csv")));
    EXPECT_FALSE(std::filesystem::exists(path("out.csv.tmp")));
  }
  EXPECT_EQ(run("ik --robot puma --in " + path("bad.csv") + " --out " + path("out.csv")).code, 2);
  EXPECT_NE(stderrText().find("puma"), std::string::npos);
}

TEST(Cli, DefaultSetupReachesTheRequiredWorkspace) {
  const CliRun r = run("reach --samples 500");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"complete\":true"), std::string::npos) << r.out;
  // A workspace far larger than required is not reachable: the check can fail.
  const CliRun big = run("reach --samples 500 --radius 400 --cone-deg 85");
  EXPECT_EQ(big.code, 4) << big.out;
}
