// Benchmarks of the fluid layer (docs/fluid.md): one virtual-obstacle map per back end (50 x 50 cells,
// 5 x 5 sub-cells: 62,500 samples) and fluid instantiations of a 2D path at 50 x 50 (solver run and
// particle trace; one that reaches its end, one that runs to its time bound), plus one solver time step. Figures:
// --benchmark_repetitions=10, p50/p99.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "aramis/fluid/stirred_flow.hpp"
#include "aramis/fluid/virtual_obstacles.hpp"
#include "aramis/osmesa/vobs_osmesa.hpp"
#include "bench_support.hpp"
#include "vobs_scenes.hpp"

namespace {

using namespace aramis;

const fluid::VirtualObstacleProblem& problem() {
  static const fluid::VirtualObstacleProblem p = [] {
    const aramis::model::SetUp setup = aramis::model::SetUp::loadNamed("default");
    test::Random rnd(21);
    for (int attempt = 0;; ++attempt) {
      auto c = test::randomVobsCase(rnd, setup, 50, 40.0, true);
      if (c) return fluid::VirtualObstacleProblem(c->scene, 1, c->plane, 5);
    }
  }();
  return p;
}

// Wall time ("Time") and the CPU time of the whole process ("CPU", MeasureProcessCPUTime: the pool's and
// llvmpipe's threads included). Divide the CPU column by the cores for the wall time on an idle machine.
void BM_VobsMapCpu(benchmark::State& state) {
  const auto& p = problem();
  fluid::CpuVobs cpu(static_cast<int>(state.range(0)));  // its threads kept across maps
  for (auto _ : state) benchmark::DoNotOptimize(cpu.compute(p));
  // The problem's size (kernel layout VO_COUNTS): part records, tested pairs.
  state.counters["records"] = static_cast<double>(p.data()[148]);
  state.counters["pairs"] = p.pairCount();
}
BENCHMARK(BM_VobsMapCpu)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Apply(bench::withPercentiles);

std::filesystem::path shaderDir() {  // ARAMIS_VOBS_SHADERS: try a variant of the shaders without a rebuild
  const char* dir = std::getenv("ARAMIS_VOBS_SHADERS");
  return dir ? std::filesystem::path(dir) : std::filesystem::path();
}

// Cold: a new back end per map (context, compile and link, the driver's JIT on the first draw, the map).
void BM_VobsMapOsmesaCold(benchmark::State& state) {
  const auto& p = problem();
  for (auto _ : state) {
    osmesa::OsmesaVobs gpu(shaderDir());
    benchmark::DoNotOptimize(gpu.compute(p));
  }
}
BENCHMARK(BM_VobsMapOsmesaCold)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Apply(bench::withPercentiles);

// Warm: the next map on a back end that has drawn before (what the instantiator and the CLI pay per map).
void BM_VobsMapOsmesa(benchmark::State& state) {
  const auto& p = problem();
  static osmesa::OsmesaVobs gpu(shaderDir());
  benchmark::DoNotOptimize(gpu.compute(p));  // the driver compiles the shader on the first draw
  for (auto _ : state) benchmark::DoNotOptimize(gpu.compute(p));
}
BENCHMARK(BM_VobsMapOsmesa)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime()
    ->Apply(bench::withPercentiles);

// A winding 2D path (one loop, as tasklet 1.3 of the knot) around an obstacle block, 2.5 s.
fluid::StirringPath windingPath() {
  std::vector<fluid::PathSample> s;
  for (int k = 0; k < 60; ++k) {
    const double f = k / 59.0, a = 2.0 * 3.14159265358979 * f;
    s.push_back({2.5 * f, fluid::Vec2(25 + 14 * std::cos(a) * (1 - 0.3 * f), 25 + 14 * std::sin(a) * (1 - 0.3 * f))});
  }
  return fluid::StirringPath(s);
}

// One stirred flow on a 50 x 50 grid with a 6 x 6 obstacle block at column x0. At x0 = 10 the block sits on
// the loop, the path is led round it and the particle reaches the end (about 210 steps): the work of a 2d
// primitive with an obstacle in the way. At x0 = 36 the path starts inside the block: the particle never
// catches up with the paced group and the run goes on to its time bound (3 x the path, about 605 steps), the
// most a refused primitive costs (this was the only case measured before 2026-12-22).
void fluidInstantiation(benchmark::State& state, int x0) {
  fluid::FlagGrid flags(50, 50);
  for (int y = 22; y < 28; ++y)
    for (int x = x0; x < x0 + 6; ++x) flags.setObstacle(x, y);
  const fluid::StirringPath path = windingPath();
  fluid::TracedPath t;
  for (auto _ : state) {
    fluid::StirredFlow flow(flags, path);
    t = flow.run();
    benchmark::DoNotOptimize(t);
  }
  state.counters["steps"] = t.steps;
  state.counters["reached_end"] = t.reached_end ? 1 : 0;
}
void BM_FluidInstantiation50(benchmark::State& state) { fluidInstantiation(state, 10); }
BENCHMARK(BM_FluidInstantiation50)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);
void BM_FluidInstantiation50TimeBound(benchmark::State& state) { fluidInstantiation(state, 36); }
BENCHMARK(BM_FluidInstantiation50TimeBound)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);

void BM_FluidStep50(benchmark::State& state) {
  const fluid::FlagGrid flags(50, 50);
  fluid::NavierStokes2D ns(flags, {});
  for (auto _ : state) {
    for (int i = 20; i < 30; ++i) ns.addUForcing(i, 25, 1.0, 10.0);
    benchmark::DoNotOptimize(ns.step(ns.stableTimeStep()));
  }
}
BENCHMARK(BM_FluidStep50)->Unit(benchmark::kMicrosecond)->Apply(bench::withPercentiles);

}  // namespace

BENCHMARK_MAIN();
