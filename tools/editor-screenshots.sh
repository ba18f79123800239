#!/usr/bin/env bash
# Screenshots of kme-editor on the simulated Nao (MuJoCo) behind kme-server:
#  - docs/screenshots/editor.png: the wave playing (the README's picture);
#  - editor-curves.png and the Curves dock alone, editor-curves-dock.png: the smooth wave open, the
#    playhead clicked into the wave (the robot goes there at the ease-in speed) and the mouse
#    resting on the stretched segment (its tool tip names the limiting joint).
#   xvfb-run -a -s "-screen 0 1600x1000x24" tools/editor-screenshots.sh [BUILD_DIR]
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

"$BIN/kme-server" --robot nao-rc --backend sim --port 50870 > "$TMP/srv.out" 2> "$TMP/srv.err" &
PIDS+=($!)
for _ in $(seq 50); do grep -q '^listening on' "$TMP/srv.out" 2>/dev/null && break; sleep 0.1; done
address="$(sed -n 's/^listening on //p' "$TMP/srv.out" | head -1)"
[ -n "$address" ] || { cat "$TMP/srv.err" >&2; exit 1; }

"$BIN/kme-editor" "$ROOT/data/motions/wave.kmotion" --connect "$address" > "$TMP/editor.out" 2>&1 &
PIDS+=($!)
sleep 5
xdotool mousemove 435 483 click 1   # ▶ Play
sleep 2.2
import -window root "$OUT/editor.png"
kill "${PIDS[1]}"
wait "${PIDS[1]}" 2>/dev/null || true

"$BIN/kme-editor" "$ROOT/data/motions/wave-smooth.kmotion" --connect "$address" > "$TMP/editor.out" 2>&1 &
PIDS+=($!)
sleep 5
# the curves view fills the bottom of the 1600x1000 window: its ruler is at y 777, 0 s at x 343
# and 4 s at x 1556 (the motion lasts 3.99 s, fitted with 2 % on each side)
x_of() { python3 -c "print(round(343 + ($1 + 0.0798) / 4.1492 * 1217))"; }
xdotool mousemove "$(x_of 1.42)" 777 click 1
sleep 3
xdotool mousemove "$(x_of 0.3)" 860
sleep 2.5
import -window root "$OUT/editor-curves.png"
convert "$OUT/editor-curves.png" -crop 1600x300+0+682 +repage "$OUT/editor-curves-dock.png"
echo "wrote $OUT/editor.png, editor-curves.png and editor-curves-dock.png"
