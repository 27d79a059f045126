# Shared by the window benchmarks (scripts/bench_bricks_window.sh, scripts/bench_lines_window.sh):
# flight PATH_FILE LON,LAT,KM,HEADING,PITCH LON,LAT,KM,HEADING,PITCH writes a 4 s camera path at
# k = 5 (640x360, 30 fps); summary NAME STATS.json prints a `view --stats` file's moving frames.
flight() {
  IFS=, read -r lon0 lat0 km0 h0 p0 <<< "$2"
  IFS=, read -r lon1 lat1 km1 h1 p1 <<< "$3"
  cat > "$1" <<EOF
{
  "format": "atmoglobe camera path",
  "version": 1,
  "film": {"fps": 30, "size": "640x360"},
  "keys": [
    {"time_s": 0, "camera": {"lon_deg": $lon0, "lat_deg": $lat0, "range_km": $km0,
                             "heading_deg": $h0, "pitch_deg": $p0}, "vscale": 5},
    {"time_s": 4, "camera": {"lon_deg": $lon1, "lat_deg": $lat1, "range_km": $km1,
                             "heading_deg": $h1, "pitch_deg": $p1}}
  ]
}
EOF
}
summary() {
  python3 - "$1" "$2" <<'EOF'
import json, sys
j = json.load(open(sys.argv[2]))
m = j["frame_times"]["moving"] if j["frame_times"]["moving"]["frames"] else j["frame_times"]["all"]
g = m.get("gpu_p50_ms", {})
p = j["playback"]
line = (f"{sys.argv[1]:<22} p50 {m['p50_ms']:6.1f} ms  p95 {m['p95_ms']:6.1f}  prepare {m['prepare_p50_ms']:5.1f}"
        f"  gbuffer {g.get('gbuffer', 0):5.1f}  raycast {g.get('raycast', 0):5.1f}"
        f"  peak {j['memory_peak']['resident_bytes'] / 1e6:6.0f} MB")
if "first_frame_s" in j:
    line += f"  first frame {j['first_frame_s']:.2f} s, final {j.get('first_final_frame_s', 0):.2f} s"
if p["playing_seconds"] > 0:
    line += f"  playback {p['steps_per_second']:.2f} steps/s, {p['waited_frames']} frames waited"
print(line)
EOF
}
# $1: --level; $2: --brick-rule (bricks: detail, the default, or pixels). Reads $name, $data,
# $path.
