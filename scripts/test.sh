#!/usr/bin/env bash
# Installs what atmoglobe needs (Debian 12), builds it with its tests, and runs the whole suite
# headless: GL tests on EGL, window tests on a private Xvfb display. Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build

atmo_display

cd "$ATMO_BUILD"
ctest --output-on-failure --parallel "$(nproc)" --timeout 600

# A short, seeded run of each fuzz target (docs/RELIABILITY.md, "Fuzzing"): the same inputs
# every time, about a minute in all; the long campaign is scripts/fuzz.sh on its own.
FUZZ_SEED=1 FUZZ_TARGETS="classic_header json gltf" "$ATMO_ROOT/scripts/fuzz.sh" 100000
FUZZ_SEED=1 FUZZ_TARGETS="isabel_raw" "$ATMO_ROOT/scripts/fuzz.sh" 10000
FUZZ_SEED=1 FUZZ_TARGETS="netcdf" "$ATMO_ROOT/scripts/fuzz.sh" 500
FUZZ_SEED=1 FUZZ_TARGETS="netcdf_classic" "$ATMO_ROOT/scripts/fuzz.sh" 20000
