#!/usr/bin/env bash
# The window with bricks against the window with levels (issue 36; docs/BENCHMARKS.md,
# "Session 26", "Session 33"): a 4 s flight from 900 to 600 km over a 2000x2000x100 storm at
# k = 5 and 640x360, each way in the same run (levels, bricks by the pixel rule, bricks by the
# transfer function's detail), twice, then two steps played with bricks; then a flight from
# 6000 to 2500 km over a global 3600x1800x60 field, levels and bricks, twice. Prints, per run,
# the moving frames' median and p95, the CPU before GL ("prepare"), the G-buffer and ray-cast
# passes, the peak resident memory, the time from the process's start to the first frame and to
# the first final one and, for playback, its steps per second and waited frames. Needs a
# display (Xvfb); the data (2 steps each, 1.8 GB and 360 MB) is made once; never in CI.
#
#   scripts/bench_bricks_window.sh [DIR]      (default build/bench-levels)
#   ONLY=regional|global scripts/bench_bricks_window.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-levels}
mkdir -p "$dir/bricks-window"
out="$dir/bricks-window"
export ATMOGLOBE_CACHE_DIR="${ATMOGLOBE_CACHE_DIR:-$dir/cache}"

# $1: the file; $2: from lon,lat,range_km,heading,pitch; $3: to the same.
# flight PATH_FILE FROM TO and summary NAME STATS.json: scripts/window_bench_lib.sh
source "$root/scripts/window_bench_lib.sh"
fly() {
  local rule=${2:-detail}
  "$bin" view "$data" --level "$1" --brick-rule "$rule" --vscale 5 --size 640x360 \
    --path "$path" --play-path --frames 120 --stats "$out/fly_${name}_$1_$rule.json" \
    --log-level warn > /dev/null
  summary "$name $1 ${2:-}" "$out/fly_${name}_$1_$rule.json"
}

if [ "${ONLY:-regional}" = regional ]; then
  data="$dir/regional2000x2/isabel.nc"
  [ -f "$data" ] || "$bin" make-isabel --format nc --out "$(dirname "$data")" --grid 2000x2000x100 \
    --steps 1-2 --vars QCLOUD
  "$bin" cache "$data" --steps 0:2 --from-level 1 --log-level warn
  name=regional path="$out/flight.json"
  flight "$path" -72.0,28.0,900,0,-60 -70.0,29.0,600,30,-50
  for pass in 1 2; do
    fly auto
    fly bricks pixels
    fly bricks detail
  done
  "$bin" view "$data" --level bricks --camera -72,28,900,0,-60 --vscale 5 --size 640x360 --play \
    --play-speed 0.5 --frames 200 --stats "$out/play_bricks.json" --log-level warn > /dev/null
  summary "play bricks" "$out/play_bricks.json"
fi
if [ "${ONLY:-global}" = global ]; then
  data="$dir/global3600.nc"
  [ -f "$data" ] || "$bin" make-global --out "$data" --grid 3600x1800x60 --steps 1-2
  "$bin" cache "$data" --steps 0:2 --from-level 1 --log-level warn
  name=global path="$out/flight_global.json"
  flight "$path" -20.0,20.0,6000,0,-70 10.0,35.0,2500,30,-50
  for pass in 1 2; do
    fly auto
    fly bricks
  done
fi
