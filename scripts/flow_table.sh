#!/usr/bin/env bash
# The integrator's error against its step and cost on the analytic flows (tests/flow/test_trace.cpp,
# "the integrator's error against its step"), into docs/bench/flow_integrator.csv.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake --build "$build" --target test_flow -j2 >/dev/null
ATMOGLOBE_FLOW_TABLE="$root/docs/bench/flow_integrator.csv" "$build/tests/test_flow" "[.table]"
column -s, -t < "$root/docs/bench/flow_integrator.csv"
