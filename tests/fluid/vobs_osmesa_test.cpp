// The two back ends of the virtual-obstacle map: the GLSL pass on OSMesa (llvmpipe) and the CPU reference
// produce the same samples, bit for bit, on random reachable scenes (formats.md 3.5; issue 9 acceptance:
// at least 20 scenes). Runs without a display.
#include <gtest/gtest.h>

#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "vobs_scenes.hpp"

namespace aramis::fluid {
namespace {

TEST(VobsBackends, OsmesaEqualsCpuBitForBitOnRandomScenes) {
  const aramis::SetUp setup = aramis::SetUp::loadNamed("default");
  osmesa::OsmesaVobs gpu;
  test::Random rnd(21);
  int scenes = 0, with_obstacles = 0;
  long total = 0;
  for (int attempt = 0; attempt < 400 && scenes < 24; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 50, 40.0, attempt % 3 == 0);
    if (!c) continue;
    const VirtualObstacleProblem problem(c->scene, 1 + scenes % 3, c->plane, 5);
    const SampleMap cpu = computeSamplesCpu(problem, 2);
    const SampleMap gl = gpu.compute(problem);
    ASSERT_EQ(cpu.size(), gl.size());
    int differ = 0;
    for (std::size_t k = 0; k < cpu.size(); ++k) differ += cpu[k] != gl[k];
    ASSERT_EQ(differ, 0) << "scene " << scenes << " (attempt " << attempt << "): " << differ << " samples differ";
    for (std::uint8_t v : cpu) total += v;
    with_obstacles += !c->scene.obstacles.empty();
    ++scenes;
  }
  EXPECT_GE(scenes, 20);
  EXPECT_GT(with_obstacles, 0);
  EXPECT_GT(total, 0);  // the maps are not all free
}

}  // namespace
}  // namespace aramis::fluid
