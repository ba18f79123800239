#!/usr/bin/env bash
# Install what is missing, build, and run every test (unit, integration, simulation).
# A skipped test is a failure: every clone must run every test (their inputs are in testing/data).
# --sanitize: the same with everything built with ASan and UBSan in build-sanitize/ (CMake option
# KME_SANITIZE; benchmarks not built); a sanitizer report from any program a test ran is a failure
# too. docs/fuzzing.md has what it costs.
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
sanitize=0
if [ "${1:-}" = "--sanitize" ]; then
  sanitize=1
  shift
  KME_BUILD="${KME_SANITIZE_BUILD:-$KME_ROOT/build-sanitize}"
  # the benchmarks are not tests: not built here (their figures come from the optimised build)
  KME_CMAKE_ARGS+=(-DKME_SANITIZE=ON -DKME_BUILD_BENCH=OFF)
fi
ensure_packages
build_all
log "running the tests$([ "$sanitize" = 1 ] && echo " under ASan and UBSan")"
cd "$KME_BUILD"
status=0
if [ "$sanitize" = 1 ]; then
  # every sanitized program (tests, and the servers and tools they start) reports into one folder
  reports="$KME_BUILD/sanitizer-reports"
  rm -rf "$reports" && mkdir -p "$reports"
  # (not strict_string_checks: it reports strndup of length-counted X11 strings in libxkbcommon)
  export ASAN_OPTIONS="log_path=$reports/asan:detect_leaks=1:detect_stack_use_after_return=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
  export UBSAN_OPTIONS="log_path=$reports/ubsan:print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
  export LSAN_OPTIONS="suppressions=$KME_ROOT/tools/lsan-suppressions.txt:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
fi
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@" || status=$?
if [ "$sanitize" = 1 ] && [ -n "$(ls -A "$reports" 2>/dev/null)" ]; then
  log "sanitizer reports (each is a failure):"
  for r in "$reports"/*; do echo "--- $r" >&2; head -40 "$r" >&2; done
  [ "$status" -eq 0 ] && status=1
fi
# GoogleTest prints "[  SKIPPED ] Suite.Name", Qt Test "SKIP   : Class::function()"
skipped=$(grep -E '^\[  SKIPPED \] [A-Za-z_]|^SKIP   : ' Testing/Temporary/LastTest.log 2>/dev/null | sort -u || true)
if [ -n "$skipped" ]; then
  log "these tests were skipped, which counts as a failure:"
  printf '%s\n' "$skipped" >&2
  [ "$status" -eq 0 ] && status=1
fi
exit "$status"
