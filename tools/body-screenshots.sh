#!/usr/bin/env bash
# Screenshots of kme-editor's 3D view (docs/screenshots/editor-3d*.png): the editor connected to the
# simulated Nao, a selected pose solid over the live robot's ghost, a Cartesian drag of the left
# hand (xdotool drives the mouse), and the fall alert.
#   xvfb-run -a -s "-screen 0 1600x1000x24" tools/body-screenshots.sh [BUILD_DIR]
# Needs xdotool and imagemagick (tools/debian-packages.txt).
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
[ -n "${DISPLAY:-}" ] || { echo "run me under xvfb-run (see the top of this file)" >&2; exit 2; }
PORT=50893
shot() { import -window root "$OUT/$1"; echo "wrote $OUT/$1"; }
kme() { "$BIN/kme" "$@" --server "127.0.0.1:$PORT" > /dev/null; }

"$BIN/kme-server" --robot nao-rc --backend sim --port $PORT > "$TMP/srv.out" 2> "$TMP/srv.err" &
PIDS+=($!)
sleep 1.5
"$BIN/kme-editor" "$ROOT/data/motions/squat.kmotion" --connect "127.0.0.1:$PORT" > "$TMP/editor.out" 2>&1 &
PIDS+=($!)
sleep 5
WID=$(xdotool search --name "KME Motion Editor" | head -1)
xdotool windowmove "$WID" 0 0 windowsize "$WID" 1600 1000
sleep 1

# 1. the pose "squat down" selected: it shows in the sliders and solid in 3D (not sent), the
#    standing robot is the blue ghost; the table's Margin column
xdotool mousemove 420 604 click 1
sleep 0.5
xdotool mousemove 1477 54 click 1   # the 3/4 view
sleep 1.5
shot editor-3d.png

# 2. a Cartesian drag of the left hand (on the right of the picture, from the front): up and
#    forward, feet and CoM kept; the screenshot is taken while the mouse still holds it
xdotool mousemove 420 582 click 1    # the first pose, "stand", in the sliders
sleep 0.5
xdotool mousemove 1354 54 click 1    # the front view
sleep 1.5
[ -n "${FIND_HAND:-}" ] && { shot find-hand.png; exit 0; }
xdotool mousemove "${HAND_X:-1544}" "${HAND_Y:-406}" mousedown 1
for i in $(seq 1 10); do
  xdotool mousemove_relative -- 3 -5
  sleep 0.05
done
sleep 1
shot editor-3d-drag.png
xdotool mouseup 1
sleep 1

# 3. limp, it falls: the alert, the ghost lying where the robot is
kme stiffness off --take-control
sleep 4
shot editor-3d-fell.png
