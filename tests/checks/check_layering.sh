#!/usr/bin/env bash
# Layering check (ctest "layering", label "checks"): models and algorithms never include Qt widgets or Coin.
#   check_layering.sh REPO_ROOT [CORE_PROBE_EXECUTABLE]
# Rules (docs/architecture.md "Layers and targets"):
#   1. src/ and include/aramis/ outside the view and gui folders include no Qt and no Coin (Inventor) header.
#   2. Only src/view, include/aramis/view and src/gui include Coin (Inventor/...) headers.
#   3. Only src/gui includes Qt widget headers (QtWidgets, any header of the QtWidgets module) or SoQt (Inventor/Qt/).
#   4. An executable that links only aramis_core needs no Qt GUI/Widgets/OpenGL, Coin or SoQt shared library.
# Each violation is printed as FILE:LINE: text.
set -euo pipefail

root="$(cd "${1:?usage: check_layering.sh REPO_ROOT [CORE_PROBE]}" && pwd)"
probe="${2:-}"
cd "$root"
fail=0

violation() {
  echo "layering: $1" >&2
  # shellcheck disable=SC2001 # indent every line of a multi-line list
  sed 's/^/  /' <<<"$2" >&2
  fail=1
}

# All #include lines of the product sources as FILE:LINE:TEXT.
include_lines() {
  grep -rnE --include='*.cpp' --include='*.hpp' --include='*.h' --include='*.cc' \
    '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]' src include 2>/dev/null || true
}
not_in_folders() { # drop lines whose file is in one of the folders given as a regex alternation
  grep -vE "^($1)/" || true
}

all="$(include_lines)"

# Rule 1: headless code.
hits="$(not_in_folders 'src/view|src/gui|include/aramis/view|include/aramis/gui' <<<"$all" |
  grep -E '#[[:space:]]*include[[:space:]]*[<"](Q|Inventor)|QtWidgets|Inventor/' || true)"
[[ -z "$hits" ]] || violation "Qt or Coin included outside the view and gui layers (models and algorithms stay headless):" "$hits"

# Rule 2: Coin only in view and gui.
hits="$(grep -E '[<"/]Inventor/' <<<"$all" | not_in_folders 'src/view|include/aramis/view|src/gui' || true)"
[[ -z "$hits" ]] || violation "Coin (Inventor/) headers outside src/view, include/aramis/view and src/gui:" "$hits"

# Rule 3: Qt widgets and SoQt only in the GUI application.
widget_re='QtWidgets|Inventor/Qt/'
qt_include="$(pkg-config --variable=includedir Qt5Widgets 2>/dev/null || true)"
if [[ -n "$qt_include" && -d "$qt_include/QtWidgets" ]]; then
  # Every class header of the QtWidgets module (QWidget, QApplication, QMainWindow, ...).
  names="$(find "$qt_include/QtWidgets" -maxdepth 1 -type f -name 'Q*' ! -name '*.h' -printf '%f\n' | paste -sd'|')"
  [[ -z "$names" ]] || widget_re="$widget_re|[<\"]($names)[>\"]"
else
  widget_re="$widget_re|[<\"](QWidget|QApplication|QMainWindow|QDialog|QLabel|QPushButton|QMenuBar|QStatusBar)[>\"]"
fi
hits="$(grep -E "$widget_re" <<<"$all" | not_in_folders 'src/gui' || true)"
[[ -z "$hits" ]] || violation "Qt widget or SoQt headers outside src/gui:" "$hits"

# Rule 4: what an aramis_core-only executable links.
if [[ -n "$probe" ]]; then
  if [[ ! -x "$probe" ]]; then
    violation "core probe executable missing:" "$probe"
  else
    libs="$(ldd "$probe")"
    hits="$(grep -E 'libQt5(Widgets|Gui|OpenGL)|libCoin|libSoQt|libGL\.' <<<"$libs" || true)"
    [[ -z "$hits" ]] || violation "an executable linking only aramis_core pulls in GUI libraries (ldd $probe):" "$hits"
  fi
fi

if ((fail)); then
  exit 1
fi
echo "layering: headless core, Coin only in view/gui, Qt widgets only in gui${probe:+, core links no GUI library}"
