#!/usr/bin/env bash
# A grid about a rotated pole against the same grid on geographic axes (issue 37; docs/
# BENCHMARKS.md, "Session 27"): make-isabel's 500x500x100 storm written twice, centred on 0° E,
# 0° N with no rotation (--rotated-pole 180,90, the identity) and about CORDEX EUR-11's pole
# (--rotated-pole -162,39.25: grid (0, 0) at 18° E, 50.75° N, where the grid's north is the
# meridian's), so that a camera over each grid's eye wall with the same heading sees the same
# picture: the turn is the only difference. Three views (from above at 1500 km, oblique at
# 800 km and k = 5, low at 300 km and k = 20), the volume alone at 640x360, three runs
# alternating; each view's covered error against the CPU reference at 320x180, and the two
# grids' GPU pictures against each other. Prints one line a view and grid: the median whole
# frame (render --stats total_ms), the GPU passes, the covered RMSE, p99 and max, the covered
# pixels, and the RMSE and max against the plain grid's picture. Never in CI.
#
#   scripts/bench_rotated.sh [DIR]      (default build/bench-rotated)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-rotated}
mkdir -p "$dir"
[ -f "$dir/plain/isabel.nc" ] || "$bin" make-isabel --format nc --out "$dir/plain" \
  --grid 500x500x100 --steps 1-1 --vars QCLOUD --rotated-pole 180,90 --log-level warn
[ -f "$dir/rotated/isabel.nc" ] || "$bin" make-isabel --format nc --out "$dir/rotated" \
  --grid 500x500x100 --steps 1-1 --vars QCLOUD --rotated-pole -162,39.25 --log-level warn
# The storm's eye wall in each grid, geographic: grid (0, -4). On the grid's meridian 0 (the
# rotated grid's is the meridian 18° E) a grid latitude is a geographic one moved by the pole's
# (50.75° N at grid 0) and the grid's north is the meridian's, so the two views are one view.
plain_centre="0,-4"
rotated_centre="18,46.75"
views=("above|1500,0,-90|1" "oblique|800,30,-45|5" "low|300,30,-30|20")
printf 'view grid frame_ms_median gpu_ms_median rmse_covered p99 max covered_px vs_plain_rmse vs_plain_max\n'
for v in "${views[@]}"; do
  IFS='|' read -r name cam k <<<"$v"
  for grid in plain rotated; do
    centre=$plain_centre
    [ "$grid" = rotated ] && centre=$rotated_centre
    "$bin" render "$dir/$grid/isabel.nc" --camera "$centre,$cam" --vscale "$k" --size 320x180 \
      --layers volume --renderer reference --out "$dir/ref_${name}_$grid.png" --log-level error \
      >/dev/null
  done
  declare -A frames=() gpus=()
  for run in 1 2 3; do
    for grid in plain rotated; do
      centre=$plain_centre
      [ "$grid" = rotated ] && centre=$rotated_centre
      "$bin" render "$dir/$grid/isabel.nc" --camera "$centre,$cam" --vscale "$k" --size 640x360 \
        --layers volume --out "$dir/gpu_${name}_$grid.png" --stats "$dir/stats.json" \
        --log-level error >/dev/null
      read -r f g < <(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["total_ms"], d["gpu_ms_total"])' "$dir/stats.json")
      frames[$grid]="${frames[$grid]:-} $f"
      gpus[$grid]="${gpus[$grid]:-} $g"
    done
  done
  for grid in plain rotated; do
    centre=$plain_centre
    [ "$grid" = rotated ] && centre=$rotated_centre
    cmp=$("$bin" render "$dir/$grid/isabel.nc" --camera "$centre,$cam" --vscale "$k" --size 320x180 \
      --layers volume --out "$dir/small_${name}_$grid.png" --compare "$dir/ref_${name}_$grid.png" \
      --log-level error 2>&1 | grep "volume covers")
    covered=$(sed -n 's/.*over the \([0-9]*\) pixels.*/\1/p' <<<"$cmp")
    errs=$(sed -n 's/.*rmse \([0-9.]*\) p99 \([0-9.]*\) max \([0-9.]*\).*/\1 \2 \3/p' <<<"$cmp")
    med() { tr ' ' '\n' <<<"$1" | grep . | sort -g | sed -n 2p; }
    vs=$("$bin" render "$dir/$grid/isabel.nc" --camera "$centre,$cam" --vscale "$k" --size 640x360 \
      --layers volume --out "$dir/again_${name}_$grid.png" --compare "$dir/gpu_${name}_plain.png" \
      --log-level error 2>&1 | sed -n 's/^rmse \([0-9.]*\) max \([0-9.]*\).*/\1 \2/p')
    printf '%s %s %s %s %s %s %s\n' "$name" "$grid" "$(med "${frames[$grid]}")" \
      "$(med "${gpus[$grid]}")" "$errs" "$covered" "$vs"
  done
done
