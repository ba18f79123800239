#!/usr/bin/env bash
# Screenshot of kme check's findings in kme-editor (offline, the bundled Nao's body model):
#  - docs/screenshots/editor-findings.png: tools/safety-demo.kmotion open, its pose 2 (the arms
#    crossed into each other) selected: the pose rows with findings marked, the findings' bars over
#    the Curves, the colliding bodies red in the 3D view.
#   xvfb-run -a -s "-screen 0 1600x1000x24" tools/safety-screenshots.sh [BUILD_DIR] [ROW_Y]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${1:-$ROOT/build}/bin"
ROW_Y="${2:-287}"  # pose 2's row in the pose table at the right (1600x1000)
OUT="$ROOT/docs/screenshots"
TMP="$(mktemp -d)"
PID=""
cleanup() {
  [ -n "$PID" ] && kill "$PID" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$TMP"
}
trap cleanup EXIT
[ -n "${DISPLAY:-}" ] || { echo "run me under xvfb-run (see the top of this file)" >&2; exit 2; }
export HOME="$TMP"  # fresh settings: the default layout

"$BIN/kme-editor" "$ROOT/tools/safety-demo.kmotion" > "$TMP/editor.out" 2>&1 &
PID=$!
sleep 6
if [ -n "$ROW_Y" ]; then
  xdotool mousemove 1150 "$ROW_Y" click 1   # pose 2's row: its pose in the sliders and the 3D view
  sleep 3
fi
import -window root "$OUT/editor-findings.png"
echo "wrote $OUT/editor-findings.png"
