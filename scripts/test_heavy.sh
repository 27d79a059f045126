#!/usr/bin/env bash
# The checks too long for CI's 20 minutes, run on their own (docs/RELIABILITY.md, "Heavier
# checks"): the stability sweep at every exaggeration the benchmark sweeps (CI draws k = 1 and
# 1000 of them). Builds as scripts/test.sh does, runs GL tests on EGL.
#
#   scripts/test_heavy.sh
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build
atmo_display
cd "$ATMO_BUILD"
start=$SECONDS
ATMOGLOBE_STABILITY_FULL=1 ctest --output-on-failure --timeout 1800 -R "stability sweep: every exaggeration"
echo "test_heavy: the full stability sweep passed in $((SECONDS - start)) s"
