#!/usr/bin/env bash
# Endoscope view through the real binary (ctest "gui_endoscope_screenshot*", label "gui"): start the application
# with the default simulated set-up and --view VIEW, let it write the view's picture, check it.
#   run_endoscope_screenshot_test.sh ARAMIS CHECKER VIEW OUT.png WIDTH HEIGHT
# Uses $DISPLAY when set (ctest run inside xvfb-run -a), else starts its own Xvfb.
set -euo pipefail
aramis="$1" checker="$2" view="$3" out="$4" width="$5" height="$6"

if [[ -z "${DISPLAY:-}" ]]; then
  command -v xvfb-run >/dev/null || { echo "gui test: no DISPLAY and no xvfb-run" >&2; exit 1; }
  exec xvfb-run -a -s "-screen 0 1280x1024x24" "$0" "$@"
fi

rm -f "$out"
"$aramis" --view "$view" --screenshot "$out" --quit-after 2
[[ -s "$out" ]] || { echo "gui test: $out was not written" >&2; exit 1; }
"$checker" "$out" "$width" "$height" endoscope
