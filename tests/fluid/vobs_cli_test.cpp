// aramis-cli vobs against docs/cli.md "vobs": the PGM of the samples, the JSON summary, both back ends equal,
// exit 2 naming the problem for malformed input, nothing written then. Also the scene loader's errors.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "aramis/fluid/flag_grid.hpp"
#include "aramis/model/scene.hpp"
#include "cli_runner.hpp"

namespace aramis::test {
namespace {

// A hand-made scene whose sphere lies 6 mm along +x from track 1's tip (the grid below is centred there).
const std::string kScene = std::string(ARAMIS_TEST_DATA_DIR) + "/scenes/vobs_sphere_box.json";
const std::string kGrid = "\"12.1458 1040.1031 18.8516 0 1 0 1 0 0 20\"";

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("aramis_vobs_" + std::to_string(getpid()) + "_" + name)).string();
}

std::vector<unsigned char> readPgm(const std::string& file, int& w, int& h) {
  std::ifstream in(file, std::ios::binary);
  std::string magic;
  int maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(maxval, 255);
  std::vector<unsigned char> px(static_cast<std::size_t>(w * h));
  in.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
  EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(px.size()));
  return px;
}

TEST(VobsCli, MapAndSummaryPerFormatsAndBothBackendsEqual) {
  std::vector<unsigned char> maps[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = tempPath(k == 0 ? "cpu.pgm" : "gl.pgm");
    const CliRun r = runCli("vobs --scene " + kScene + " --track 1 --grid " + kGrid + " --out " + out +
                            " --cells 20 --sub 4 --backend " + (k == 0 ? "cpu" : "osmesa"));
    ASSERT_EQ(r.code, 0) << cliStderr();
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("cells"), nlohmann::json::array({20, 20}));
    EXPECT_EQ(j.at("subcells"), nlohmann::json::array({4, 4}));
    EXPECT_GE(j.at("ms").get<double>(), 0.0);
    int w = 0, h = 0;
    maps[k] = readPgm(out, w, h);
    ASSERT_EQ(w, 80);
    ASSERT_EQ(h, 80);
    // obstacle_cells recomputed from the samples: any sub-cell, then the neighbour rule
    fluid::FlagGrid g(20, 20);
    for (int b = 0; b < 80; ++b)
      for (int a = 0; a < 80; ++a) {
        const unsigned char v = maps[k][static_cast<std::size_t>(b * 80 + a)];
        ASSERT_TRUE(v == 0 || v == 255);
        if (v) g.setObstacle(a / 4, b / 4);
      }
    fluid::applyNeighbourRule(g);
    EXPECT_EQ(j.at("obstacle_cells").get<int>(), g.obstacleCount());
    std::filesystem::remove(out);
  }
  EXPECT_EQ(maps[0], maps[1]);
  // The scene's sphere (2 mm at 6 mm along +x = U from the centre) is in the map: its centre sample is set.
  const int a = static_cast<int>((6.0 + 10.0) / 20.0 * 80), b = 40;
  EXPECT_EQ(maps[0][static_cast<std::size_t>(b * 80 + a)], 255);
}

TEST(VobsCli, MalformedInputExitsTwoNamingWhatAndWritesNothing) {
  const std::string out = tempPath("bad.pgm");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"vobs --scene " + kScene + " --track 1 --grid \"1 2 3\" --out " + out, "--grid"},
      {"vobs --scene " + kScene + " --track 1 --grid \"0 0 0 0 1 0 0 2 0 20\" --out " + out, "parallel"},
      {"vobs --scene " + kScene + " --track 7 --grid " + kGrid + " --out " + out, "--track"},
      {"vobs --scene " + kScene + " --track 4 --grid " + kGrid + " --out " + out, "track 4"},
      {"vobs --scene " + kScene + " --track 1 --grid " + kGrid + " --out " + out + " --backend vulkan", "--backend"},
      {"vobs --scene " + kScene + " --track 1 --grid " + kGrid + " --out " + out + " --cells 0", "--cells"},
      {"vobs --scene /nonexistent.json --track 1 --grid " + kGrid + " --out " + out, "nonexistent"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = runCli(args);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(cliStderr().find(needle), std::string::npos) << args << "\n" << cliStderr();
    EXPECT_FALSE(std::filesystem::exists(out)) << args;
  }
}

TEST(SceneFile, LoadsTheFormatAndNamesFileAndKeyOnErrors) {
  const model::Scene s = model::Scene::load(kScene);
  ASSERT_EQ(s.tracks.size(), 3u);
  EXPECT_TRUE(s.track(1).grip_closed);
  EXPECT_FALSE(s.track(2).grip_closed);
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_TRUE(s.insideObstacle(s.obstacles[0].center_mm));
  EXPECT_TRUE(s.insideObstacle(s.obstacles[1].center_mm + kinematics::Vector3(1.4, -1.4, 1.4)));
  EXPECT_FALSE(s.insideObstacle(s.obstacles[1].center_mm + kinematics::Vector3(1.6, 0, 0)));
  EXPECT_EQ(s.setup.name, "default");

  const std::string file = tempPath("scene.json");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0], "grip": 1}}, "thread_end": [0,0,0]})", ".tracks.1.pose"},
      {R"({"tracks": {"1": {"pose": [0,0,0,2,0,0,0], "grip": 1}}, "thread_end": [0,0,0]})", "unit quaternion"},
      {R"({"tracks": {"9": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [0,0,0]})", "track key '9'"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 3}}, "thread_end": [0,0,0]})", ".tracks.1.grip"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}})", "thread_end"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [0,0,0], "obstacles": [{"type": "cone", "center": [0,0,0]}]})",
       ".obstacles[0].type"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [0,0,0], "obstacles": [{"type": "sphere", "center": [0,0,0], "radius": -1}]})",
       ".obstacles[0].radius"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [0,0,0], "ports": {"1": [0,0]}})",
       ".ports.1"},
      {R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [0,0,0], "robots": {"2": {"robot": "nosuchrobot"}}})",
       ".robots.2"},
  };
  for (const auto& [text, needle] : cases) {
    std::ofstream(file) << text;
    try {
      model::Scene::load(file);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const model::ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(file), std::string::npos) << what;
      EXPECT_NE(what.find(needle), std::string::npos) << what;
    }
  }
  std::ofstream(file) << R"({"tracks": {"1": {"pose": [0,0,0,1,0,0,0], "grip": 1}}, "thread_end": [1,2,3],
    "ports": {"1": [5, 1100, 6]}, "robots": {"1": {"mount": {"position": [500, 2100, 500], "quaternion": [0, 1, 0, 0]}}}})";
  const model::Scene moved = model::Scene::load(file);
  EXPECT_EQ(moved.setup.track(1).port_mm, kinematics::Vector3(5, 1100, 6));
  EXPECT_EQ(moved.setup.track(1).mounting.basis_T_mount.translation(), kinematics::Vector3(500, 2100, 500));
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace aramis::test
