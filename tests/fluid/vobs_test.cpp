// Virtual obstacles, CPU reference (thesis 5.7.5): against an independent double-precision evaluation of the
// same question with ArmKinematics and SetUpCollisionModel, thread independence, the cell rule.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "aramis/fluid/virtual_obstacles.hpp"
#include "fluid/vobs_cpu_kernel.hpp"
#include "vobs_scenes.hpp"

namespace aramis::fluid {
namespace {

// The same question asked with the double-precision model: tip at the sample with the scene orientation,
// ArmKinematics from the scene joints, SetUpCollisionModel with every other arm at its scene pose.
bool referenceObstacle(const test::VobsCase& c, int track, const collision::TrackJoints& scene_joints,
                       collision::SetUpCollisionModel& model, const kinematics::Vector3& p) {
  if (c.scene.insideObstacle(p)) return true;
  kinematics::Transform tip = c.scene.track(track).basis_T_tip;
  tip.translation() = p;
  const kinematics::ArmSolution s =
      c.scene.setup.track(track).kinematics().solve(tip, scene_joints[static_cast<std::size_t>(track - 1)]);
  if (!s.ok) return true;
  collision::TrackJoints joints = scene_joints;
  joints[static_cast<std::size_t>(track - 1)] = s.joints;
  return model.collides(joints);
}

TEST(VirtualObstacles, CpuKernelAgreesWithTheDoublePrecisionModel) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(11);
  int scenes = 0, samples = 0, disagree = 0, obstacles = 0;
  for (int attempt = 0; attempt < 200 && scenes < 12; ++attempt) {
    // none, one or four scene obstacles; every fourth grid 40 mm wide (more unreachable and colliding samples)
    auto c = test::randomVobsCase(rnd, setup, 10, 40.0,
                                  attempt % 4 == 1   ? 1
                                  : attempt % 4 == 3 ? 4
                                                     : 0,
                                  attempt % 4 == 2 ? 40.0 : 20.0);
    if (!c) continue;
    const VirtualObstacleProblem problem(c->scene, 1, c->plane, 3);
    collision::TrackJoints joints;
    for (const model::Track& t : setup.tracks) joints[static_cast<std::size_t>(t.id - 1)] = {t.home, {}};
    for (const auto& [id, st] : c->scene.tracks)
      joints[static_cast<std::size_t>(id - 1)] =
          setup.track(id).kinematics().solve(st.basis_T_tip, {setup.track(id).home, {}}).joints;
    collision::CollisionRules rules;
    rules.self_collision = false;  // the map leaves self collision to the check of the instantiated skill
    collision::SetUpCollisionModel model(setup, rules);
    const SampleMap map = computeSamplesCpu(problem, 1);
    const int n = problem.samples();
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const kinematics::Vector3 p = c->plane.toBasis({(a + 0.5) / 3.0, (b + 0.5) / 3.0});
        const bool ref = referenceObstacle(*c, 1, joints, model, p);
        const bool got =
            map[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)] != 0;
        disagree += ref != got;
        obstacles += got;
        ++samples;
      }
    ++scenes;
  }
  ASSERT_GE(scenes, 10);
  std::printf("[ info ] %d scenes, %d samples, %d obstacle samples, %d differ from the double model\n", scenes, samples,
              obstacles, disagree);
  // Disagreement only in the rounding band of a boundary (float vs double, atan2 within 1.2e-5 rad).
  EXPECT_LE(disagree, samples / 100) << disagree << " of " << samples << " samples, " << obstacles << " obstacles";
  EXPECT_GT(obstacles, 0);
}

TEST(VirtualObstacles, SamePoseIsFreeAndThreadsDoNotMatter) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(12);
  int scenes = 0;
  for (int attempt = 0; attempt < 200 && scenes < 5; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 20);
    if (!c) continue;
    const VirtualObstacleProblem problem(c->scene, 1, c->plane, 5);
    EXPECT_EQ(computeSamplesCpu(problem, 1), computeSamplesCpu(problem, 2));
    // the grid centre is track 1's scene pose: reachable and collision free
    const int mid = problem.samples() / 2;
    const kinematics::Vector3 centre = c->plane.toBasis({(mid + 0.5) / 5.0, (mid + 0.5) / 5.0});
    if ((centre - c->plane.centre()).norm() < 0.3) {
      EXPECT_FALSE(sampleObstacle(problem, mid, mid));
    }
    ++scenes;
  }
  EXPECT_EQ(scenes, 5);
}

// The per-map broad phase only drops pairs that cannot touch anywhere on the grid: the map is the one of all
// the pairs the collision rules select, on grids from 20 mm to 200 mm wide (the wide ones reach out of the
// workspace and into the other arms, where the bound is tight), tracks 1-3, with and without scene obstacles.
TEST(VirtualObstacles, ReachableBroadPhaseKeepsTheMap) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(14);
  const double sizes[] = {20.0, 60.0, 120.0, 200.0};
  int scenes = 0, all_pairs = 0, kept_pairs = 0;
  long obstacles = 0;
  for (int attempt = 0; attempt < 400 && scenes < 16; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 40, 40.0, scenes % 2 == 0 ? 0 : 3, sizes[scenes % 4]);
    if (!c) continue;
    const int track = 1 + scenes % 3;
    const VirtualObstacleProblem reach(c->scene, track, c->plane, 2, VobsPairs::Reachable);
    const VirtualObstacleProblem all(c->scene, track, c->plane, 2, VobsPairs::AllSelected);
    EXPECT_LE(reach.pairCount(), all.pairCount());
    const SampleMap got = computeSamplesCpu(reach, 2);
    ASSERT_EQ(got, computeSamplesCpu(all, 2)) << "scene " << scenes << " (attempt " << attempt << ")";
    for (std::uint8_t v : got) obstacles += v;
    all_pairs += all.pairCount();
    kept_pairs += reach.pairCount();
    ++scenes;
  }
  std::printf("[ info ] %d scenes, %ld obstacle samples, %d of %d pairs kept\n", scenes, obstacles, kept_pairs,
              all_pairs);
  EXPECT_EQ(scenes, 16);
  EXPECT_GT(obstacles, 0);
  EXPECT_LT(kept_pairs, all_pairs);  // it does drop pairs
}

// A part with more than 32 listed pairs is split into several records of at most 32 (the kernel's candidate
// mask): 14 small scene boxes around the grid give every part more than 32 rule-selected pairs. The map
// with every selected pair (split records) is the map of the per-map broad phase and agrees with the
// double-precision model.
TEST(VirtualObstacles, PartsWithMoreThan32PairsAreSplitAndKeepTheMap) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(15);
  int scenes = 0, samples = 0, disagree = 0, obstacles = 0;
  for (int attempt = 0; attempt < 200 && scenes < 4; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 10, 40.0, 0, 20.0);
    if (!c) continue;
    test::addSceneBoxes(rnd, *c, 14, 40.0);
    const VirtualObstacleProblem all(c->scene, 1, c->plane, 3, VobsPairs::AllSelected);
    const VirtualObstacleProblem reach(c->scene, 1, c->plane, 3, VobsPairs::Reachable);
    const model::Track& track = c->scene.setup.track(1);
    const auto parts = static_cast<float>(collision::armParts(track.robot, track.instrument).size());
    EXPECT_GT(all.data()[148], parts) << "no part record was split";  // kernel layout VO_COUNTS: part records
    const SampleMap map = computeSamplesCpu(all, 1);
    ASSERT_EQ(map, computeSamplesCpu(reach, 2)) << "scene " << scenes;
    collision::TrackJoints joints;
    for (const model::Track& t : c->scene.setup.tracks) joints[static_cast<std::size_t>(t.id - 1)] = {t.home, {}};
    for (const auto& [id, st] : c->scene.tracks)
      joints[static_cast<std::size_t>(id - 1)] =
          c->scene.setup.track(id).kinematics().solve(st.basis_T_tip, {c->scene.setup.track(id).home, {}}).joints;
    collision::CollisionRules rules;
    rules.self_collision = false;
    collision::SetUpCollisionModel model(c->scene.setup, rules);
    const int n = all.samples();
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a) {
        const kinematics::Vector3 p = c->plane.toBasis({(a + 0.5) / 3.0, (b + 0.5) / 3.0});
        const bool got =
            map[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)] != 0;
        disagree += referenceObstacle(*c, 1, joints, model, p) != got;
        obstacles += got;
        ++samples;
      }
    ++scenes;
  }
  std::printf("[ info ] %d scenes, %d samples, %d obstacle samples, %d differ from the double model\n", scenes, samples,
              obstacles, disagree);
  EXPECT_EQ(scenes, 4);
  EXPECT_GT(obstacles, 0);
  EXPECT_LT(obstacles, samples);
  EXPECT_LE(disagree, samples / 100);
}

// The CPU back end runs the kernel four samples at a time in SSE lanes (vobs_cpu_lanes.cpp): on every sample
// it computes the scalar kernel's floats, so the joints of each lane equal the scalar kernel's bit for bit
// (where both solve) and so does the map, on grids of 20 to 200 mm (unreachable and colliding samples),
// tracks 1-3, with and without scene obstacles and with split part records. Rows of 38 samples: the last
// group of four is partly filled.
TEST(VirtualObstacles, LaneKernelEqualsTheScalarKernelBitForBit) {
  const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  test::Random rnd(16);
  const double sizes[] = {20.0, 60.0, 120.0, 200.0};
  int scenes = 0, solved = 0;
  long obstacles = 0, samples = 0;
  for (int attempt = 0; attempt < 400 && scenes < 12; ++attempt) {
    auto c = test::randomVobsCase(rnd, setup, 19, 40.0, scenes % 3 == 1 ? 3 : 0, sizes[scenes % 4]);
    if (!c) continue;
    if (scenes % 3 == 2) test::addSceneBoxes(rnd, *c, 14, 40.0);
    const VirtualObstacleProblem problem(c->scene, 1 + scenes % 3, c->plane, 2,
                                         scenes % 3 == 2 ? VobsPairs::AllSelected : VobsPairs::Reachable);
    const float* data = problem.data().data();
    const int n = problem.samples();
    const SampleMap map = computeSamplesCpu(problem, 1);
    const VobsBranch br = problem.branch();
    for (int b = 0; b < n; ++b)
      for (int a0 = 0; a0 < n; a0 += detail::kKernelLanes) {
        std::array<std::array<float, 3>, detail::kKernelLanes> v{};
        for (int l = 0; l < detail::kKernelLanes; ++l) {
          const kinematics::Vector3 p = c->plane.toBasis({(std::min(a0 + l, n - 1) + 0.5) / 2.0, (b + 0.5) / 2.0});
          v[static_cast<std::size_t>(l)] = {static_cast<float>(p.x()), static_cast<float>(p.y()),
                                            static_cast<float>(p.z())};
        }
        const auto lanes = detail::kernelSolveArmLanes(problem.data(), v);
        for (int l = 0; l < detail::kKernelLanes; ++l) {
          const auto k = static_cast<std::size_t>(l);
          const detail::KernelArm one = detail::kernelSolveArm(data, v[k], br.shoulder, br.elbow, br.wrist_flip);
          ASSERT_EQ(one.ok, lanes[k].ok) << "scene " << scenes << " sample " << a0 + l << ", " << b;
          if (!one.ok) continue;
          solved += a0 + l < n;
          EXPECT_EQ(0, std::memcmp(one.q.data(), lanes[k].q.data(), sizeof one.q)) << "scene " << scenes;
        }
        for (int a = a0; a < std::min(a0 + detail::kKernelLanes, n); ++a) {
          const bool got =
              map[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)] != 0;
          ASSERT_EQ(sampleObstacle(problem, a, b), got) << "scene " << scenes << " sample " << a << ", " << b;
          obstacles += got;
          ++samples;
        }
      }
    ++scenes;
  }
  std::printf("[ info ] %d scenes, %ld samples (%d solved tips), %ld obstacle samples\n", scenes, samples, solved,
              obstacles);
  EXPECT_EQ(scenes, 12);
  EXPECT_GT(obstacles, samples / 10);
  EXPECT_GT(solved, samples / 2);
}

TEST(VirtualObstacles, CellIsObstacleWhenAnySubCellIs) {
  test::Random rnd(13);
  for (int c = 0; c < 200; ++c) {
    const int cells = 8, sub = 3, n = cells * sub;
    SampleMap s(static_cast<std::size_t>(n * n), 0);
    for (int k = 0; k < 10; ++k) s[static_cast<std::size_t>(rnd.uniform(0, n * n))] = 1;
    const FlagGrid g = obstacleCells(s, cells, sub);
    EXPECT_TRUE(satisfiesNeighbourRule(g));
    for (int b = 0; b < n; ++b)
      for (int a = 0; a < n; ++a)
        if (s[static_cast<std::size_t>(b) * static_cast<std::size_t>(n) + static_cast<std::size_t>(a)]) {
          EXPECT_TRUE(g.obstacle(a / sub, b / sub));
        }
  }
}

}  // namespace
}  // namespace aramis::fluid
