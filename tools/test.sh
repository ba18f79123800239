#!/usr/bin/env bash
# Install what is missing, build, and run every test (unit, integration, simulation).
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
ensure_packages
build_all
log "running the tests"
cd "$KME_BUILD"
ctest --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
