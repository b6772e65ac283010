#!/usr/bin/env bash
# ARAMIS developer entry point: one command to set up, build, run and test.
#
#   tools/dev.sh deps          install the Debian packages in tools/debian-packages.txt that are missing
#   tools/dev.sh build         deps + configure build/ (RelWithDebInfo, Ninja) + build
#   tools/dev.sh run [ARGS]    deps + build + start the GUI (build/src/gui/aramis ARGS); headless under xvfb-run
#   tools/dev.sh test          deps + the ASan+UBSan build of everything (build-asan/) and the whole suite there
#                              (ctest), the TSan build of the threaded layers and their tests, then the fuzz targets
#                              for a bounded time
#   tools/dev.sh format        apply clang-format to all project C++ files
#   tools/dev.sh help          this text
#
# Environment (all optional): ARAMIS_BUILD_DIR (default build), ARAMIS_ASAN_BUILD_DIR (default build-asan),
# ARAMIS_TSAN_BUILD_DIR (default build-tsan), ARAMIS_FUZZ_BUILD_DIR (default build-fuzz), ARAMIS_FUZZ_SECONDS
# (default 10 per fuzz target), ARAMIS_JOBS (default nproc).
# Nothing outside this repository is used except Debian packages.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

PACKAGES_FILE="$ROOT/tools/debian-packages.txt"
BUILD_DIR="${ARAMIS_BUILD_DIR:-build}"
ASAN_BUILD_DIR="${ARAMIS_ASAN_BUILD_DIR:-build-asan}"
TSAN_BUILD_DIR="${ARAMIS_TSAN_BUILD_DIR:-build-tsan}"
JOBS="${ARAMIS_JOBS:-$(nproc)}"
XVFB_SCREEN="-screen 0 1280x1024x24"

log() { printf '==> %s\n' "$*" >&2; }
die() {
  printf 'dev.sh: %s\n' "$*" >&2
  exit 1
}

usage() {
  sed -n '2,/^# Nothing outside/p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
}

# ---------------------------------------------------------------------------------------------------------------
# deps
# ---------------------------------------------------------------------------------------------------------------
package_list() {
  sed -e 's/#.*//' -e 's/[[:space:]]//g' "$PACKAGES_FILE" | grep -v '^$'
}

missing_packages() {
  local -a wanted
  mapfile -t wanted < <(package_list)
  # One dpkg-query for all packages; unknown ones print nothing (error to /dev/null).
  local installed
  installed="$(dpkg-query -W -f='${Package} ${Status}\n' "${wanted[@]}" 2>/dev/null |
    awk '$2 == "install" && $4 == "installed" { print $1 }' || true)"
  local p
  for p in "${wanted[@]}"; do
    grep -qxF "$p" <<<"$installed" || printf '%s\n' "$p"
  done
}

cmd_deps() {
  local -a missing
  mapfile -t missing < <(missing_packages)
  if ((${#missing[@]} == 0)); then
    log "deps: all $(package_list | wc -l) Debian packages present"
    return 0
  fi
  log "deps: installing ${missing[*]}"
  local -a sudo=()
  if ((EUID != 0)); then
    command -v sudo >/dev/null || die "need root (or sudo) to install: ${missing[*]}"
    sudo=(sudo)
  fi
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
  mapfile -t missing < <(missing_packages)
  ((${#missing[@]} == 0)) || die "deps: still missing after apt-get: ${missing[*]}"
}

# ---------------------------------------------------------------------------------------------------------------
# configure + build
# ---------------------------------------------------------------------------------------------------------------
# configure DIR [cmake -D options...]: (re)configure DIR with Ninja; a cache made by another generator is dropped.
configure() {
  local dir="$1"
  shift
  if [[ -f "$dir/CMakeCache.txt" ]] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
    log "configure: $dir was made by another generator; starting it afresh"
    rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
  fi
  cmake -S "$ROOT" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@"
}

build_dir() {
  cmake --build "$1" -j "$JOBS"
}

# -O2 with line tables only (-g1): stack traces and profiles keep file:line, and the build takes about a quarter
# less compile time than with full debug information (configure your own tree with -g to step through locals).
MAIN_FLAGS="-O2 -g1 -DNDEBUG"

# Unity batches of eight sources (ARAMIS_UNITY_BUILD): one compiler run parses the Eigen, Qt, gtest and standard
# headers once per batch; clang-tidy (tests/checks/check_tidy.sh) then runs once per batch too.
configure_main() {
  configure "$BUILD_DIR" -DARAMIS_SANITIZE= -DARAMIS_BUILD_GUI=ON -DARAMIS_BUILD_BENCHMARKS=ON -DARAMIS_BUILD_TESTS=ON \
    -DARAMIS_UNITY_BUILD=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$MAIN_FLAGS"
}

cmd_build() {
  cmd_deps
  configure_main
  build_dir "$BUILD_DIR"
}

# ---------------------------------------------------------------------------------------------------------------
# run
# ---------------------------------------------------------------------------------------------------------------
cmd_run() {
  cmd_build
  local app="$BUILD_DIR/src/gui/aramis"
  [[ -x "$app" ]] || die "run: $app was not built (is ARAMIS_BUILD_GUI on and src/gui present?)"
  if [[ -z "${DISPLAY:-}" ]]; then
    log "run: no DISPLAY set; running ARAMIS headless under xvfb-run -a"
    COIN_GLXGLUE_NO_PBUFFERS="${COIN_GLXGLUE_NO_PBUFFERS:-1}" exec xvfb-run -a -s "$XVFB_SCREEN" "$app" "$@"
  fi
  exec "$app" "$@"
}

# ---------------------------------------------------------------------------------------------------------------
# test: stages with a summary
# ---------------------------------------------------------------------------------------------------------------
declare -a SUMMARY=()
FAILED=0

# stage NAME FUNCTION [ARGS...]: run FUNCTION in a subshell with errexit, record its result and duration in
# SUMMARY and its exit status in STAGE_RC. It always returns 0: errexit is ignored in a function called from a
# condition (if, ||, &&), so it must be called as a plain command and STAGE_RC tested afterwards.
STAGE_RC=0
stage() {
  local name="$1"
  shift
  local start=$SECONDS rc
  log "stage $name"
  set +e
  (
    set -e
    "$@"
  )
  rc=$?
  set -e
  local secs=$((SECONDS - start))
  if ((rc == 0)); then
    SUMMARY+=("$(printf '%-12s passed  %5ds' "$name" "$secs")")
  else
    SUMMARY+=("$(printf '%-12s FAILED  %5ds (exit %d)' "$name" "$secs" "$rc")")
    FAILED=1
  fi
  STAGE_RC=$rc
}

skip_stage() {
  SUMMARY+=("$(printf '%-12s skipped        (%s)' "$1" "$2")")
  FAILED=1
}

# The test command builds the product once, instrumented: build-asan/ holds everything (the layers, the GUI, the
# tools, the benchmarks and every test program) compiled with AddressSanitizer and UndefinedBehaviorSanitizer, and
# the whole suite runs there, each test once. An uninstrumented build would only run the same tests without the
# sanitizers' checks; leaving it out halves the test command's build time (docs/testing.md "Build time").
# -Og: GCC's optimisation for debugging, which for this code base runs as fast as -O1 (the tests that compute the
# most in their own code: the OBB check against FCL 7.0 s at -Og, 6.6 s at -O1; the camera-follow test 8.2 s
# against 7.4 s) and compiles in a quarter to 40% less time (a skill batch 46.8 s of CPU against 62.6 s; a batch of
# the skill-apply tests 24.7 s against 39.5 s, most of it UBSan's instrumentation), docs/testing.md "Build time".
# -g1 (line tables) is all a sanitizer report needs for file:line in its stack traces, and compiles about a
# quarter faster than full debug information.
# ThreadSanitizer keeps -O1: at -Og every memory access it checks stays in memory, and the threaded tests ran 2-7
# times slower (the knot on the skill pedal 76.7 s against 19.0 s; the tsan-ctest stage 212 s against 118 s).
SANITIZER_FLAGS="-Og -g1 -DNDEBUG"
SANITIZER_CMAKE=(-DARAMIS_UNITY_BUILD=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="$SANITIZER_FLAGS")
TSAN_CMAKE=(-DARAMIS_UNITY_BUILD=ON -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG")

stage_build() {
  configure "$ASAN_BUILD_DIR" -DARAMIS_SANITIZE=address -DARAMIS_BUILD_GUI=ON -DARAMIS_BUILD_BENCHMARKS=ON \
    -DARAMIS_BUILD_TESTS=ON "${SANITIZER_CMAKE[@]}"
  build_dir "$ASAN_BUILD_DIR"
}

# The whole suite under ASan+UBSan, in two runs: every test but the GUI's with leak checks, then the GUI tests
# (label gui) on one Xvfb server without them. Coin, Qt's D-Bus link and Mesa keep allocations for the process's
# life (Coin's type system, GL caches and dlopen handles; more than 40 reports per test, all inside those
# libraries), and a suppression on those libraries would also hide a leak of ours made in a Coin or Qt callback;
# the GUI tests keep every other check of both sanitizers. tools/lsan.supp: fontconfig's cache, kept likewise.
SANITIZER_ENV=(ASAN_OPTIONS="detect_leaks=1:abort_on_error=1" UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  LSAN_OPTIONS="suppressions=$ROOT/tools/lsan.supp:print_suppressions=0")

stage_ctest() {
  local status=0
  env "${SANITIZER_ENV[@]}" \
    ctest --test-dir "$ASAN_BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" -LE '^gui$' 2>&1 |
    tee "$ASAN_BUILD_DIR/ctest.log" || status=1
  env "${SANITIZER_ENV[@]}" ASAN_OPTIONS="detect_leaks=0:abort_on_error=1" \
    COIN_GLXGLUE_NO_PBUFFERS="${COIN_GLXGLUE_NO_PBUFFERS:-1}" xvfb-run -a -s "$XVFB_SCREEN" \
    ctest --test-dir "$ASAN_BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" -L '^gui$' 2>&1 |
    tee "$ASAN_BUILD_DIR/ctest-gui.log" || status=1
  return "$status"
}

# ThreadSanitizer stage: the ControlUnit's real-time threads and their lock-free exchange (docs/control.md).
# Only the threaded layers' tests and the processes they start are built (target aramis_threaded_tests in
# tests/CMakeLists.txt); the other test programs stay unbuilt and their labels are not selected.
stage_tsan_build() {
  configure "$TSAN_BUILD_DIR" -DARAMIS_SANITIZE=thread -DARAMIS_BUILD_GUI=OFF -DARAMIS_BUILD_BENCHMARKS=OFF \
    -DARAMIS_BUILD_TESTS=ON "${TSAN_CMAKE[@]}"
  cmake --build "$TSAN_BUILD_DIR" -j "$JOBS" --target aramis_threaded_tests
}

stage_tsan_ctest() {
  # The layers with threads: lock-free exchange, recorder, robot links and ControlUnit, devices, teleoperation.
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1" \
    ctest --test-dir "$TSAN_BUILD_DIR" --output-on-failure --no-tests=error -j "$JOBS" \
    -L '^(concurrency|storage|hal|control|devices|teleop)$' -LE '^checks$|^slow$' 2>&1 |
    tee "$TSAN_BUILD_DIR/ctest.log"
}

# libFuzzer targets of every reader (tests/fuzz), built with clang, ASan and UBSan, each run for a bounded time on
# its seed corpus in tests/data/fuzz (docs/testing.md "Fuzzing").
FUZZ_BUILD_DIR="${ARAMIS_FUZZ_BUILD_DIR:-build-fuzz}"
FUZZ_SECONDS="${ARAMIS_FUZZ_SECONDS:-10}"

stage_fuzz() {
  "$ROOT/tests/fuzz/run_fuzz.sh" "$ROOT" "$FUZZ_BUILD_DIR" "$FUZZ_SECONDS"
}

# While the ASan suite runs, the TSan and fuzz builds run beside it in the idle scheduling class (chrt --idle): they
# get only the CPU time the tests leave (the suite keeps about a fifth of two cores idle, waiting on sockets,
# timers and child processes), and a test that becomes runnable takes its core back at once. The tsan-build and
# fuzz stages afterwards then find little or nothing left to build; if the idle build failed they build again in
# the foreground and report the error there.
IDLE_BUILD_PID=""
start_idle_builds() {
  command -v chrt >/dev/null || return 0
  log "tsan and fuzz builds start beside the suite, in the idle scheduling class ($ASAN_BUILD_DIR/idle-builds.log)"
  (
    chrt --idle -p 0 "$BASHPID" >/dev/null
    stage_tsan_build && "$ROOT/tests/fuzz/run_fuzz.sh" "$ROOT" "$FUZZ_BUILD_DIR" --build-only
  ) >"$ASAN_BUILD_DIR/idle-builds.log" 2>&1 &
  IDLE_BUILD_PID=$!
  trap '[[ -z "$IDLE_BUILD_PID" ]] || kill "$IDLE_BUILD_PID" 2>/dev/null || true' EXIT
}

wait_idle_builds() {
  [[ -n "$IDLE_BUILD_PID" ]] || return 0
  wait "$IDLE_BUILD_PID" || log "the idle build failed; tsan-build and fuzz build in the foreground"
  IDLE_BUILD_PID=""
}

print_summary() {
  printf '\n==== tools/dev.sh test summary ====\n'
  printf '%s\n' "${SUMMARY[@]}"
  if ((FAILED)); then
    printf 'RESULT: FAILED\n'
  else
    printf 'RESULT: all stages passed\n'
  fi
}

# Adds up ctest's "N% tests passed, F tests failed out of T" over the logs of this run's ctest stages.
test_counts() {
  local passed=0 failed=0 log line t f
  for log in "$@"; do
    [[ -f "$log" ]] || continue
    line="$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -n 1 || true)"
    [[ -n "$line" ]] || continue
    f="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<<"$line")"
    t="$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\2/' <<<"$line")"
    passed=$((passed + t - f))
    failed=$((failed + f))
  done
  printf 'tests: %d passed, %d failed\n' "$passed" "$failed"
}

cmd_test() {
  local start=$SECONDS
  rm -f "$ASAN_BUILD_DIR/ctest.log" "$ASAN_BUILD_DIR/ctest-gui.log" "$TSAN_BUILD_DIR/ctest.log"
  stage deps cmd_deps
  if ((STAGE_RC != 0)); then
    print_summary
    exit 1
  fi
  stage build stage_build
  if ((STAGE_RC == 0)); then
    start_idle_builds
    stage ctest stage_ctest
  else
    skip_stage ctest "build failed"
  fi
  wait_idle_builds
  stage tsan-build stage_tsan_build
  if ((STAGE_RC == 0)); then stage tsan-ctest stage_tsan_ctest; else skip_stage tsan-ctest "tsan-build failed"; fi
  stage fuzz stage_fuzz
  print_summary
  printf 'total %ds\n' "$((SECONDS - start))"
  test_counts "$ASAN_BUILD_DIR/ctest.log" "$ASAN_BUILD_DIR/ctest-gui.log" "$TSAN_BUILD_DIR/ctest.log"
  ((FAILED == 0))
}

# ---------------------------------------------------------------------------------------------------------------
# format
# ---------------------------------------------------------------------------------------------------------------
cmd_format() {
  command -v clang-format >/dev/null || cmd_deps
  exec "$ROOT/tests/checks/check_format.sh" --fix
}

# ---------------------------------------------------------------------------------------------------------------
main() {
  local cmd="${1:-help}"
  (($# > 0)) && shift
  case "$cmd" in
    deps) cmd_deps ;;
    build) cmd_build ;;
    run) cmd_run "$@" ;;
    test) cmd_test ;;
    format) cmd_format ;;
    help | -h | --help) usage ;;
    *)
      usage >&2
      die "unknown command '$cmd'"
      ;;
  esac
}

main "$@"
