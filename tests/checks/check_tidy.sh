#!/usr/bin/env bash
# clang-tidy check (ctest "tidy", label "checks"): .clang-tidy's checks, all errors, over src/*/*.cpp and tools/*/*.cpp.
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
files=()
skipped=()
for f in src/*/*.cpp tools/*/*.cpp; do
  [[ -e "$f" ]] || continue
  if grep -qF "\"file\": \"$root/$f\"" "$db"; then
    files+=("$root/$f")
  else
    skipped+=("$f")
  fi
done
((${#skipped[@]} == 0)) || echo "tidy: not compiled in this configuration, skipped: ${skipped[*]}"
if ((${#files[@]} == 0)); then
  echo "tidy: no sources to check" >&2
  exit 1
fi

logs="$(mktemp -d)"
trap 'rm -rf "$logs"' EXIT
export CLANG_TIDY build logs
# One clang-tidy per file; its output is kept only when it fails. Compiler warnings stay with g++ (-Werror there);
# clang may not know every g++ warning flag in compile_commands.json.
# shellcheck disable=SC2016 # the script is expanded by the inner bash
printf '%s\0' "${files[@]}" | xargs -0 -P "$jobs" -n 1 bash -c '
  log="$logs/$(basename "$1").log"
  if ! "$CLANG_TIDY" -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option "$1" >"$log" 2>&1; then
    echo "$1" >>"$logs/failed"
  fi' tidy-one

if [[ -s "$logs/failed" ]]; then
  while read -r f; do
    echo "---- clang-tidy: ${f#"$root"/}"
    grep -v -e '^[0-9]* warnings\? generated\.$' -e '^Suppressed [0-9]* warnings' \
      -e '^Use -header-filter=' -e '^Error while processing' "$logs/$(basename "$f").log" || true
  done <"$logs/failed"
  echo "tidy: $(wc -l <"$logs/failed") of ${#files[@]} files have clang-tidy errors" >&2
  exit 1
fi
echo "tidy: ${#files[@]} files clean"
