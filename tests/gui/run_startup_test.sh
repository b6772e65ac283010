#!/usr/bin/env bash
# Start-up time of the application (ctest "gui_startup", label "gui"): the real binary with the default
# simulated set-up (simulated robot controllers started, the ControlUnit streaming), quit as soon as the
# window is up. Records the application's own "ready in" figure and the wall time of the whole run
# (start, ready, quit: an upper bound of the start-up) in OUT.json; fails when the set-up did not come
# up live or the wall time exceeds the acceptance bound (10 s on a fresh machine).
#   run_startup_test.sh ARAMIS OUT.json
set -euo pipefail
aramis="$1" out="$2"

if [[ -z "${DISPLAY:-}" ]]; then
  command -v xvfb-run >/dev/null || { echo "gui test: no DISPLAY and no xvfb-run" >&2; exit 1; }
  exec xvfb-run -a -s "-screen 0 1280x1024x24" "$0" "$@"
fi

log="$(mktemp)"
trap 'rm -f "$log"' EXIT
t0=$(date +%s%N)
"$aramis" --quit-after 0 2>"$log"
t1=$(date +%s%N)
cat "$log" >&2
wall_ms=$(((t1 - t0) / 1000000))
ready=$(sed -n 's/^aramis: ready in \([0-9.]*\) s (\(.*\))$/\1/p' "$log")
status=$(sed -n 's/^aramis: ready in [0-9.]* s (\(.*\))$/\1/p' "$log")
[[ -n "$ready" ]] || { echo "gui test: no 'ready in' line" >&2; exit 1; }
printf '{"ready_s": %s, "wall_ms": %d, "status": "%s"}\n' "$ready" "$wall_ms" "$status" | tee "$out"
[[ "$status" == streaming* ]] || { echo "gui test: the simulated set-up did not stream: $status" >&2; exit 1; }
((wall_ms < 10000)) || { echo "gui test: start-up and quit took $wall_ms ms (acceptance: under 10 s)" >&2; exit 1; }
