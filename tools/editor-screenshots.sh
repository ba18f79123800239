#!/usr/bin/env bash
# Screenshots of kme-editor on the simulated Nao (MuJoCo) behind kme-server:
#  - docs/screenshots/editor.png: the back stand-up playing at 1600x1000 on the Nao laid on its
#    back (the README's picture), and editor-1280x800.png the same on a laptop's screen;
#  - editor-curves.png and the Curves dock alone, editor-curves-dock.png: the smooth wave open, the
#    playhead clicked into the wave (the robot goes there at the ease-in speed) and the mouse
#    resting on the stretched segment (its tool tip names the limiting joint).
#   xvfb-run -a -s "-screen 0 1920x1080x24" tools/editor-screenshots.sh [BUILD_DIR]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${1:-$ROOT/build}/bin"
OUT="$ROOT/docs/screenshots"
TMP="$(mktemp -d)"
PIDS=()
cleanup() {
  for p in "${PIDS[@]}"; do kill "$p" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$TMP"
}
trap cleanup EXIT
# a fresh user: no layout or couplings kept from earlier sessions
export HOME="$TMP/home"
[ -n "${DISPLAY:-}" ] || { echo "run me under xvfb-run (see the top of this file)" >&2; exit 2; }

"$BIN/kme-server" --robot nao-rc --backend sim --port 50870 > "$TMP/srv.out" 2> "$TMP/srv.err" &
PIDS+=($!)
for _ in $(seq 50); do grep -q '^listening on' "$TMP/srv.out" 2>/dev/null && break; sleep 0.1; done
address="$(sed -n 's/^listening on //p' "$TMP/srv.out" | head -1)"
[ -n "$address" ] || { cat "$TMP/srv.err" >&2; exit 1; }

# the window's size as it first opens (Qt's -geometry): the editor lays itself out for it; the
# simulated Nao lies on its back first (kme sim lay), so the stand-up stands it up
shoot() {  # WIDTHxHEIGHT OUT
  "$BIN/kme" sim lay face-up --server "$address" > /dev/null
  sleep 1.5
  "$BIN/kme-editor" "$ROOT/data/motions/stand-up-from-back.kmotion" --connect "$address" -geometry "$1+0+0" > "$TMP/editor.out" 2>&1 &
  local pid=$!
  sleep 6
  local window
  window="$(xdotool search --name 'KME Motion Editor' | head -1)"
  xdotool windowactivate --sync "$window" 2>/dev/null || true
  xdotool windowfocus "$window" 2>/dev/null || true
  xdotool key --window "$window" F5   # Play
  sleep 5
  import -window root -crop "$1+0+0" +repage "$2"
  kill "$pid"
  wait "$pid" 2>/dev/null || true
}
shoot 1600x1000 "$OUT/editor.png"
shoot 1280x800 "$OUT/editor-1280x800.png"
shoot 1920x1080 "$OUT/editor-1920x1080.png"

"$BIN/kme-editor" "$ROOT/data/motions/wave-smooth.kmotion" --connect "$address" -geometry 1600x1000+0+0 > "$TMP/editor.out" 2>&1 &
PIDS+=($!)
sleep 5
# the curves view fills the bottom of the 1600x1000 window: its pose ruler is at y 685, 0 s (pose
# 1, after its ease-in block) at x 588 and 3.99 s at x 1559; the pose blocks' kind lines at y 906
x_of() { python3 -c "print(round(588 + $1 * 243.4))"; }
xdotool mousemove "$(x_of 1.42)" 685 click 1
sleep 3
xdotool mousemove "$(x_of 0.3)" 906
sleep 2.5
import -window root -crop 1600x1000+0+0 +repage "$OUT/editor-curves.png"
convert "$OUT/editor-curves.png" -crop 1600x330+0+640 +repage "$OUT/editor-curves-dock.png"
echo "wrote $OUT/editor.png, editor-1280x800.png, editor-1920x1080.png, editor-curves.png and editor-curves-dock.png"
