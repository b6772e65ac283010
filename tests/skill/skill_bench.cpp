// Learning one knot-tying demonstration (prepare, decompose, features), docs/skill.md.
#include <benchmark/benchmark.h>

#include "aramis/skill/demo_synth.hpp"
#include "aramis/skill/learner.hpp"
#include "bench_support.hpp"

namespace {

using namespace aramis::skill;

void learnOne(benchmark::State& state) {
  const Task task = loadTaskNamed("knot-tying");
  std::vector<SynthDemo> demos;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    SynthOptions o;
    o.seed = seed;
    o.rate_hz = static_cast<double>(state.range(0));
    o.hesitation = seed % 2 == 0;
    demos.push_back(synthesizeKnotDemo(o));
  }
  aramis::bench::cycleCases(state, demos.size(), [&](std::size_t i) {
    const LearnOutcome out = learnDemonstration(task, demos[i].recording);
    if (!out.accepted) state.SkipWithError(out.reason.c_str());
    benchmark::DoNotOptimize(out.features.data());
  });
}
BENCHMARK(learnOne)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond)->Apply(aramis::bench::withPercentiles);

}  // namespace

BENCHMARK_MAIN();
