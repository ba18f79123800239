#!/usr/bin/env bash
# The whole suite under load: runs ctest ROUNDS times in a row (default 3) in the normal build
# while BURNERS processes (default 4) burn a CPU each beside it, so a test that races the clock
# fails here rather than now and then on CI. Builds first (as tools/test.sh does); the exit status
# is ctest's first failure. Usage: tools/stress-test.sh [ROUNDS] [BURNERS] [ctest args...]
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
rounds="${1:-3}"
burners="${2:-4}"
shift $(( $# > 2 ? 2 : $# ))
ensure_packages
build_all
# the burners: busy loops in subshells, killed however this script ends
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done; }
trap cleanup EXIT
for _ in $(seq 1 "$burners"); do
  ( while :; do :; done ) &
  pids+=($!)
done
cd "$KME_BUILD"
for r in $(seq 1 "$rounds"); do
  log "round $r of $rounds with $burners CPU burners beside the suite"
  if ! ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"; then
    log "round $r failed under load"
    exit 1
  fi
done
log "$rounds rounds passed with $burners CPU burners"
