#!/usr/bin/env bash
# What translucent surfaces cost the window (issue 38; docs/BENCHMARKS.md, "Session 31" and
# "Session 32"): a 4 s flight over the synthetic Isabel storm at k = 15, 640x360, the same
# frames drawn with no surface, an opaque slice at 8 km, the slice at opacity 0.4 peeled into
# 1, 4 and 8 layers (frame::TranslucentLayers), and the slice with a translucent curtain across
# the storm; then each of issue 38's translucency cases beside the same view without its
# translucency: a slice at 5 km (0.5), a curtain across the eye (0.5, and opaque), a
# translucent globe (0.4) with the slice, a BLEND box in the cloud (and the box opaque), two
# isosurfaces at 0.5 with a slice at 0.4 (and the isosurfaces alone), and one translucent slice
# with one model (the issue's 15 FPS case). Each case twice, alternating. Prints the moving
# frames' median and p95 and the G-buffer, translucent (the peel passes), ray-cast and present
# passes' medians. Needs a display (Xvfb); never in CI.
#
#   scripts/bench_translucent.sh [DIR]      (default build/bench-translucent)
#   SUITE=layers|cases|all (default all), RUNS="1 2" (the repetitions)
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
# A box 300 km square and 100 km tall at alpha 0.4 in MODE (tests/volume/test_translucent.cpp's),
# a .gltf with its buffer inline.
box() {
  python3 - "$1" "$2" <<'EOF'
import base64, json, struct, sys
p = [(((i & 1) * 2 - 1) * 150e3, (i >> 1 & 1) * 100e3, ((i >> 2 & 1) * 2 - 1) * 150e3) for i in range(8)]
faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
idx = [k for f in faces for k in (f[0], f[1], f[2], f[0], f[2], f[3])]
b = b"".join(struct.pack("<3f", *v) for v in p) + b"".join(struct.pack("<H", i) for i in idx)
doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
       "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
       "materials": [{"alphaMode": sys.argv[2],
                      "pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.45, 0.1, 0.4]}}],
       "buffers": [{"byteLength": len(b),
                    "uri": "data:application/octet-stream;base64," + base64.b64encode(b).decode()}],
       "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                       {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
       "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                      "min": [-150e3, 0, -150e3], "max": [150e3, 100e3, 150e3]},
                     {"bufferView": 1, "componentType": 5123, "count": 36, "type": "SCALAR"}]}
open(sys.argv[1], "w").write(json.dumps(doc))
EOF
}
box "$out/box_blend.gltf" BLEND
box "$out/box_opaque.gltf" OPAQUE
curtain=(--section "-80,30.5;-69,30.5")
isos=(--iso "1e-4:white:0.5,1.2e-3:orange:0.5")
engine=/usr/share/assimp/models/glTF2/2CylinderEngine-glTF-Binary/2CylinderEngine.glb
suite=${SUITE:-all}
for run in ${RUNS:-1 2}; do
  if [ "$suite" != cases ]; then
    fly none
    fly opaque-slice --slice 8000
    fly slice-0.4-layers-1 --slice 8000 --slice-opacity 0.4 --translucent-layers 1
    fly slice-0.4-layers-4 --slice 8000 --slice-opacity 0.4 --translucent-layers 4
    fly slice-0.4-layers-8 --slice 8000 --slice-opacity 0.4 --translucent-layers 8
    fly slice+curtain-4 --slice 8000 --slice-opacity 0.4 "${curtain[@]}" \
      --section-opacity 0.5 --translucent-layers 4
  fi
  if [ "$suite" != layers ]; then
    fly none
    fly slice-5km-0.5 --slice 5000 --slice-opacity 0.5
    fly curtain-opaque "${curtain[@]}"
    fly curtain-0.5 "${curtain[@]}" --section-opacity 0.5
    fly globe-0.4 --globe-opacity 0.4
    fly globe-0.4+slice-0.5 --globe-opacity 0.4 --slice 5000 --slice-opacity 0.5
    fly box-opaque --model "$out/box_opaque.gltf@-76,29.5,4000,30,0,0"
    fly box-blend-0.4 --model "$out/box_blend.gltf@-76,29.5,4000,30,0,0"
    fly isos "${isos[@]}"
    fly isos+slice-0.4 "${isos[@]}" --slice 5000 --slice-opacity 0.4
    fly slice-0.4+model --slice 8000 --slice-opacity 0.4 --model "$engine@-75,30,9000,0,0,0,60"
  fi
done
