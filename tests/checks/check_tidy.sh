#!/usr/bin/env bash
# clang-tidy check (ctest "tidy", label "checks"): .clang-tidy's checks, all errors, over src/**/*.cpp and tools/**/*.cpp
# (one run per unity batch where the build compiles them in batches).
#   check_tidy.sh REPO_ROOT BUILD_DIR
# Uses BUILD_DIR/compile_commands.json; a source that this configuration does not compile (view and gui when
# ARAMIS_BUILD_GUI=OFF) is skipped and named. Files run in parallel (ARAMIS_TIDY_JOBS, default nproc).
set -euo pipefail

root="$(cd "${1:?usage: check_tidy.sh REPO_ROOT BUILD_DIR}" && pwd)"
build="$(cd "${2:?usage: check_tidy.sh REPO_ROOT BUILD_DIR}" && pwd)"
CLANG_TIDY="${CLANG_TIDY:-clang-tidy}"
jobs="${ARAMIS_TIDY_JOBS:-$(nproc)}"
db="$build/compile_commands.json"

command -v "$CLANG_TIDY" >/dev/null || {
  echo "tidy: $CLANG_TIDY not found (tools/dev.sh deps installs it)" >&2
  exit 1
}
[[ -f "$db" ]] || {
  echo "tidy: $db missing (CMAKE_EXPORT_COMPILE_COMMANDS is on in CMakeLists.txt; configure first)" >&2
  exit 1
}

cd "$root"
# What to run clang-tidy on: the project's own sources (src/**/*.cpp, tools/**/*.cpp). A unity build
# (ARAMIS_UNITY_BUILD, the default of tools/dev.sh) compiles them in batches, build/.../unity_N_cxx.cxx, each
# including up to 8 sources: tidy then runs once per batch, parsing the shared headers once, and reports what it
# finds in each included source through the header filter below. A source compiled on its own is run alone.
mapfile -t entries < <(sed -n 's/^ *"file": "\(.*\)",\{0,1\}$/\1/p' "$db" | sort -u)
declare -A covered=()
units=()
for e in "${entries[@]}"; do
  case "$e" in
    "$root"/src/*/*.cpp | "$root"/tools/*/*.cpp)
      units+=("$e")
      covered["${e#"$root"/}"]=1
      ;;
    */unity_*_cxx.cxx)
      own=0
      while read -r inc; do
        rel="${inc#"$root"/}"
        case "$rel" in
          src/*/*.cpp | tools/*/*.cpp)
            covered["$rel"]=1
            own=1
            ;;
        esac
      done < <(sed -n 's/^#include "\(.*\)"$/\1/p' "$e")
      ((own)) && units+=("$e")
      ;;
  esac
done
skipped=()
total=0
shopt -s globstar
for f in src/**/*.cpp tools/**/*.cpp; do
  [[ -e "$f" ]] || continue
  total=$((total + 1))
  [[ -n "${covered[$f]:-}" ]] || skipped+=("$f")
done
((${#skipped[@]} == 0)) || echo "tidy: not compiled in this configuration, skipped: ${skipped[*]}"
if ((${#units[@]} == 0)); then
  echo "tidy: no sources to check" >&2
  exit 1
fi
# Diagnostics in the project's own files only (sources included by a batch, and include/aramis, which the layers
# reach through BUILD_DIR/layer-include, docs/architecture.md "Layers and targets"), never in the
# build tree's generated files (moc output, the batches themselves, whose only content is #include lines).
header_filter="^($root/(include/aramis|src|tools)|$build/layer-include)/"
files=("${units[@]}")

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
export CLANG_TIDY build logs header_filter root
# One clang-tidy per file; its output is kept only when it fails. Compiler warnings stay with g++ (-Werror there);
# clang may not know every g++ warning flag in compile_commands.json.
# shellcheck disable=SC2016 # the script is expanded by the inner bash
printf '%s\0' "${files[@]}" | xargs -0 -P "$jobs" -n 1 bash -c '
  log="$logs/$(tr / _ <<<"$1").log"
  # bugprone-suspicious-include would flag the batches themselves, which include .cpp files by design.
  if ! "$CLANG_TIDY" -p "$build" --config-file="$root/.clang-tidy" --quiet --header-filter="$header_filter" \
    --checks=-bugprone-suspicious-include \
    --extra-arg=-Wno-unknown-warning-option "$1" >"$log" 2>&1; then
    echo "$1" >>"$logs/failed"
  fi' tidy-one

if [[ -s "$logs/failed" ]]; then
  while read -r f; do
    echo "---- clang-tidy: ${f#"$root"/}"
    grep -v -e '^[0-9]* warnings\? generated\.$' -e '^Suppressed [0-9]* warnings' \
      -e '^Use -header-filter=' -e '^Error while processing' \
      "$logs/$(tr / _ <<<"$f").log" || true
  done <"$logs/failed"
  echo "tidy: $(wc -l <"$logs/failed") of ${#files[@]} files have clang-tidy errors" >&2
  exit 1
fi
echo "tidy: $((total - ${#skipped[@]})) of $total sources clean (${#files[@]} clang-tidy runs)"
