#!/usr/bin/env bash
# Levels of detail on data far larger than Isabel (issue 36; docs/BENCHMARKS.md, "Session 19"):
# a global 3600×1800×60 model and a 2000×2000×100 regional storm, two steps each as NetCDF,
# their level cache built, pictures and the window timed, and a far view's error against the
# CPU reference at the file's own grid for each --pixel-error. Several GB of disk and minutes;
# never in CI.
#
#   scripts/bench_levels.sh [DIR]      (default build/bench-levels; the data is kept there)
#
# Needs a built build/bin/atmoglobe and, for the window, a display ($DISPLAY, e.g. Xvfb).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-levels}
mkdir -p "$dir"
export ATMOGLOBE_CACHE_DIR="$dir/cache"
global="$dir/global3600.nc" regional="$dir/regional2000/isabel.nc"
timed() { /usr/bin/time -f "  %e s, %M KB resident" "$@"; }
level() { python3 -c "import json,sys; j=json.load(open(sys.argv[1])); l=j['level']; print('  level', l['level'], l['grid'], 'voxel %.2f px' % l['voxel_pixels'], 'frame %.0f ms' % j.get('total_ms', 0))" "$1"; }

echo "== data"
[ -f "$global" ] || timed "$bin" make-global --out "$global" --grid 3600x1800x60 --steps 1-2
[ -f "$regional" ] || timed "$bin" make-isabel --format nc --out "$dir/regional2000" \
  --grid 2000x2000x100 --steps 1-2 --vars QCLOUD
echo "== the level cache, built from nothing"
rm -rf "$ATMOGLOBE_CACHE_DIR"
for f in "$global" "$regional"; do echo "cache $f"; timed "$bin" cache "$f"; done
du -sh "$ATMOGLOBE_CACHE_DIR"
echo "== pictures at 640x360 from the cache (globe and volume)"
for view in "$global|" "$global|--camera 0,10,3000" "$regional|" "$regional|--camera -72,30,400,0,-40"; do
  f=${view%%|*} args=${view#*|}
  echo "render $(basename "$f") $args"
  # shellcheck disable=SC2086
  timed "$bin" render "$f" $args --layers globe,volume --size 640x360 --out "$dir/p.png" \
    --stats "$dir/p.json" --log-level warn
  level "$dir/p.json"
done
echo "render regional --level 0 (the whole grid, as before levels)"
timed "$bin" render "$regional" --layers globe,volume --size 640x360 --level 0 \
  --out "$dir/p0.png" --stats "$dir/p0.json" --log-level warn
level "$dir/p0.json"
echo "== speed against error: the regional far view at 320x180 against the reference at level 0"
timed "$bin" render "$regional" --layers volume --size 320x180 --level 0 --renderer reference \
  --out "$dir/ref0.png" --log-level warn
for px in 0.5 1 2 4; do
  echo "--pixel-error $px"
  "$bin" render "$regional" --layers volume --size 320x180 --pixel-error "$px" \
    --out "$dir/c.png" --stats "$dir/c.json" --compare "$dir/ref0.png" --log-level warn | tail -2
  level "$dir/c.json"
done
echo "--level 0 on the GPU"
"$bin" render "$regional" --layers volume --size 320x180 --level 0 --out "$dir/c.png" \
  --compare "$dir/ref0.png" --log-level warn | tail -1
if [ -n "${DISPLAY:-}" ]; then
  echo "== the window: 150 frames at 640x360 from the cache"
  for f in "$global" "$regional"; do
    timed "$bin" view "$f" --frames 150 --size 640x360 --stats "$dir/v.json" --log-level warn
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print('  level', j['level']['level'], j['level']['grid'], 'peak', j['memory_peak'])" "$dir/v.json"
  done
fi
