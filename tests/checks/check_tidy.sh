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
tidy_args=(--quiet --checks=-bugprone-suspicious-include --extra-arg=-Wno-unknown-warning-option)

# The cache (docs/testing.md "The clang-tidy cache"): a unit is skipped when the key of its exact input (the
# preprocessed unit, its flags, the tools' versions, .clang-tidy and these arguments; tidy_cache.py) was found
# clean before, here (the local cache) or in the list committed beside this script (tidy-clean.txt, written by
# ARAMIS_TIDY_RECORD=1 after a clean run). ARAMIS_TIDY_CACHE=off runs every unit.
cache="${ARAMIS_TIDY_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/aramis/tidy}"
committed="$root/tests/checks/tidy-clean.txt"
files=()
declare -A key_of=()
cached=0
if [[ "$cache" == off ]]; then
  files=("${units[@]}")
else
  mkdir -p "$cache"
  clang_cxx="${CLANG_CXX:-clang++}"
  salt="$({
    "$CLANG_TIDY" --version
    "$clang_cxx" --version
    cat "$root/.clang-tidy"
    printf '%s\n' "${tidy_args[@]}" "^(@ROOT@/(include/aramis|src|tools)|@BUILD@/layer-include)/"
  } 2>&1 | sha256sum | cut -d' ' -f1)"
  declare -A known=()
  if [[ -f "$committed" ]]; then
    while read -r k _; do known["$k"]=1; done <"$committed"
  fi
  while read -r k unit; do
    key_of["$unit"]="$k"
    if [[ "$k" != - && (-n "${known[$k]:-}" || -e "$cache/$k") ]]; then
      cached=$((cached + 1))
    else
      files+=("$unit")
    fi
  done < <(CLANG_CXX="$clang_cxx" python3 "$root/tests/checks/tidy_cache.py" keys "$root" "$build" "$salt" "${units[@]}")
fi

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
export CLANG_TIDY build logs header_filter root
# One clang-tidy per file (the last argument; the ones before it are tidy_args); its output is kept only when it
# fails. Compiler warnings stay with g++ (-Werror there); clang may not know every g++ warning flag in
# compile_commands.json. bugprone-suspicious-include is off because it would flag the batches themselves, which
# include .cpp files by design.
# shellcheck disable=SC2016 # the script is expanded by the inner bash
((${#files[@]} == 0)) || printf '%s\0' "${files[@]}" | xargs -0 -P "$jobs" -n 1 bash -c '
  unit="${*: -1}"
  log="$logs/$(tr / _ <<<"$unit").log"
  if ! "$CLANG_TIDY" -p "$build" --config-file="$root/.clang-tidy" --header-filter="$header_filter" \
    "${@:1:$#-1}" "$unit" >"$log" 2>&1; then
    echo "$unit" >>"$logs/failed"
  fi' tidy-one "${tidy_args[@]}"

# Clean units enter the local cache, failed ones never do.
if [[ "$cache" != off ]]; then
  declare -A failed_unit=()
  if [[ -f "$logs/failed" ]]; then
    while read -r f; do failed_unit["$f"]=1; done <"$logs/failed"
  fi
  for f in "${files[@]}"; do
    k="${key_of[$f]:--}"
    [[ "$k" == - || -n "${failed_unit[$f]:-}" ]] || : >"$cache/$k"
  done
fi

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

# ARAMIS_TIDY_RECORD=1: the committed list becomes this configuration's keys, all clean now (stale ones go).
if [[ "${ARAMIS_TIDY_RECORD:-0}" == 1 && "$cache" != off ]]; then
  for f in "${units[@]}"; do
    k="${key_of[$f]:--}"
    [[ "$k" == - ]] || printf '%s %s\n' "$k" "${f#"$build"/}"
  done | sed "s|^\([0-9a-f]* \)$root/|\1|" | sort -k2 >"$committed"
  echo "tidy: recorded $(wc -l <"$committed") clean keys in ${committed#"$root"/}"
fi
echo "tidy: $((total - ${#skipped[@]})) of $total sources clean (${#files[@]} clang-tidy runs, $cached units unchanged" \
  "since a clean run)"
