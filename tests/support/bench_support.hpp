#pragma once
// Shared by the benchmark binaries: p50/p99 statistics over repetitions
// (docs/benchmarks.md) and a loop that cycles through a fixed set of cases.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace aramis::bench {

inline double percentile(const std::vector<double>& v, double p) {
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  const auto idx = static_cast<std::size_t>(p * static_cast<double>(s.size() - 1) + 0.5);
  return s[std::min(idx, s.size() - 1)];
}

// ->Apply(withPercentiles) adds _p50 and _p99 rows to --benchmark_repetitions runs.
inline void withPercentiles(benchmark::internal::Benchmark* b) {
  b->ComputeStatistics("p50", [](const std::vector<double>& v) {
     return percentile(v, 0.50);
   })->ComputeStatistics("p99", [](const std::vector<double>& v) { return percentile(v, 0.99); });
}

// Runs fn(i) once per iteration with i cycling through [0, cases).
template <class Fn>
void cycleCases(benchmark::State& state, std::size_t cases, Fn&& fn) {
  std::size_t i = 0;
  for (auto _ : state) {
    fn(i);
    i = (i + 1) % cases;
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace aramis::bench
