#!/usr/bin/env bash
# The window moving along a flight over the full 500x500x100 synthetic storm at 640x360 with
# 0, 100 and 500 streamlines (issue: >= 15 FPS moving with 500 streamlines); each twice, side by
# side in one run. Needs an X display (Xvfb). Results: docs/BENCHMARKS.md, "Streamlines".
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
out=${1:-$root/build/bench-lines}
mkdir -p "$out"
source "$root/scripts/window_bench_lib.sh"
path="$out/flight.json"
flight "$path" -72.0,27.0,1500,0,-60 -70.0,29.0,900,30,-45
seeds() {  # N streamlines over the storm: a box of N seeds, 2 to 8 km up
  case $1 in
    100) echo 'box:-80,25,2000;-64,38,8000:10x5x2' ;;
    500) echo 'box:-80,25,2000;-64,38,8000:25x10x2' ;;
  esac
}
fly() {
  local lines=(); [ "$1" = 0 ] || lines=(--streamlines "$(seeds "$1")" --line-hours 6)
  "$bin" view synthetic:isabel --vscale 5 --size 640x360 --path "$path" --play-path --frames 120 \
    "${lines[@]}" --stats "$out/fly_$1.json" --log-level warn > /dev/null
  summary "$1 streamlines" "$out/fly_$1.json"
}
for pass in 1 2; do
  for n in 0 100 500; do fly "$n"; done
done
