#!/usr/bin/env bash
# The part in view (issue 36; docs/BENCHMARKS.md, "Session 20"): close pictures of grids too
# large to draw whole, drawn over the columns in view at the level the view wants, against the
# same views drawn at the finest whole level (what render drew before), each with its time,
# memory and covered error against the CPU reference at the file's own points; with a display,
# the viewer's detail of a still view. Uses the data of scripts/bench_levels.sh (run it first,
# or name the files); never in CI.
#
#   scripts/bench_window.sh [DIR]      (default build/bench-levels)
#   GLOBAL=F.nc REGIONAL=G.nc [PLANES=H.nc] scripts/bench_window.sh
#     PLANES: the regional file chunked by whole planes, to show what a file's chunks cost.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-levels}
mkdir -p "$dir/window"
out="$dir/window"
export ATMOGLOBE_CACHE_DIR="${ATMOGLOBE_CACHE_DIR:-$dir/cache}"
global=${GLOBAL:-$dir/global3600.nc}
regional=${REGIONAL:-$dir/regional2000/isabel.nc}
planes=${PLANES:-}
level() {
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); l=j['level']; print('  level', l['level'], l['grid'], 'window', l.get('window', 'none'), 'voxel %.2f px' % l['voxel_pixels'])" "$1"
}
# One view of one file: the part in view, then the finest whole level (--level L), each timed
# whole (open, read, draw, write) and compared over the covered pixels with the reference
# drawn from the file's own points: over the part in view where that is level 0
# (tests/reference/test_window.cpp: the same picture as from the whole grid), else (REF=0)
# from the whole file's grid.
view() {
  local file=$1 camera=$2 whole=$3 ref=${4:-} size=320x180
  echo "== $(basename "$file") --camera $camera at $size"
  local common=(render "$file" --camera "$camera" --layers volume --size "$size" --log-level warn)
  # shellcheck disable=SC2086
  /usr/bin/time -f "  reference: %e s, %M KB" "$bin" "${common[@]}" --renderer reference \
    ${ref:+--level $ref} --out "$out/ref.png"
  echo " the part in view"
  /usr/bin/time -f "  %e s, %M KB resident" "$bin" "${common[@]}" --out "$out/w.png" \
    --stats "$out/w.json" --compare "$out/ref.png" | tail -1
  level "$out/w.json"
  echo " the finest whole level ($whole)"
  /usr/bin/time -f "  %e s, %M KB resident" "$bin" "${common[@]}" --level "$whole" \
    --out "$out/l.png" --stats "$out/l.json" --compare "$out/ref.png" | tail -1
  level "$out/l.json"
}
view "$global" 10,20,300,0,-90 2
view "$global" 10,20,1500,0,-90 2
view "$global" 179,0,500,0,-90 2
view "$regional" -72,28,300,0,-90 2
view "$regional" -72,28,100,0,-90 2
view "$regional" -72,28,150,0,-30 2 0
if [ -n "$planes" ]; then
  echo "== the regional file chunked by whole planes: a window decompresses every plane"
  /usr/bin/time -f "  %e s, %M KB resident" "$bin" render "$planes" --camera -72,28,100,0,-90 \
    --layers volume --size 320x180 --log-level warn --out "$out/p.png"
fi
if [ -n "${DISPLAY:-}" ]; then
  echo "== the viewer's detail: 40 frames at 960x540, held still 100 km over the storm"
  /usr/bin/time -f "  %e s, %M KB resident" "$bin" view "$regional" --camera -72,28,100,0,-90 \
    --size 960x540 --frames 40 --stats "$out/v.json" --log-level warn
  python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('  level', j['level']['level'], 'detail', j.get('detail', 'none'), 'peak', j['memory_peak'])" "$out/v.json"
fi
if [ -n "${DISPLAY:-}" ]; then
  echo "== the window moving along a path: assets/paths/isabel_eye.json, 150 frames at 640x360"
  for f in "$regional" "$global"; do
    "$bin" view "$f" --path "$root/assets/paths/isabel_eye.json" --play-path --frames 150 \
      --size 640x360 --stats "$out/p.json" --log-level error
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); m=j['frame_times']['moving']; print('  %s level %d: moving p50 %.1f ms (%.1f FPS), p95 %.1f ms; peak %s; detail %s' % (sys.argv[2], j['level']['level'], m['p50_ms'], 1000 / m['p50_ms'], m['p95_ms'], j['memory_peak'], 'detail' in j))" "$out/p.json" "$(basename "$f")"
  done
fi
