// Collision benchmarks (docs/collision.md): ns per OBB pair of our SAT against FCL's box-box collide on the
// same pairs in the same binary, the exact distance, and the full set-up check (4 robots with instruments and
// the scene) over postures of the required workspace. Run with --benchmark_repetitions=10 for the p50/p99
// rows (statistics over repetitions).
#include <benchmark/benchmark.h>

#include <utility>

#include <algorithm>
#include <vector>

#include "aramis/collision/collision_model.hpp"
#include "aramis/kinematics/workspace_sampler.hpp"
#include "bench_support.hpp"
#include "obb_reference.hpp"

using namespace aramis;
using namespace aramis::collision;

namespace {

constexpr std::size_t kCases = 1024;

// Random pairs of general boxes (about half of them intersect) and, for the mixed set, every family.
const std::vector<test::BoxPair>& pairs(bool mixed) {
  static const auto make = [](bool all_kinds) {
    test::PairGenerator gen(all_kinds ? 51 : 52);
    std::vector<test::BoxPair> v;
    for (std::size_t i = 0; i < kCases; ++i) {
      const auto kind = all_kinds ? static_cast<test::PairKind>(i % static_cast<int>(test::PairKind::Count))
                                  : test::PairKind::General;
      v.push_back(gen.next(kind));
    }
    return v;
  };
  static const std::vector<test::BoxPair> general = make(false), every = make(true);
  return mixed ? every : general;
}

template <class Fn>
void perCase(benchmark::State& state, Fn&& fn) {
  aramis::bench::cycleCases(state, static_cast<std::size_t>(kCases), std::forward<Fn>(fn));
}

void BM_ObbSat(benchmark::State& state, bool mixed) {
  const auto& p = pairs(mixed);
  perCase(state, [&](std::size_t i) { benchmark::DoNotOptimize(intersects(p[i].a, p[i].b)); });
}

// FCL's collide on the same boxes: shapes and transforms prepared outside the timed loop.
void BM_FclBoxBox(benchmark::State& state, bool mixed) {
  const auto& p = pairs(mixed);
  std::vector<fcl::Boxd> boxes_a, boxes_b;
  std::vector<fcl::Transform3d> poses_a, poses_b;
  for (const test::BoxPair& c : p) {
    boxes_a.emplace_back(2.0 * c.a.half);
    boxes_b.emplace_back(2.0 * c.b.half);
    poses_a.push_back(test::fclPose(c.a));
    poses_b.push_back(test::fclPose(c.b));
  }
  const fcl::CollisionRequestd request;
  perCase(state, [&](std::size_t i) {
    fcl::CollisionResultd result;
    benchmark::DoNotOptimize(fcl::collide(&boxes_a[i], poses_a[i], &boxes_b[i], poses_b[i], request, result));
  });
}

void BM_ObbSeparation(benchmark::State& state) {
  const auto& p = pairs(false);
  perCase(state, [&](std::size_t i) { benchmark::DoNotOptimize(separation(p[i].a, p[i].b)); });
}

void BM_ObbSeparatingGap(benchmark::State& state) {
  const auto& p = pairs(false);
  perCase(state, [&](std::size_t i) { benchmark::DoNotOptimize(separatingGap(p[i].a, p[i].b)); });
}

void BM_ThesisCornerEdge(benchmark::State& state) {
  const auto& p = pairs(false);
  perCase(state, [&](std::size_t i) { benchmark::DoNotOptimize(test::thesisCornerEdgeTest(p[i].a, p[i].b)); });
}

// Postures of the default set-up with every track at a random tip of its required workspace (the situation
// of teleoperation and of the planners).
struct SetupCase {
  aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
  std::vector<TrackJoints> postures;
};

const SetupCase& setupCase() {
  static const SetupCase c = [] {
    SetupCase s;
    std::vector<kinematics::ArmKinematics> arms;
    std::vector<kinematics::WorkspaceSampler> samplers;
    for (const model::Track& t : s.setup.tracks) {
      arms.push_back(t.kinematics());
      samplers.emplace_back(kinematics::WorkspaceSpec{s.setup.situs_center_mm, 60.0, kinematics::deg2rad(40.0)},
                            t.port_mm, static_cast<std::uint64_t>(60 + t.id));
    }
    const SetUpCollisionModel model(s.setup);
    while (s.postures.size() < kCases) {
      TrackJoints j = model.homeJoints();
      bool ok = true;
      for (std::size_t a = 0; a < arms.size(); ++a) {
        const auto id = static_cast<std::size_t>(s.setup.tracks[a].id - 1);
        const kinematics::ArmSolution sol =
            arms[a].solve(samplers[a].next(s.setup.tracks[a].instrument.has_wrist), j[id]);
        ok = ok && sol.ok;
        j[id] = sol.joints;
      }
      if (ok) s.postures.push_back(j);
    }
    return s;
  }();
  return c;
}

void BM_SetupCheck(benchmark::State& state) {
  const SetupCase& c = setupCase();
  SetUpCollisionModel model(c.setup);
  CollisionReport report;
  long collisions = 0, obb_tests = 0;
  perCase(state, [&](std::size_t i) {
    model.check(c.postures[i], report);
    collisions += report.collision();
    obb_tests += report.tested_pairs;
  });
  // Per check: the share of colliding postures and the OBB tests left after the broad phase.
  state.counters["colliding"] = static_cast<double>(collisions) / static_cast<double>(state.iterations());
  state.counters["obb_tests"] = static_cast<double>(obb_tests) / static_cast<double>(state.iterations());
}

void BM_SetupCollides(benchmark::State& state) {
  const SetupCase& c = setupCase();
  SetUpCollisionModel model(c.setup);
  perCase(state, [&](std::size_t i) { benchmark::DoNotOptimize(model.collides(c.postures[i])); });
}

void BM_SetupUpdateOnly(benchmark::State& state) {
  const SetupCase& c = setupCase();
  SetUpCollisionModel model(c.setup);
  perCase(state, [&](std::size_t i) {
    model.update(c.postures[i]);
    benchmark::DoNotOptimize(model.worldBoxes().data());
  });
}

void BM_SetupMinSeparation(benchmark::State& state) {
  const SetupCase& c = setupCase();
  SetUpCollisionModel model(c.setup);
  CollisionReport report;
  perCase(state, [&](std::size_t i) {
    model.check(c.postures[i], report, true);
    benchmark::DoNotOptimize(report.min_separation_mm);
  });
}

}  // namespace

BENCHMARK_CAPTURE(BM_ObbSat, general, false)->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_FclBoxBox, general, false)->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_ObbSat, every_family, true)->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_FclBoxBox, every_family, true)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_ObbSeparatingGap)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_ObbSeparation)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_ThesisCornerEdge)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SetupUpdateOnly)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SetupCheck)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SetupCollides)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_SetupMinSeparation)->Apply(aramis::bench::withPercentiles);

BENCHMARK_MAIN();
