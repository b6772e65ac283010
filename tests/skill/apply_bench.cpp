// skill apply (docs/skill.md "Instantiation"): one 2d primitive by the fluid (grid, virtual obstacles, scene
// obstacles, stirred flow, trace, timing) and a complete knot apply including both maps and the check: on the
// synthesizer's demonstration in its own scene (nothing in the way: the learned paths are kept, no fluid runs),
// and on the independent generator's demo00 (tests/data/knot-demos-sample) in its scene0 (moved) and scene1
// (moved, a sphere on 1.2: the fluid runs round it).
#include <benchmark/benchmark.h>

#include "apply_support.hpp"
#include "bench_support.hpp"
#include "skill/instantiation/instantiation_detail.hpp"

namespace {

using namespace aramis;
using namespace aramis::skill;
using namespace aramis::skill::apply_test;

struct Fixture {
  fs::path dir = tempDir("bench");
  LearnedSkill learned = learnKnot(dir, 2);
  std::vector<model::Scene> scenes;
  Fixture() { makeScenes(); }
  // The demonstration's own initial condition (moved scenes: the known gap of docs/skill.md).
  void makeScenes() {
    scenes.push_back(model::Scene::load(writeScene(dir / "s0.json", demoScene(learned.first_demo))));
  }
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

// Arg: apply.threads (the maps' and the final check's workers).
InstantiationSettings withThreads(InstantiationSettings s, const benchmark::State& state) {
  s.threads = static_cast<int>(state.range(0));
  return s;
}

void applyKnot(benchmark::State& state) {
  Fixture& f = fixture();
  const Instantiator inst(f.learned.task, withThreads(f.learned.settings, state));
  bench::cycleCases(state, f.scenes.size(), [&](std::size_t i) {
    const SkillResult r = inst.apply(f.learned.knowledge, f.scenes[i]);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    benchmark::DoNotOptimize(r.duration);
  });
}
BENCHMARK(applyKnot)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);

struct SampleFixture {
  fs::path dir = tempDir("bench-sample");
  Task task = loadTaskNamed("knot-tying");
  nlohmann::json knowledge;
  SampleFixture() {
    const io::Recording rec = io::readTrajectoryCsv(fs::path(ARAMIS_KNOT_SAMPLE_DIR) / "demo00_valid.csv");
    const LearnOutcome out = learnDemonstration(task, rec);
    const auto store = storage::openStore("sqlite:" + (dir / "kb.sqlite").string());
    KnowledgeBase kb(*store);
    kb.save(task, "demo00_valid", rec, out);
    knowledge = kb.knowledge(task);
  }
};

void applyKnotSample(benchmark::State& state, int scene) {
  static SampleFixture f;
  const Instantiator inst(f.task, withThreads(loadInstantiationSettings(f.task), state));
  const model::Scene s =
      model::Scene::load(fs::path(ARAMIS_KNOT_SCENE_DIR) / ("demo00_valid.scene" + std::to_string(scene) + ".json"));
  std::map<std::string, double> timing;
  for (auto _ : state) {
    const SkillResult r = inst.apply(f.knowledge, s);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    timing = r.timing_ms;
    benchmark::DoNotOptimize(r.duration);
  }
  for (const auto& [name, ms] : timing) state.counters[name + "_ms"] = ms;
}
void applyKnotSampleMoved(benchmark::State& state) { applyKnotSample(state, 0); }
BENCHMARK(applyKnotSampleMoved)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);
void applyKnotSampleSphere(benchmark::State& state) { applyKnotSample(state, 1); }
BENCHMARK(applyKnotSampleSphere)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Apply(bench::withPercentiles);

}  // namespace

BENCHMARK_MAIN();
