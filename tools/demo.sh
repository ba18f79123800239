#!/usr/bin/env bash
# Install what is missing, build, start the simulated Nao and open the editor on a bundled motion.
# Without a display it says so and runs the same story headless with the kme command line tool.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
ensure_packages
build_all

bin="$KME_BUILD/bin"
motions="$KME_ROOT/data/motions"
out="$(mktemp -d)"
server_pid=""
cleanup() {
  [ -n "$server_pid" ] && kill "$server_pid" 2>/dev/null && wait "$server_pid" 2>/dev/null
  rm -rf "$out"
}
trap cleanup EXIT
run() { printf '\n\033[1m$ %s\033[0m\n' "$*"; "$@"; }

have_display() { [ -n "${DISPLAY:-}" ] && { command -v xdpyinfo >/dev/null || return 0; xdpyinfo >/dev/null 2>&1; }; }

# the simulated Nao: MuJoCo physics behind kme-server, on the first free port from 50000
view=()
have_display && "$bin/kme-server" --help 2>/dev/null | grep -q -- '--view' && view=(--view)
log "starting the simulated Nao: kme-server --robot nao-rc --backend sim ${view[*]}"
"$bin/kme-server" --robot nao-rc --backend sim "${view[@]}" > "$out/server.out" 2> "$out/server.log" &
server_pid=$!
for _ in $(seq 50); do grep -q '^listening on' "$out/server.out" 2>/dev/null && break; sleep 0.1; done
address="$(sed -n 's/^listening on //p' "$out/server.out" | head -1)"
[ -n "$address" ] || { cat "$out/server.log" >&2; log "the server did not start"; exit 1; }
log "kme-server is listening on $address"

if have_display && [ -x "$bin/kme-editor" ]; then
  log "opening the editor on wave.kmotion, connected to the simulated Nao (close it to end the demo)"
  "$bin/kme-editor" "$motions/wave.kmotion" --connect "$address"
  exit 0
fi

log "no display (DISPLAY is not set or not reachable): running the headless demo instead"
run "$bin/kme" robots
run "$bin/kme" info "$motions/wave.kmotion"
run "$bin/kme" check "$motions/wave.kmotion" || true
run "$bin/kme" play "$motions/wave.kmotion" --server "$address"
run "$bin/kme" capture --server "$address"
run "$bin/kme" convert "$motions/wave.kmotion" "$out/wave-left.kme" --mirror
run "$bin/kme" play "$out/wave-left.kme" --server "$address" --time-scale 0.67
run "$bin/kme" sensors --server "$address"
run "$bin/kme" stiffness off --chain LArm --server "$address"
sleep 1
run "$bin/kme" capture --server "$address" --json
run "$bin/kme" stiffness on --server "$address"
run "$bin/kme-example-controller" "$out/wave-left.kme" 1.0
