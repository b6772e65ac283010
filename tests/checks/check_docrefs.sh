#!/usr/bin/env bash
# Documentation references check (ctest "docrefs", label "checks"): docs/ is the complete contract
# (docs/contracts.md), so what the sources cite must be in the repository.
#   check_docrefs.sh [REPO_ROOT]
# Scans src, include, tests, tools, shaders, models, sql, docs and README.md for
#   1. a path docs/<name>.md (optionally followed by a quoted section title): the file must exist, and a quoted
#      title right after it must be part of a heading of that file;
#   2. any mention of the specification files kept outside the repository (the former interface, hardware,
#      design and task notes, or their folder): the doc under docs/ that carries the contract is cited instead.
# Each violation is printed as FILE:LINE: text.
set -euo pipefail

root="${1:-$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
cd "$root"
scan=(src include tests tools shaders models sql docs README.md)
fail=0

# 2. Outside specification files. The pattern is spelt with classes so that this script does not match itself.
outside='(^|[^A-Za-z0-9_/-])(formats|hardware|design|knot-task)[.]md|shared[/]spec'
if hits="$(grep -rnIE "$outside" "${scan[@]}" 2>/dev/null)"; then
  echo "docrefs: cites a specification file outside the repository (cite the doc under docs/, docs/contracts.md):" >&2
  sed 's/^/  /' <<<"$hits" >&2
  fail=1
fi

# 1. docs/<name>.md paths, with an optional "title" right after them (FILE:LINE:MATCH from grep), resolved in one awk
# pass: each cited file's headings are read once.
refs="$(grep -rnIoE '(^|[^A-Za-z0-9_./-])docs/[A-Za-z0-9_./-]+[.]md( \\?"[^"\\]+\\?")?' "${scan[@]}" 2>/dev/null || true)"
missing="$(awk '
  function load(path,   line, n) {
    if (path in loaded) return loaded[path]
    n = 0
    while ((getline line < path) > 0) {
      if (line ~ /^#+ /) { sub(/^#+ +/, "", line); heads[path, ++n] = line }
    }
    close(path)
    nheads[path] = n
    loaded[path] = (n > 0 || (system("test -f \"" path "\"") == 0)) ? 1 : 0
    return loaded[path]
  }
  function has_heading(path, title,   i) {
    for (i = 1; i <= nheads[path]; i++) if (index(heads[path, i], title) > 0) return 1
    return 0
  }
  {
    where = $0; sub(/:.*/, "", where)
    rest = substr($0, length(where) + 2); line = rest; sub(/:.*/, "", line)
    text = substr(rest, length(line) + 2); text = substr(text, index(text, "docs/"))
    path = substr(text, 1, index(text, ".md") + 2)
    title = ""
    q = index(text, "\"")
    if (q > 0) { title = substr(text, q + 1); sub(/\\?".*/, "", title); sub(/\\$/, "", title) }
    if (!load(path)) print "  " where ":" line ": " path " does not exist"
    else if (title != "" && !has_heading(path, title)) print "  " where ":" line ": " path " has no heading with \"" title "\""
  }' <<<"$refs")"
if [[ -n "$missing" ]]; then
  echo "docrefs: references to docs that are not there:" >&2
  printf '%s\n' "$missing" >&2
  fail=1
fi
exit "$fail"
