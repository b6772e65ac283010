// The two back ends of the virtual-obstacle map: the GLSL pass on OSMesa (llvmpipe) and the CPU reference
// produce the same samples, bit for bit, on random reachable scenes (docs/cli.md "vobs"; at least 20
// scenes). Runs without a display.
#include <gtest/gtest.h>

#include <cstdio>

#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "vobs_scenes.hpp"

namespace aramis::fluid {
namespace {

// 24 scenes in four kinds: no scene obstacle, one, five (many obstacle cells), and a 60 mm grid that reaches
// out of the arm's workspace and into the other arms (many unreachable and colliding samples).
TEST(VobsBackends, OsmesaEqualsCpuBitForBitOnRandomScenes) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  osmesa::OsmesaVobs gpu;
  test::Random rnd(21);
  int scenes = 0, with_obstacles = 0, crowded = 0, free_maps = 0;
  long total = 0;
  for (int attempt = 0; attempt < 600 && scenes < 24; ++attempt) {
    const int kind = scenes % 4;
    auto c = test::randomVobsCase(rnd, setup, 50, 40.0, kind == 1 ? 1 : kind == 2 ? 5 : 0, kind == 3 ? 60.0 : 20.0);
    if (!c) continue;
    const VirtualObstacleProblem problem(c->scene, 1 + scenes % 3, c->plane, 5);
    const SampleMap cpu = computeSamplesCpu(problem, 2);
    const SampleMap gl = gpu.compute(problem);
    ASSERT_EQ(cpu.size(), gl.size());
    int differ = 0;
    for (std::size_t k = 0; k < cpu.size(); ++k) differ += cpu[k] != gl[k];
    ASSERT_EQ(differ, 0) << "scene " << scenes << " (attempt " << attempt << "): " << differ << " samples differ";
    EXPECT_TRUE(obstacleCells(cpu, 50, 5) == obstacleCells(gl, 50, 5));
    long ones = 0;
    for (std::uint8_t v : cpu) {
      EXPECT_LE(v, 1);
      ones += v;
    }
    total += ones;
    crowded += ones * 5 > static_cast<long>(cpu.size());  // more than a fifth of the samples are obstacles
    free_maps += ones * 5 < static_cast<long>(cpu.size());
    with_obstacles += !c->scene.obstacles.empty();
    ++scenes;
  }
  std::printf("[ info ] %d scenes, %d with scene obstacles, %d with > 20 %% obstacle samples, %ld obstacle samples\n",
              scenes, with_obstacles, crowded, total);
  EXPECT_GE(scenes, 20);
  EXPECT_GE(with_obstacles, 10);
  EXPECT_GE(crowded, 3);    // maps with many obstacle cells
  EXPECT_GE(free_maps, 3);  // and mostly free ones
  EXPECT_GT(total, 0);
}

// Parts with more than 32 listed pairs (14 small scene boxes around the grid, every selected pair listed):
// the kernel's split part records, bit for bit in both back ends.
TEST(VobsBackends, OsmesaEqualsCpuWithSplitPartRecords) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  osmesa::OsmesaVobs gpu;
  test::Random rnd(22);
  int scenes = 0;
  long ones = 0;
  for (int attempt = 0; attempt < 200 && scenes < 3; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 50, 40.0, 0, 20.0);
    if (!c) continue;
    test::addSceneBoxes(rnd, *c, 14, 40.0);
    const VirtualObstacleProblem problem(c->scene, 1 + scenes % 3, c->plane, 5, VobsPairs::AllSelected);
    const SampleMap cpu = computeSamplesCpu(problem, 2);
    ASSERT_EQ(cpu, gpu.compute(problem)) << "scene " << scenes << " (attempt " << attempt << ")";
    for (std::uint8_t v : cpu) ones += v;
    ++scenes;
  }
  EXPECT_EQ(scenes, 3);
  EXPECT_GT(ones, 0);
}

}  // namespace
}  // namespace aramis::fluid
