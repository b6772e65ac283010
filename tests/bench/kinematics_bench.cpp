// Kinematics benchmarks (docs/benchmarks.md): closed-form MELFA and KR6 IK,
// full trocar + robot IK per tip pose, and Orocos KDL's LMA solver on the same
// poses in the same binary. Run with --benchmark_repetitions=20 to get the
// p50/p99 rows (statistics over repetitions).
#include <benchmark/benchmark.h>

#include <utility>

#include <algorithm>
#include <vector>

#include "aramis/kinematics/workspace_sampler.hpp"
#include "aramis/model/setup.hpp"
#include "bench_support.hpp"
#include "kdl_reference.hpp"
#include "test_support.hpp"

using namespace aramis;
using namespace aramis::kinematics;

namespace {

constexpr int kPoses = 1024;

struct RobotCase {
  model::RobotDescription robot;
  std::vector<Transform> poses;
  std::vector<Joints> seeds;  // the posture of the previous cycle, near the answer
};

RobotCase makeRobotCase(const std::string& name) {
  RobotCase c{model::RobotDescription::loadNamed(name), {}, {}};
  aramis::test::Random rnd(77);
  for (int i = 0; i < kPoses; ++i) {
    const Joints q = rnd.jointsWithin(c.robot.chain, 0.1);
    c.poses.push_back(c.robot.chain.forward(q));
    Joints seed = q;
    for (int j = 0; j < kRobotDof; ++j) seed[j] += rnd.uniform(-0.05, 0.05);
    c.seeds.push_back(seed);
  }
  return c;
}

const RobotCase& robotCase(const std::string& name) {
  static const RobotCase melfa = makeRobotCase("melfa6sl");
  static const RobotCase kr6 = makeRobotCase("kr6");
  return name == "kr6" ? kr6 : melfa;
}

template <class Fn>
void perPose(benchmark::State& state, Fn&& fn) {
  aramis::bench::cycleCases(state, static_cast<std::size_t>(kPoses), std::forward<Fn>(fn));
}

void BM_RobotIkNearest(benchmark::State& state, const std::string& name) {
  const RobotCase& c = robotCase(name);
  const SphericalWristIk ik(c.robot.chain);
  perPose(state, [&](std::size_t i) { benchmark::DoNotOptimize(ik.solveNearest(c.poses[i], c.seeds[i])); });
}

void BM_RobotIkAllBranches(benchmark::State& state, const std::string& name) {
  const RobotCase& c = robotCase(name);
  const SphericalWristIk ik(c.robot.chain);
  IkSolutions out;
  perPose(state, [&](std::size_t i) {
    benchmark::DoNotOptimize(ik.solveAll(c.poses[i], out));
    benchmark::DoNotOptimize(out.size());
  });
}

void BM_KdlLma(benchmark::State& state, const std::string& name) {
  const RobotCase& c = robotCase(name);
  const KDL::Chain chain = aramis::test::kdlChain(c.robot.chain);
  KDL::ChainIkSolverPos_LMA lma(chain);  // KDL defaults: eps 1e-5, 500 iterations
  std::vector<KDL::Frame> goals;
  std::vector<KDL::JntArray> seeds;
  for (int i = 0; i < kPoses; ++i) {
    goals.push_back(aramis::test::toKdl(c.poses[static_cast<std::size_t>(i)]));
    seeds.push_back(aramis::test::toKdl(c.seeds[static_cast<std::size_t>(i)]));
  }
  KDL::JntArray out(kRobotDof);
  perPose(state, [&](std::size_t i) { benchmark::DoNotOptimize(lma.CartToJnt(seeds[i], goals[i], out)); });
}

struct ArmCase {
  model::SetUp setup = model::SetUp::loadNamed("default");
  std::vector<Transform> tips;
};

const ArmCase& armCase() {
  static const ArmCase c = [] {
    ArmCase a;
    WorkspaceSampler sampler({a.setup.situs_center_mm, 60.0, deg2rad(40.0)}, a.setup.track(1).port_mm, 5);
    for (int i = 0; i < kPoses; ++i) a.tips.push_back(sampler.next());
    return a;
  }();
  return c;
}

void BM_TrocarAndRobotIk(benchmark::State& state) {
  const ArmCase& c = armCase();
  const ArmKinematics arm = c.setup.track(1).kinematics();
  const ArmJoints current{c.setup.track(1).home, {}};
  perPose(state, [&](std::size_t i) { benchmark::DoNotOptimize(arm.solve(c.tips[i], current)); });
}

void BM_TrocarOnly(benchmark::State& state) {
  const ArmCase& c = armCase();
  const ArmKinematics arm = c.setup.track(1).kinematics();
  perPose(state, [&](std::size_t i) { benchmark::DoNotOptimize(arm.trocar().solve(c.tips[i])); });
}

}  // namespace

BENCHMARK_CAPTURE(BM_RobotIkNearest, melfa6sl, std::string("melfa6sl"))->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_RobotIkAllBranches, melfa6sl, std::string("melfa6sl"))->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_RobotIkNearest, kr6, std::string("kr6"))->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_KdlLma, melfa6sl, std::string("melfa6sl"))->Apply(aramis::bench::withPercentiles);
BENCHMARK_CAPTURE(BM_KdlLma, kr6, std::string("kr6"))->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_TrocarAndRobotIk)->Apply(aramis::bench::withPercentiles);
BENCHMARK(BM_TrocarOnly)->Apply(aramis::bench::withPercentiles);

BENCHMARK_MAIN();
