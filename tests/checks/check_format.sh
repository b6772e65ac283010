#!/usr/bin/env bash
# Formatting check (ctest "format", label "checks"): clang-format --dry-run --Werror over every project C++ file.
#   check_format.sh [--fix] [REPO_ROOT]     --fix rewrites the files instead (tools/dev.sh format)
set -euo pipefail

fix=0
if [[ "${1:-}" == "--fix" ]]; then
  fix=1
  shift
fi
root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
cd "$root"

CLANG_FORMAT="${CLANG_FORMAT:-clang-format}"
command -v "$CLANG_FORMAT" >/dev/null || {
  echo "check_format: $CLANG_FORMAT not found (tools/dev.sh deps installs it)" >&2
  exit 1
}

# Project sources only: the four source folders, never build trees or third-party code.
mapfile -d '' files < <(find src include tests tools -type f \
  \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.cc' \) -print0 2>/dev/null | sort -z)
if ((${#files[@]} == 0)); then
  echo "check_format: no C++ files found under $root" >&2
  exit 1
fi

if ((fix)); then
  printf '%s\0' "${files[@]}" | xargs -0 -P "$(nproc)" -n 16 "$CLANG_FORMAT" -i --style=file
  echo "format: clang-format applied to ${#files[@]} files"
  exit 0
fi

# One process (it takes well under a second), so that the diagnostics of different files do not interleave.
if "$CLANG_FORMAT" --dry-run --Werror --style=file "${files[@]}"; then
  echo "format: ${#files[@]} files clean"
else
  echo "format: files above are not clang-formatted; run tools/dev.sh format" >&2
  exit 1
fi
