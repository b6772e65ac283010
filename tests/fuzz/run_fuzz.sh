#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (tests/fuzz/CMakeLists.txt) and runs each for SECONDS on its corpus in
# tests/data/fuzz/<target> (the seeds; new inputs found in a run go to a scratch copy, not into the repository).
#   run_fuzz.sh REPO_ROOT BUILD_DIR SECONDS
#   run_fuzz.sh REPO_ROOT BUILD_DIR --build-only    (tools/dev.sh test builds beside the suite, runs later)
# A crash, a sanitizer report, a leak or a timeout (5 s per input) fails the run and keeps the input under
# BUILD_DIR/findings/ with the fuzzer's log.
set -euo pipefail
root="$(cd "${1:?usage: run_fuzz.sh REPO_ROOT BUILD_DIR SECONDS}" && pwd)"
build="${2:?}"
seconds="${3:?}"
command -v clang++ >/dev/null || {
  echo "fuzz: clang++ not found (tools/dev.sh deps installs it)" >&2
  exit 1
}
cmake -S "$root/tests/fuzz" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE= >/dev/null
cmake --build "$build" -j "${ARAMIS_JOBS:-$(nproc)}"
[[ "$seconds" != --build-only ]] || exit 0
mkdir -p "$build/findings"
status=0
for target in json csv protocols; do
  scratch="$build/corpus/$target"
  rm -rf "$scratch"
  mkdir -p "$scratch"
  cp "$root/tests/data/fuzz/$target"/* "$scratch/"
  log="$build/findings/$target.log"
  if ASAN_OPTIONS="detect_leaks=1:abort_on_error=0" UBSAN_OPTIONS="print_stacktrace=1" \
    "$build/fuzz_$target" -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -max_len=65536 \
      -artifact_prefix="$build/findings/$target-" -print_final_stats=1 "$scratch" >"$log" 2>&1; then
    echo "fuzz_$target: $(grep -E '^stat::number_of_executed_units' "$log" | awk '{print $2}') inputs in ${seconds} s, no finding"
  else
    echo "fuzz_$target: FINDING (log and input under $build/findings/)" >&2
    tail -n 40 "$log" >&2
    status=1
  fi
done
exit "$status"
