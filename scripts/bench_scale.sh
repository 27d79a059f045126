#!/usr/bin/env bash
# bench --suite scale (issue 36; docs/BENCHMARKS.md, "Session 21"): one view at three
# distances over Isabel-shaped grids of 500x500x100, 1000x1000x100 and 2000x2000x100 and a
# global 3600x1800x60 field, each drawn as render draws it at 0.5, 1, 2 and 4 px, timed from the
# ask, with the bytes read and the error against the file's own points. The grids are made
# once (several GB, minutes) and their level cache built before the run, so that the first
# picture of a row is what a user who has opened the file before meets; never in CI.
#
#   scripts/bench_scale.sh [DIR]       (default build/bench-levels; the data is kept there)
#   GLOBAL=F.nc REGIONAL=G.nc scripts/bench_scale.sh     (reuse the 3600x1800 and 2000^2 files)
#   SIZE=640x360 FRAMES=5 scripts/bench_scale.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-levels}
mkdir -p "$dir"
export ATMOGLOBE_CACHE_DIR="${ATMOGLOBE_CACHE_DIR:-$dir/cache}"
global=${GLOBAL:-$dir/global3600.nc}
regional=${REGIONAL:-$dir/regional2000/isabel.nc}
grids=()
for n in 500 1000; do
  f="$dir/regional$n/isabel.nc"
  [ -f "$f" ] || "$bin" make-isabel --format nc --out "$dir/regional$n" --grid "${n}x${n}x100" \
    --steps 1-1 --vars QCLOUD
  grids+=("$f")
done
[ -f "$regional" ] || "$bin" make-isabel --format nc --out "$(dirname "$regional")" \
  --grid 2000x2000x100 --steps 1-1 --vars QCLOUD
[ -f "$global" ] || "$bin" make-global --out "$global" --grid 3600x1800x60 --steps 1-1
grids+=("$regional" "$global")
for f in "${grids[@]}"; do "$bin" cache "$f" --steps 0:1 --from-level 1 --log-level warn; done
list=$(IFS=,; echo "${grids[*]}")
"$bin" bench --suite scale --scale-data "$list" --size "${SIZE:-320x240}" \
  --frames "${FRAMES:-5}" --out "$dir/scale" --log-level warn
cat "$dir/scale/scale.md"
