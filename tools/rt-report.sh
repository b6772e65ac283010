#!/usr/bin/env bash
# Loop-period report (docs/benchmarks.md, "Real-time loops"): the ControlUnit's robot and PHANToM loop periods
# from `aramis-cli rt-bench` on the default simulated set-up, beside cyclictest (rt-tests) wake-up latencies
# measured by this same script on the same machine, one after the other.
#   tools/rt-report.sh [--seconds 60]        (ARAMIS_BUILD_DIR selects the build, default build)
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${ARAMIS_BUILD_DIR:-$ROOT/build}"
SECONDS_RUN=60
while (($# > 0)); do
  case "$1" in
    --seconds) SECONDS_RUN="$2"; shift 2 ;;
    -h | --help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "rt-report.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
CLI="$BUILD/src/cli/aramis-cli"
[[ -x "$CLI" ]] || { echo "rt-report.sh: $CLI not built (cmake --build $BUILD --target aramis-cli aramis-simrobot)" >&2; exit 2; }
command -v cyclictest >/dev/null || { echo "rt-report.sh: cyclictest missing (tools/dev.sh deps installs rt-tests)" >&2; exit 2; }

echo "== machine: $(nproc) CPUs, $(uname -sr), $(date -u +%Y-%m-%dT%H:%MZ)"
echo "== aramis-cli rt-bench --seconds $SECONDS_RUN (robot threads every 3 ms, PHANToM threads every 1 ms)"
"$CLI" rt-bench --seconds "$SECONDS_RUN" 2>/dev/null

echo "== cyclictest: one SCHED_FIFO 80 thread, 1000 us interval, $SECONDS_RUN s, memory locked (wake-up latency, us)"
hist="$(mktemp)"
trap 'rm -f "$hist"' EXIT
cyclictest -m -q -p 80 -t 1 -i 1000 -D "$SECONDS_RUN" -h 20000 >"$hist" 2>&1 || true
awk '
  /^[0-9]+[ \t]+[0-9]+/ { lat[n] = $1 + 0; cnt[n] = $2 + 0; total += $2; n++ }
  /# Max Latencies/ { max = $4 + 0 }
  /# Histogram Overflows/ { over = $4 + 0 }
  END {
    if (total == 0) { print "cyclictest produced no histogram (not permitted here?)"; exit }
    seen = 0; p50 = -1; p99 = -1
    for (i = 0; i < n; i++) {
      seen += cnt[i]
      if (p50 < 0 && seen >= 0.50 * total) p50 = lat[i]
      if (p99 < 0 && seen >= 0.99 * total) p99 = lat[i]
    }
    printf "{\"cyclictest_latency_us\":{\"p50\":%d,\"p99\":%d,\"max\":%d},\"samples\":%d,\"overflows\":%d}\n", p50, p99, max, total, over
  }' "$hist"
