#!/usr/bin/env bash
# GUI smoke test (ctest "gui_screenshot", label "gui"): start the application with
# the default simulated set-up, let it write a screenshot, check the picture.
#   run_screenshot_test.sh ARAMIS CHECKER OUT.png WIDTH HEIGHT
# Uses $DISPLAY when set (ctest run inside xvfb-run -a), else starts its own Xvfb.
set -euo pipefail
aramis="$1" checker="$2" out="$3" width="$4" height="$5"

if [[ -z "${DISPLAY:-}" ]]; then
  command -v xvfb-run >/dev/null || { echo "gui test: no DISPLAY and no xvfb-run" >&2; exit 1; }
  exec xvfb-run -a -s "-screen 0 1280x1024x24" "$0" "$@"
fi

rm -f "$out"
"$aramis" --screenshot "$out" --quit-after 2
[[ -s "$out" ]] || { echo "gui test: $out was not written" >&2; exit 1; }
"$checker" "$out" "$width" "$height"
