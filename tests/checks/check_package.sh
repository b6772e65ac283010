#!/usr/bin/env bash
# Package check (ctest "package", label "checks"): what `cmake --install` places, and a tool of one's own built on
# it with find_package(aramis) (docs/install.md).
#   check_package.sh REPO_ROOT BUILD_DIR
# 1. The prefix holds the programs, the models and shaders in share/aramis, the headers, the layer libraries and
#    the CMake package.
# 2. An installed aramis-cli reads the models of its own prefix (dataDir(): <exe>/../share/aramis).
# 3. tests/package configures against the prefix alone and builds: one tool on aramis::model, one on aramis::core.
# 4. Both run: a shipped robot loads from the package's ARAMIS_DATA_DIR and FK(IK) returns the pose; an SQLite
#    store opens with the schema applied.
set -euo pipefail

root="$(cd "${1:?usage: check_package.sh REPO_ROOT BUILD_DIR}" && pwd)"
build="$(cd "${2:?usage: check_package.sh REPO_ROOT BUILD_DIR}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
fail() {
  echo "package: $*" >&2
  exit 1
}

cmake --install "$build" --prefix "$prefix" >"$work/install.log" || {
  cat "$work/install.log" >&2
  fail "cmake --install $build failed"
}
for f in bin/aramis-cli bin/aramis-simrobot bin/synth-demo share/aramis/models/robots/melfa6sl.json \
  share/aramis/models/tasks share/aramis/shaders/vobs_kernel.glsl include/aramis/kinematics/frame.hpp \
  include/aramis/concurrency lib/libaramis_kinematics.a lib/libaramis_control.a lib/cmake/aramis/aramisConfig.cmake \
  lib/cmake/aramis/aramisTargets.cmake; do
  [[ -e "$prefix/$f" ]] || fail "the install lacks $f (in $prefix)"
done

# 2: an unknown robot names the file it looked for, which lies in the prefix.
set +e
message="$(env -u ARAMIS_DATA_DIR "$prefix/bin/aramis-cli" ik --robot no-such-robot --in /dev/null --out "$work/j.csv" 2>&1)"
set -e
[[ "$message" == *"$prefix/share/aramis/models/robots/no-such-robot.json"* ]] ||
  fail "the installed aramis-cli does not look in its prefix's share/aramis: $message"

# 3, 4: a consumer project that sees only the prefix.
cmake -S "$root/tests/package" -B "$work/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF >"$work/configure.log" 2>&1 || {
  cat "$work/configure.log" >&2
  fail "find_package(aramis) against $prefix failed"
}
cmake --build "$work/consumer" >"$work/build.log" 2>&1 || {
  tail -40 "$work/build.log" >&2
  fail "the consumer project does not build against the installed package"
}
out="$(ARAMIS_DATA_DIR="$prefix/share/aramis" "$work/consumer/robot_roundtrip" melfa6sl)" ||
  fail "robot_roundtrip: $out"
[[ "$out" == "data $prefix/share/aramis "* ]] || fail "robot_roundtrip did not read the package's data: $out"
out="$("$work/consumer/store_roundtrip" "$work/store.sqlite")" || fail "store_roundtrip: $out"
[[ "$out" == *"package data $prefix/share/aramis"* ]] || fail "the package's ARAMIS_DATA_DIR is not its own: $out"
echo "package: install layout complete, installed aramis-cli reads $prefix/share/aramis, find_package(aramis) builds" \
  "and runs tools on aramis::model and aramis::core ($out)"
