#!/usr/bin/env bash
# tools/fuzz.sh [TARGET|all] [SECONDS]: build the libFuzzer targets of fuzz/ with clang-14 (ASan and
# UBSan) in build-fuzz/ and run TARGET (default: all of them, one after the other) for SECONDS each
# (default 30), starting from the seeds in fuzz/corpus/<target>. New inputs go to
# build-fuzz/corpus/<target>, a crash to build-fuzz/artifacts/<target>/ (replay it with
# build/bin/fuzz_<target> FILE, and copy it to fuzz/corpus/<target>/ once fixed). Prints one line
# of figures per target; exits 1 when any target crashed. KME_FUZZ_JOBS=N builds with N jobs.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

all_targets=(kme executor playhead kmotion csv pos webots mof bhuman-keyframes play_motion2 robotis pypot choregraphe-py choregraphe qianim fcp robot_xml urdf protocol servo lola)
target="${1:-all}"
seconds="${2:-30}"
if [ "$target" = all ]; then targets=("${all_targets[@]}"); else targets=("$target"); fi
for t in "${targets[@]}"; do
  if [ ! -d "$KME_ROOT/fuzz/corpus/$t" ]; then
    echo "kme: tools/fuzz.sh: unknown target '$t' (one of: ${all_targets[*]}, all)" >&2
    exit 2
  fi
done
case "$seconds" in '' | *[!0-9]*) echo "kme: tools/fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;; esac

ensure_packages
build="${KME_FUZZ_BUILD:-$KME_ROOT/build-fuzz}"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
log "building the fuzz targets in $build (clang-14, libFuzzer, ASan, UBSan)"
cmake -S "$KME_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
  -DKME_FUZZ=ON -DKME_BUILD_TESTS=OFF -DKME_BUILD_BENCH=OFF "${launcher[@]}" >/dev/null
cmake --build "$build" -j"${KME_FUZZ_JOBS:-$(nproc 2>/dev/null || echo 2)}" \
  --target $(printf 'fuzz_%s ' "${targets[@]}") >/dev/null

status=0
for t in "${targets[@]}"; do
  work="$build/corpus/$t" artifacts="$build/artifacts/$t/" out="$build/fuzz-$t.log"
  mkdir -p "$work" "$artifacts"
  log "fuzzing $t for ${seconds} s"
  # -timeout: an input taking longer than 10 s is a hang; -rss_limit_mb: more than 2 GiB is a leak
  # or an amplification (the parsers bound their memory well below that)
  rc=0
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
    "$build/bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$work" "$KME_ROOT/fuzz/corpus/$t" >"$out" 2>&1 || rc=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out" | tail -1)
  corpus=$(find "$work" -type f | wc -l)
  crashes=$(find "$artifacts" -type f | wc -l)
  printf 'fuzz %-10s %6s s  %10s executions  corpus %5s  crashes %s  (exit %s)\n' \
    "$t" "$seconds" "${runs:-?}" "$corpus" "$crashes" "$rc"
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    status=1
    log "$t: see $out and $artifacts"
    grep -m5 -E 'ERROR|SUMMARY|broken promise|runtime error' "$out" >&2 || true
  fi
done
exit "$status"
