#!/usr/bin/env bash
# What translucent surfaces cost the window (issue 38; docs/BENCHMARKS.md, "Session 31"): a 4 s
# flight over the synthetic Isabel storm at k = 15, 640x360, the same frames drawn with no
# surface, an opaque slice at 8 km, the slice at opacity 0.4 peeled into 1, 4 and 8 layers
# (frame::TranslucentLayers), and the slice with a translucent curtain across the storm, each
# twice, alternating. Prints the moving frames' median and p95 and the G-buffer, translucent
# (the peel passes), ray-cast and present passes' medians. Needs a display (Xvfb); never in CI.
#
#   scripts/bench_translucent.sh [DIR]      (default build/bench-translucent)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=${ATMOGLOBE:-$root/build/bin/atmoglobe}
out=${1:-$root/build/bench-translucent}
mkdir -p "$out"
cat > "$out/flight.json" <<'EOF'
{
  "format": "atmoglobe camera path",
  "version": 1,
  "film": {"fps": 30, "size": "640x360"},
  "keys": [
    {"time_s": 0, "camera": {"lon_deg": -74.3, "lat_deg": 30.0, "range_km": 1200,
                             "heading_deg": -10, "pitch_deg": -45}, "vscale": 15, "data_time": 24},
    {"time_s": 4, "camera": {"lon_deg": -74.8, "lat_deg": 31.0, "range_km": 800,
                             "heading_deg": 20, "pitch_deg": -30}}
  ]
}
EOF
fly() {
  local name=$1
  shift
  "$bin" view --var QCLOUD --size 640x360 --path "$out/flight.json" --play-path --frames 90 \
    --stats "$out/$name.json" --log-level warn "$@" > /dev/null
  python3 - "$name" "$out/$name.json" <<'EOF'
import json, sys
j = json.load(open(sys.argv[2]))
m = j["frame_times"]["moving"] if j["frame_times"]["moving"]["frames"] else j["frame_times"]["all"]
g = m.get("gpu_p50_ms", {})
print(f"{sys.argv[1]:<22} p50 {m['p50_ms']:6.1f} ms  p95 {m['p95_ms']:6.1f}"
      f"  gbuffer {g.get('gbuffer', 0):5.1f}  translucent {g.get('translucent', 0):5.1f}"
      f"  raycast {g.get('raycast', 0):6.1f}  present {g.get('present', 0):4.1f}")
EOF
}
for run in ${RUNS:-1 2}; do
  fly none
  fly opaque-slice --slice 8000
  fly slice-0.4-layers-1 --slice 8000 --slice-opacity 0.4 --translucent-layers 1
  fly slice-0.4-layers-4 --slice 8000 --slice-opacity 0.4 --translucent-layers 4
  fly slice-0.4-layers-8 --slice 8000 --slice-opacity 0.4 --translucent-layers 8
  fly slice+curtain-4 --slice 8000 --slice-opacity 0.4 --section "-80,30.5;-69,30.5" \
    --section-opacity 0.5 --translucent-layers 4
done
