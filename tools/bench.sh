#!/usr/bin/env bash
# Re-runs every benchmark into docs/benchmarks.md (and docs/standups.md): each `bench*` target of
# the build in turn, one after the other (they measure the machine: never two at once). Every
# section then names the commit it measured. Run on a quiet machine; the load is in each section.
#   tools/bench.sh [--list] [TARGET...]     (default: every bench target; BUILD=build)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${BUILD:-$ROOT/build}"
[ -f "$BUILD/CMakeCache.txt" ] || { echo "bench.sh: no build in $BUILD (tools/test.sh makes one)" >&2; exit 2; }
mapfile -t all < <(cmake --build "$BUILD" --target help | awk '$1 == "..." && $2 ~ /^bench(-[a-z-]+)?$/ { print $2 }' | sort -u)
if [ "${1:-}" = "--list" ]; then printf '%s\n' "${all[@]}"; exit 0; fi
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=("${all[@]}")
failed=()
for t in "${targets[@]}"; do
  echo "bench.sh: $t"
  cmake --build "$BUILD" --target "$t" || failed+=("$t")
done
if [ ${#failed[@]} -gt 0 ]; then echo "bench.sh: failed: ${failed[*]}" >&2; exit 1; fi
echo "bench.sh: ${#targets[@]} benchmark targets ran; see docs/benchmarks.md"
