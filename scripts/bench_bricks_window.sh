#!/usr/bin/env bash
# The window with bricks against the window with levels (issue 36; docs/BENCHMARKS.md,
# "Session 26", "Session 33"): a 4 s flight from 900 to 600 km over a 2000x2000x100 storm at
# k = 5 and 640x360, each way in the same run (levels, bricks by the pixel rule, bricks by the
# transfer function's detail), twice, then two steps played with bricks. Prints, per run, the
# moving frames' median and p95, the CPU before GL ("prepare"), the G-buffer and ray-cast
# passes, the peak resident memory and, for playback, its steps per second and waited frames.
# Needs a display (Xvfb); the data (2 steps, 1.8 GB) is made once; never in CI.
#
#   scripts/bench_bricks_window.sh [DIR]      (default build/bench-levels)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
dir=${1:-$root/build/bench-levels}
mkdir -p "$dir/bricks-window"
out="$dir/bricks-window"
export ATMOGLOBE_CACHE_DIR="${ATMOGLOBE_CACHE_DIR:-$dir/cache}"
data="$dir/regional2000x2/isabel.nc"
[ -f "$data" ] || "$bin" make-isabel --format nc --out "$(dirname "$data")" --grid 2000x2000x100 \
  --steps 1-2 --vars QCLOUD
"$bin" cache "$data" --steps 0:2 --from-level 1 --log-level warn
cat > "$out/flight.json" <<'EOF'
{
  "format": "atmoglobe camera path",
  "version": 1,
  "film": {"fps": 30, "size": "640x360"},
  "keys": [
    {"time_s": 0, "camera": {"lon_deg": -72.0, "lat_deg": 28.0, "range_km": 900,
                             "heading_deg": 0, "pitch_deg": -60}, "vscale": 5},
    {"time_s": 4, "camera": {"lon_deg": -70.0, "lat_deg": 29.0, "range_km": 600,
                             "heading_deg": 30, "pitch_deg": -50}}
  ]
}
EOF
summary() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
j = json.load(open(sys.argv[2]))
m = j["frame_times"]["moving"] if j["frame_times"]["moving"]["frames"] else j["frame_times"]["all"]
g = m.get("gpu_p50_ms", {})
p = j["playback"]
line = (f"{sys.argv[1]:<16} p50 {m['p50_ms']:6.1f} ms  p95 {m['p95_ms']:6.1f}  prepare {m['prepare_p50_ms']:5.1f}"
        f"  gbuffer {g.get('gbuffer', 0):5.1f}  raycast {g.get('raycast', 0):5.1f}"
        f"  peak {j['memory_peak']['resident_bytes'] / 1e6:6.0f} MB")
if p["playing_seconds"] > 0:
    line += f"  playback {p['steps_per_second']:.2f} steps/s, {p['waited_frames']} frames waited"
print(line)
EOF
}
# $1: --level; $2: --brick-rule (bricks: detail, the default, or pixels).
fly() {
  local rule=${2:-detail}
  "$bin" view "$data" --level "$1" --brick-rule "$rule" --vscale 5 --size 640x360 \
    --path "$out/flight.json" --play-path --frames 120 --stats "$out/fly_$1_$rule.json" \
    --log-level warn > /dev/null
  summary "flight $1 ${2:-}" "$out/fly_$1_$rule.json"
}
for pass in 1 2; do
  fly auto
  fly bricks pixels
  fly bricks detail
done
"$bin" view "$data" --level bricks --camera -72,28,900,0,-60 --vscale 5 --size 640x360 --play \
  --play-speed 0.5 --frames 200 --stats "$out/play_bricks.json" --log-level warn > /dev/null
summary "play bricks" "$out/play_bricks.json"
