// Issue 9 diagnostic (label slow, disabled: run it with --gtest_also_run_disabled_tests): the scenes of the 30-scene
// acceptance run with an obstacle on 1.3 were refused with the fluid not carrying the tip to the learned end, while
// the map held only the obstacle (the particle fell behind the stirring group at the obstacle; docs/fluid.md,
// "Pacing"). Here the fluid of 1.2 and 1.3 of every obstacle scene (and scene 0) is run over the grid built like the
// instantiator's first map (the learned plane in the scene's task frame, the right track's virtual obstacles, the
// scene obstacles within clearance plus half a cell diagonal, the neighbour rule), and the grid is printed with the
// stirring path after the detour ('.'), the traced particle ('o') and the obstacle cells ('#'). ARAMIS_SEED draws
// the scenes with another seed, ARAMIS_SCENE picks one.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include "apply_support.hpp"
#include "aramis/fluid/grid_plane.hpp"
#include "aramis/fluid/stirred_flow.hpp"
#include "aramis/fluid/virtual_obstacles.hpp"
#include "test_support.hpp"

namespace aramis::skill::apply_test {
namespace {

void print(const fluid::FlagGrid& flags, const fluid::StirringPath& stirred, const fluid::TracedPath& traced) {
  const int n = flags.width();
  std::vector<std::string> rows(static_cast<std::size_t>(n), std::string(static_cast<std::size_t>(n), ' '));
  auto put = [&](const fluid::Vec2& g, char ch) {
    const int x = static_cast<int>(std::floor(g.x())), y = static_cast<int>(std::floor(g.y()));
    if (x >= 0 && y >= 0 && x < n && y < n) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = ch;
  };
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      if (flags.obstacle(x, y)) rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] = '#';
  for (const fluid::PathSample& s : stirred.samples()) put(s.xy, '.');
  for (const fluid::PathSample& s : traced.samples) put(s.xy, 'o');
  put(stirred.start(), 'S');
  put(stirred.end(), 'E');
  for (int y = n - 1; y >= 0; --y) std::cout << "  |" << rows[static_cast<std::size_t>(y)] << "|\n";
}

// The grid of tasklet `id` in `scene` with the scene obstacles and, with `vobs`, the virtual obstacles of the right
// track (every arm at its scene pose from the IK solution nearest home, the right tip moved to the primitive's
// start, as the instantiator's first map).
fluid::FlagGrid cellsOf(const model::Scene& scene, const fluid::GridPlane& plane, const std::vector<Vec>& path,
                        const InstantiationSettings& st, bool vobs) {
  fluid::FlagGrid flags(plane.cells(), plane.cells());
  if (vobs) {
    model::Scene s = scene;
    for (model::Track& t : s.setup.tracks) {
      if (!scene.tracks.count(t.id)) continue;
      const kinematics::ArmSolution sol = t.kinematics().solve(scene.track(t.id).basis_T_tip, {t.home, {}});
      if (sol.ok) t.home = sol.joints.robot;
    }
    s.tracks[1].basis_T_tip.translation() = plane.toBasis(plane.toGrid(path.front()));
    flags = fluid::obstacleCells(fluid::computeSamplesCpu(fluid::VirtualObstacleProblem(s, 1, plane, st.sub), 1),
                                 plane.cells(), st.sub);
    for (const fluid::Vec2& g : {plane.toGrid(path.front()), plane.toGrid(path.back())})
      for (int iy = 0; iy < flags.height(); ++iy)
        for (int ix = 0; ix < flags.width(); ++ix)
          if ((fluid::Vec2(ix + 0.5, iy + 0.5) - g).norm() <= 2.5) flags.setObstacle(ix, iy, false);
  }
  const double inflate = st.obstacle_clearance_mm + 0.5 * std::sqrt(2.0) * plane.cellSize();
  for (int iy = 0; iy < flags.height(); ++iy)
    for (int ix = 0; ix < flags.width(); ++ix)
      for (const model::SceneObstacle& o : scene.obstacles) {
        const Vec p = plane.toBasis({ix + 0.5, iy + 0.5});
        const Vec local = o.orientation.conjugate() * (p - o.center_mm);
        const bool near = o.type == model::SceneObstacle::Type::Sphere
                              ? (p - o.center_mm).norm() <= o.radius_mm + inflate
                              : (local.cwiseAbs() - o.half_mm).maxCoeff() <= inflate;
        if (near) flags.setObstacle(ix, iy);
      }
  fluid::applyNeighbourRule(flags);
  return flags;
}

void runFluid(const LearnedSkill& learned, const SceneSpec& spec, const model::Scene& scene, const char* id, bool vobs,
              const std::string& title) {
  const InstantiationSettings& st = learned.settings;
  const Eigen::Isometry3d frame = frameOf(spec.poses.at(1).translation(), spec.poses.at(2).translation());
  const nlohmann::json& k = learned.knowledge.at("tasklets").at(id);
  const fluid::GridPlane plane = gridOf(k, frame, st);
  const std::vector<Vec> path = learnedPath(k, frame);
  const fluid::FlagGrid flags = cellsOf(scene, plane, path, st, vobs);
  double len = 0.0;
  for (std::size_t j = 1; j < path.size(); ++j) len += (path[j] - path[j - 1]).norm();
  const double duration = k.at("duration_s").get<double>();
  const double slow = std::max(1.0, len / plane.cellSize() / (st.fluid_speed_cells_s * duration));
  std::vector<fluid::PathSample> samples;
  for (std::size_t j = 0; j < path.size(); ++j)
    samples.push_back(
        {slow * duration * static_cast<double>(j) / static_cast<double>(path.size() - 1), plane.toGrid(path[j])});
  const fluid::StirredRun run =
      fluid::stirAroundObstacles(flags, fluid::StirringPath(samples), st.detour_clearances_cells);
  const fluid::TracedPath& traced = run.traced;
  std::vector<Vec> inst, learned_path;
  for (const auto& q : traced.samples) inst.emplace_back(q.xy.x(), q.xy.y(), 0.0);
  for (const auto& q : samples) learned_path.emplace_back(q.xy.x(), q.xy.y(), 0.0);
  std::cout << title << " " << id << (vobs ? " (virtual and scene obstacles)" : " (scene obstacles)") << ": cell "
            << plane.cellSize() << " mm, " << flags.obstacleCount() << " obstacle cells, path "
            << len / plane.cellSize() << " cells in " << slow * duration << " s; stirred path "
            << fluid::StirringPath(run.stirred).length() << " cells (clearance " << run.clearance_cells << ", "
            << run.runs << " runs, accepted " << run.accepted << ", turning difference " << run.turning_difference
            << "); end " << traced.end_distance_cells << " cells short, absorbed " << traced.absorbed << ", steps "
            << traced.steps << ", max lag " << traced.max_lag_cells << " cells, waited " << traced.waited_s
            << " s; Frechet to the path "
            << discreteFrechet(densify(inst, 0.25), densify(learned_path, 0.25)) * plane.cellSize() << " mm\n";
  print(flags, fluid::StirringPath(run.stirred), traced);
  EXPECT_GT(traced.steps, 0) << title;
}

TEST(SkillApplyDiagnostic, DISABLED_FluidOfTheObstacleScenes) {
  const fs::path dir = tempDir("fluid_diag");
  const LearnedSkill learned = learnKnot(dir, 3);
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  const char* seed = std::getenv("ARAMIS_SEED");   // another draw than the acceptance run's
  const char* only = std::getenv("ARAMIS_SCENE");  // one scene, obstacle or not
  test::Random rnd(seed != nullptr ? static_cast<std::uint64_t>(std::stoull(seed)) : 2026U);
  for (int i = 0; i < 30; ++i) {
    const SceneSpec spec = acceptanceScene(learned, setup, rnd, i);
    if (only != nullptr ? i != std::stoi(only) : i % 2 == 0 && i != 0) continue;
    const model::Scene scene = model::Scene::load(writeScene(dir / "scene.json", spec));
    for (const char* id : {"1.2", "1.3"}) runFluid(learned, spec, scene, id, true, "scene " + std::to_string(i));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace aramis::skill::apply_test
