#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz: clang, AddressSanitizer + UBSan, every library
# instrumented) and runs each on its seed corpus (tests/fuzz/corpus/TARGET). A crash, a leak, a
# hang or a sanitizer report stops that target with the input saved (crash-*, leak-*,
# timeout-*) and makes the script fail. Results: docs/RELIABILITY.md, "Fuzzing".
#
#   scripts/fuzz.sh                 10 000 000 executions of each target
#   scripts/fuzz.sh RUNS            RUNS executions of each
#   FUZZ_SECONDS=60 scripts/fuzz.sh a time limit per target instead (scripts/test.sh's short run)
#   FUZZ_TARGETS="json netcdf" ...  only these targets
#   FUZZ_SEED=1 ...                 a fixed seed: the same inputs every run (scripts/test.sh)
#   FUZZ_TIMEOUT=600 ...            seconds an input may run before it counts as a hang (30;
#                                   longer lets a campaign be paused with SIGSTOP and go on)
#   FUZZ_WORKERS=2 ...              that many fuzzer processes per target (libFuzzer's -jobs and
#                                   -workers), sharing the corpus; RUNS is split between them
# The scratch files each input is written to go to /dev/shm where it exists (a tmpfs: the file
# systems' cost is not the program's), else to $TMPDIR.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing "${ATMO_FUZZ_PACKAGES[@]}"

build=${ATMO_FUZZ_BUILD:-$ATMO_ROOT/build-fuzz}
runs=${1:-10000000}
targets=${FUZZ_TARGETS:-classic_header netcdf netcdf_classic netcdf4 isabel_raw json gltf view_state}
workers=${FUZZ_WORKERS:-1}
if [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
# FUZZ_CFLAGS (scripts/test.sh's short runs): the targets built with these optimisation flags
# instead of RelWithDebInfo's, in their own folder.
flags=(-DCMAKE_BUILD_TYPE=RelWithDebInfo)
[ -n "${FUZZ_CFLAGS:-}" ] && flags=(-DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=$FUZZ_CFLAGS"
                                    "-DCMAKE_C_FLAGS_RELEASE=$FUZZ_CFLAGS")
if [ ! -f "$build/CMakeCache.txt" ]; then
  CC=clang-14 CXX=clang++-14 cmake -S "$ATMO_ROOT" -B "$build" "${flags[@]}" \
    -DATMO_FUZZ=ON -DATMO_WERROR=OFF -DATMO_BUILD_TESTS=OFF >/dev/null
else
  cmake "$build" >/dev/null  # a target added since the folder was made
fi
fuzzers=()
for t in $targets; do fuzzers+=("fuzz_$t"); done
cmake --build "$build" --parallel "$(nproc)" --target "${fuzzers[@]}"

# HDF5's own leaks (tests/fuzz/lsan.supp says which) are not ours to find.
export LSAN_OPTIONS="suppressions=$ATMO_ROOT/tests/fuzz/lsan.supp:print_suppressions=0"
status=0
for t in $targets; do
  # The fuzzer grows its own copy of the corpus; the seeds in the source tree stay as they are.
  work="$build/corpus/$t"
  mkdir -p "$work" "$build/findings/$t"
  rm -f "$build/findings/$t"/fuzz-*.log
  case $t in
    netcdf*) len=65536 ;;  # a netCDF-4 seed is 16 KB
    isabel_raw) len=4096 ;;
    *) len=8192 ;;
  esac
  limit=(-runs="$(( runs / workers ))")
  [ -n "${FUZZ_SECONDS:-}" ] && limit=(-max_total_time="$FUZZ_SECONDS")
  [ "$workers" -gt 1 ] && limit+=(-jobs="$workers" -workers="$workers")
  [ -n "${FUZZ_SEED:-}" ] && limit+=(-seed="$FUZZ_SEED")
  log="$build/findings/$t/log.txt"
  echo "fuzz_$t: ${limit[*]}, inputs up to $len bytes"
  if ! (cd "$build/findings/$t" && "$build/fuzz/fuzz_$t" "${limit[@]}" -max_len="$len" -timeout="${FUZZ_TIMEOUT:-30}" \
        -rss_limit_mb=2048 -print_final_stats=1 "$work" "$ATMO_ROOT/tests/fuzz/corpus/$t" >"$log" 2>&1); then
    echo "fuzz_$t: FAILED (input and report in $build/findings/$t)"
    grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -5 || true
    status=1
    continue
  fi
  # With several workers each writes its own fuzz-N.log: the executions are their sum, the time
  # the longest.
  logs=("$log")
  [ "$workers" -gt 1 ] && logs=("$build/findings/$t"/fuzz-*.log)
  runs_done=$(cat "${logs[@]}" | grep -o 'stat::number_of_executed_units: [0-9]*' | awk '{s+=$2} END {print s}')
  seconds=$(cat "${logs[@]}" | grep -o 'Done [0-9]* runs in [0-9]* second' | awk 'BEGIN {m=-1} $5>m {m=$5} END {if (m >= 0) print m}')
  echo "fuzz_$t: ${runs_done:-?} executions in ${seconds:-?} s, no crash, leak or sanitizer report"
done
exit $status
