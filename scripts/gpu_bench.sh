#!/usr/bin/env bash
# The full benchmark on a GPU machine (docs/BENCHMARKS.md, "A GPU run"): builds, makes the GL
# context on the EGL device platform (a GPU's driver, not Mesa's surfaceless software
# rasteriser), says which renderer it got (and stops when it is a software one), and runs
# `bench --suite all` (fig13, explore, stability, iso) into OUT. Every number it writes names
# its renderer (results.csv's `renderer` column, summary.md's header).
#
#   scripts/gpu_bench.sh [OUT]          (default docs/bench/gpu_<date>)
#   GPU_BENCH_ARGS="--frames 3" ...     more options for bench (e.g. --vscales 20, --only ...)
#   GPU_BENCH_ALLOW_SOFTWARE=1 ...      run even when the renderer is llvmpipe (a dry run)
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build

out=${1:-$ATMO_ROOT/docs/bench/gpu_$(date +%Y%m%d)}
export ATMOGLOBE_EGL_PLATFORM=device
probe=$(mktemp --suffix=.png)
trap 'rm -f "$probe"' EXIT
info=$("$ATMO_BUILD/bin/atmoglobe" render --grid 20x20x6 --size 64x64 --out "$probe" 2>&1 | grep -m1 "OpenGL:" || true)
echo "gpu_bench: ${info:-no OpenGL line}"
if [[ "$info" == *llvmpipe* || "$info" == *softpipe* || -z "$info" ]] && [ -z "${GPU_BENCH_ALLOW_SOFTWARE:-}" ]; then
  echo "gpu_bench: the EGL device platform offers no GPU here (expected a GPU's driver, got: ${info:-nothing})" >&2
  exit 1
fi
# shellcheck disable=SC2086  # GPU_BENCH_ARGS is a list of options
"$ATMO_BUILD/bin/atmoglobe" bench --suite all --out "$out" ${GPU_BENCH_ARGS:-}
echo "gpu_bench: results in $out (results.csv, summary.md, the plots)"
