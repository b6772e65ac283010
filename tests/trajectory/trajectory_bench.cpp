// Key-frame planning benchmarks (docs/trajectory.md): a 20 s program for all 4 robots of the default set-up,
// sampled at the MELFA cycle (7.11 ms, 2814 samples per track): interpolation alone, trocar + robot IK of every
// sample, the collision check of all tracks at every sample, and the whole PlanChecker::check (all of it plus the
// speed limits). Run with --benchmark_repetitions=10 for the p50/p99 rows.
#include <benchmark/benchmark.h>

#include "aramis/collision/collision_model.hpp"
#include "aramis/trajectory/plan_checker.hpp"
#include "bench_support.hpp"
#include "plan_support.hpp"

using namespace aramis;
using namespace aramis::trajectory;

namespace {

const aramis::model::SetUp& setUp() {
  static const aramis::model::SetUp s = aramis::model::SetUp::loadNamed("default");
  return s;
}

// 20 s per track: 11 key-frames about 2 s apart near each track's home tip, non-stop splines.
const KeyFrameProgram& program() {
  static const KeyFrameProgram p = [] {
    test::Random rnd(101);
    KeyFrameProgram out;
    for (const model::Track& t : setUp().tracks) {
      KeyFramePlan plan =
          test::reachablePlan(rnd, t, test::homeTip(t), 11, Interpolation::Spline, Mode::NonStop, 8.0, 1.5);
      const double scale = 20.0 / plan.endTime();
      for (KeyFrame& k : plan.keyframes) k.t *= scale;
      out.plans.push_back(plan);
    }
    return out;
  }();
  return p;
}

const PlanCheck& checked() {
  static const PlanCheck c = [] {
    PlanChecker checker(setUp(), PlanningConfig::loadNamed("default"));
    return checker.check(program());
  }();
  return c;
}

void BM_Interpolate20s4Tracks(benchmark::State& state) {
  std::vector<KeyFrameTrajectory> trajs;
  for (const KeyFramePlan& p : program().plans) trajs.emplace_back(p);
  const std::vector<double> times = sampleTimes(0.0, 20.0, 0.00711);
  for (auto _ : state) {
    for (const KeyFrameTrajectory& tr : trajs)
      for (const double t : times) benchmark::DoNotOptimize(tr.at(t));
  }
  state.counters["samples"] = static_cast<double>(times.size() * trajs.size());
}

void BM_Ik20s4Tracks(benchmark::State& state) {
  const PlanCheck& c = checked();
  std::vector<kinematics::ArmKinematics> arms;
  for (const model::Track& t : setUp().tracks) arms.push_back(t.kinematics());
  for (auto _ : state) {
    for (std::size_t a = 0; a < arms.size(); ++a) {
      const TrackSamples& ts = c.tracks[a];
      kinematics::ArmJoints current{setUp().tracks[a].home, {}};
      for (const PoseSample& p : ts.poses) {
        const kinematics::ArmSolution s = arms[a].solve(p.transform(), current);
        if (s.ok) current = s.joints;
        benchmark::DoNotOptimize(current);
      }
    }
  }
}

void BM_Collision20s4Tracks(benchmark::State& state) {
  const PlanCheck& c = checked();
  collision::SetUpCollisionModel model(setUp());
  collision::CollisionReport report;
  for (auto _ : state) {
    collision::TrackJoints joints = model.homeJoints();
    for (std::size_t k = 0; k < c.times.size(); ++k) {
      for (std::size_t a = 0; a < c.tracks.size(); ++a) joints[a] = c.tracks[a].joints[k];
      model.check(joints, report);
      benchmark::DoNotOptimize(report.pairs.size());
    }
  }
}

void BM_PlanCheck20s4Tracks(benchmark::State& state) {
  PlanChecker checker(setUp(), PlanningConfig::loadNamed("default"));
  bool ok = true;
  for (auto _ : state) {
    const PlanCheck c = checker.check(program());
    ok = ok && c.ok();
    benchmark::DoNotOptimize(c.segments.size());
  }
  if (!ok) state.SkipWithError("the benchmark program did not pass its checks");
}

}  // namespace

BENCHMARK(BM_Interpolate20s4Tracks)->Unit(benchmark::kMillisecond)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_Ik20s4Tracks)->Unit(benchmark::kMillisecond)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_Collision20s4Tracks)->Unit(benchmark::kMillisecond)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_PlanCheck20s4Tracks)->Unit(benchmark::kMillisecond)->Apply(aramis::bench::withPercentiles);
BENCHMARK_MAIN();
