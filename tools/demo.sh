#!/usr/bin/env bash
# Install what is missing, build, and show kme at work on the bundled robots and motions.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
ensure_packages
build_all
kme="$KME_BUILD/bin/kme"
motions="$KME_ROOT/data/motions"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
run() { printf '\n\033[1m$ %s\033[0m\n' "$*"; "$@"; }

run "$kme" robots
run "$kme" info "$motions/wave.kmotion"
run "$kme" check "$motions/wave.kmotion" || true
run "$kme" convert "$motions/wave.kmotion" "$out/wave-left.kme" --mirror
run head -c 300 "$out/wave-left.kme"; echo
run "$kme" convert "$motions/wave.kmotion" "$out/wave-slow.csv" --scale 2
run "$kme" info "$out/wave-slow.csv"
run "$KME_BUILD/bin/kme-example-controller" "$out/wave-left.kme" 1.0
run "$KME_BUILD/bin/kme-sim-check" --seconds 3
