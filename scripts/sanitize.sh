#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UBSan (docs/RELIABILITY.md, "Sanitizers"): every
# project target is built with -fsanitize=address,undefined (the ATMO_ASAN option) in its own
# build folder, and ctest runs every test as scripts/test.sh does (GL tests on EGL, window tests
# on a private Xvfb display). A sanitizer report fails the test that made it: UBSan and ASan stop
# at their first report, LeakSanitizer reports at exit. Third-party libraries' own leaks are
# suppressed by tests/sanitize/lsan.supp, which says why for each.
#
#   scripts/sanitize.sh              build and run the whole suite
#   scripts/sanitize.sh -R REGEX     only the tests matching (ctest's -R)
#
# On this project's 2-core machine: 20.6 minutes of build and 997 s of tests with nothing else
# running (session 15; session 14: about 25 minutes and 876 s while other work shared it):
# too long for CI
# (scripts/test.sh runs the readers' tests under the sanitizers instead, test_data_asan).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing

build=${ATMO_ASAN_BUILD:-$ATMO_ROOT/build-asan}
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$ATMO_ROOT" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DATMO_ASAN=ON >/dev/null
fi
cmake --build "$build" --parallel "$(nproc)"

atmo_display
# dlclose does nothing (tests/sanitize/keep_modules.c), so leaks inside a GL driver that is
# unloaded at exit keep its module's name and its suppression applies. The preload comes before
# ASan's runtime in the library list, hence verify_asan_link_order=0.
keep=$build/keep_modules.so
cc -shared -fPIC -O2 -o "$keep" "$ATMO_ROOT/tests/sanitize/keep_modules.c"
export LD_PRELOAD=$keep
# Under ASan the process's resident memory is its own plus the shadow and the quarantine: the
# viewer's base alone measures ~0.9 GB, and the default 1.5 GB budget would refuse the full
# grid. Tests that check the budget set their own.
export ATMOGLOBE_MEMORY_BUDGET_BYTES=${ATMOGLOBE_MEMORY_BUDGET_BYTES:-8000000000}
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:strict_string_checks=1:check_initialization_order=1:verify_asan_link_order=0:quarantine_size_mb=64"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$ATMO_ROOT/tests/sanitize/lsan.supp:print_suppressions=0"
cd "$build"
# Tests that set their own ASAN_OPTIONS (test_data_asan's allocator_may_return_null) keep them.
# One case runs outside ctest: under ctest LeakSanitizer's own tracer thread crashes (signal 11
# inside the sanitizer runtime, "LeakSanitizer has encountered a fatal error") when that
# process exits, every time here; run directly, with the same arguments, folder and
# environment, it passes with leak checking (docs/RELIABILITY.md, "Sanitizers").
alone="WRF hard cases against the reference"
status=0
ctest --output-on-failure --parallel "$(nproc)" --timeout 1800 -E "^$alone" "$@" || status=$?
if [ $# -eq 0 ]; then
  (cd tests && ./test_volume "$alone*") || status=$?
fi
exit $status
