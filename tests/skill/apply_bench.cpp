// skill apply (docs/skill.md "Instantiation"): one 2d primitive by the fluid (grid, virtual obstacles, scene
// obstacles, stirred flow, trace, timing) and a complete knot apply including both maps and the check.
#include <benchmark/benchmark.h>

#include "../../src/skill/instantiation_detail.hpp"
#include "../bench/bench_support.hpp"
#include "apply_support.hpp"

namespace {

using namespace aramis;
using namespace aramis::skill;
using namespace aramis::skill::apply_test;

struct Fixture {
  fs::path dir = tempDir("bench");
  LearnedSkill learned = learnKnot(dir, 2);
  std::vector<Scene> scenes;
  Fixture() { makeScenes(); }
  // The demonstration's own initial condition (moved scenes: the known gap of docs/skill.md).
  void makeScenes() { scenes.push_back(Scene::load(writeScene(dir / "s0.json", demoScene(learned.first_demo)))); }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void instantiateOne2d(benchmark::State& state) {
  Fixture& f = fixture();
  const TaskletDef* def = f.learned.task.tasklet({1, 3});
  const VobsBackend vobs = cpuVobsBackend(1);
  bench::cycleCases(state, f.scenes.size(), [&](std::size_t i) {
    std::vector<FluidInstance> fluids;
    std::map<std::string, double> timing;
    inst::Context c(f.learned.task, f.learned.settings, f.learned.knowledge, f.scenes[i], vobs);
    c.fluids = &fluids;
    c.timing = &timing;
    const auto& t1 = f.scenes[i].track(1).basis_T_tip;
    const auto& t2 = f.scenes[i].track(2).basis_T_tip;
    c.basis_T_task = taskFrame(t1.translation(), t2.translation());
    const inst::TrackState from{t1.translation(), inst::Quat(t1.linear()), 1.0};
    const inst::TaskletInstance out = inst::instantiate2d(c, *def, from);
    benchmark::DoNotOptimize(out.main.duration());
  });
}
BENCHMARK(instantiateOne2d)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);

void applyKnot(benchmark::State& state) {
  Fixture& f = fixture();
  const Instantiator inst(f.learned.task, f.learned.settings);
  bench::cycleCases(state, f.scenes.size(), [&](std::size_t i) {
    const SkillResult r = inst.apply(f.learned.knowledge, f.scenes[i]);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r.duration);
  });
}
BENCHMARK(applyKnot)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);

}  // namespace

BENCHMARK_MAIN();
