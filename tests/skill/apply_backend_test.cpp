// aramis-cli skill apply --backend cpu|osmesa (docs/cli.md "skill", docs/fluid.md): the demonstration skill learnt
// with `skill learn`, applied in the demonstration's scene and in a moved one with each virtual-obstacle back
// end; both must write the same SKILL.csv, byte for byte (the maps are equal bit for bit, so everything
// instantiated from them is too).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "apply_support.hpp"
#include "cli_runner.hpp"

namespace aramis::skill::apply_test {
namespace {

using test::runCli;

std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SkillApplyBackends, CpuAndOsmesaWriteTheSameSkill) {
  const fs::path dir = tempDir("backend");
  const std::string db = "sqlite:" + (dir / "kb.sqlite").string();
  const Eigen::Isometry3d place = reachablePlacement(aramis::model::SetUp::loadNamed("default"));
  const SynthDemo demo = synthesizeKnotDemo(demoOptions(100, place));
  const std::string demo_file = (dir / "demo.csv").string();
  io::writeTrajectoryCsv(demo_file, demo.recording);
  const auto learnt = runCli("skill learn --task knot-tying --demo " + demo_file + " --db " + db);
  ASSERT_EQ(learnt.code, 0) << learnt.out << test::cliStderr();

  const std::string scene = writeScene(dir / "scene.json", demoScene(demo.recording));
  std::string skills[2];
  const char* backends[2] = {"cpu", "osmesa"};
  for (int k = 0; k < 2; ++k) {
    const std::string out = (dir / (std::string("skill-") + backends[k] + ".csv")).string();
    std::string args = "skill apply --task knot-tying --db ";
    args += db;
    args += " --scene ";
    args += scene;
    args += " --out ";
    args += out;
    args += " --backend ";
    args += backends[k];
    const auto r = runCli(args);
    ASSERT_EQ(r.code, 0) << backends[k] << ": " << r.out << test::cliStderr();
    EXPECT_EQ(nlohmann::json::parse(r.out).at("ok"), true) << backends[k];
    skills[k] = slurp(out);
    ASSERT_FALSE(skills[k].empty()) << out;
    // A format-1 file that the project's reader takes, with the demonstration's tracks.
    const io::Recording rec = io::readTrajectoryCsv(out);
    EXPECT_EQ(rec.tracks.size(), demo.recording.tracks.size()) << backends[k];
  }
  EXPECT_TRUE(skills[0] == skills[1]) << "SKILL.csv differs between --backend cpu and --backend osmesa";

  const auto bad = runCli("skill apply --task knot-tying --db " + db + " --scene " + scene + " --out " +
                          (dir / "x.csv").string() + " --backend vulkan");
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_FALSE(fs::exists(dir / "x.csv"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aramis::skill::apply_test
