#!/usr/bin/env bash
# Installs what atmoglobe needs (Debian 12), builds it with its tests, and runs the whole suite
# headless: GL tests on EGL, window tests on a private Xvfb display. Exits non-zero on any failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build

xvfb_pid=""
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true; }
trap cleanup EXIT
if [ -z "${DISPLAY:-}" ]; then
  # A display number nobody uses, so parallel runs and a user's X server are left alone.
  for n in $(seq 90 140); do
    [ -e "/tmp/.X$n-lock" ] || [ -e "/tmp/.X11-unix/X$n" ] || { display=":$n"; break; }
  done
  Xvfb "$display" -screen 0 1280x720x24 -nolisten tcp >/dev/null 2>&1 &
  xvfb_pid=$!
  for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X${display#:}" ] && break; sleep 0.1; done
  export DISPLAY=$display
fi

cd "$ATMO_BUILD"
ctest --output-on-failure --parallel "$(nproc)" --timeout 600

# A short, seeded run of each fuzz target (docs/RELIABILITY.md, "Fuzzing"): the same inputs
# every time, about a minute in all; the long campaign is scripts/fuzz.sh on its own.
FUZZ_SEED=1 FUZZ_TARGETS="classic_header json" "$ATMO_ROOT/scripts/fuzz.sh" 100000
FUZZ_SEED=1 FUZZ_TARGETS="isabel_raw" "$ATMO_ROOT/scripts/fuzz.sh" 10000
FUZZ_SEED=1 FUZZ_TARGETS="netcdf" "$ATMO_ROOT/scripts/fuzz.sh" 500
