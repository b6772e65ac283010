#!/usr/bin/env bash
# Runs every benchmark binary of the build with repetitions and prints the
# p50/p99 rows (statistics over repetitions), as quoted in docs/benchmarks.md.
#   tools/bench.sh [BUILD_DIR] [REPETITIONS]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${1:-$ROOT/build}"
REPS="${2:-20}"
mapfile -t benches < <(find "$BUILD/tests" -type f -executable -name '*_bench' | sort)
((${#benches[@]})) || { echo "bench.sh: no *_bench binaries under $BUILD/tests (build first)" >&2; exit 1; }
echo "# $(date -u +%FT%TZ) $(uname -m), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
for b in "${benches[@]}"; do
  echo "## $(basename "$b")"
  "$b" --benchmark_repetitions="$REPS" --benchmark_report_aggregates_only=true 2>/dev/null | grep -E '_(p50|p99) '
done
