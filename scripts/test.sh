#!/usr/bin/env bash
# Installs what atmoglobe needs (Debian 12), builds it with its tests, and runs the whole suite
# headless: GL tests on EGL, window tests on a private Xvfb display. Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
phase=$SECONDS
atmo_install_missing
atmo_build
echo "test.sh: dependencies and build took $((SECONDS - phase)) s"

atmo_display

cd "$ATMO_BUILD"
phase=$SECONDS
ctest --output-on-failure --parallel "$(nproc)" --timeout 600
echo "test.sh: the tests took $((SECONDS - phase)) s"
phase=$SECONDS

# A short, seeded run of each fuzz target (docs/RELIABILITY.md, "Fuzzing"): the same inputs
# every time, about 40 s of runs in all; the long campaign is scripts/fuzz.sh on its own. Built
# at -O1 with line tables only, in their own folder: 30 s less to build than RelWithDebInfo,
# the runs as fast (measured, session 34), the reports still with file and line.
export ATMO_FUZZ_BUILD="$ATMO_ROOT/build-fuzz-ci" FUZZ_CFLAGS="-O1 -gline-tables-only"
FUZZ_SEED=1 FUZZ_TARGETS="classic_header json gltf" "$ATMO_ROOT/scripts/fuzz.sh" 50000
FUZZ_SEED=1 FUZZ_TARGETS="isabel_raw" "$ATMO_ROOT/scripts/fuzz.sh" 10000
FUZZ_SEED=1 FUZZ_TARGETS="netcdf" "$ATMO_ROOT/scripts/fuzz.sh" 250
FUZZ_SEED=1 FUZZ_TARGETS="netcdf_classic" "$ATMO_ROOT/scripts/fuzz.sh" 10000
echo "test.sh: the fuzz targets' short runs took $((SECONDS - phase)) s"
