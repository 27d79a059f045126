#!/usr/bin/env bash
# The playback soak (docs/RELIABILITY.md, "Soak"): the viewer plays the 48 hourly steps of the
# synthetic storm in a loop, 20 times, at 12 steps/s in a 320x180 window (Xvfb when there is
# no display), and records its resident memory and GPU memory every 25 frames. It fails when
# memory after the first loop (every step loaded once) peaks more than 5 % above that loop's
# peak, or its per-loop median still grows by 1 % over the second half of the loops (a leak),
# when the GPU memory held exceeds the first loop's, or when a frame waited for a step after the
# first second.
#
#   scripts/soak.sh [OUT.csv]     (default docs/bench/soak_llvmpipe.csv)
#   SOAK_GRID=NXxNYxNZ SOAK_LOOPS=N ...   another grid (default 100x100x40) or number of loops
#   SOAK_SPEED=S SOAK_FPS=F ...   steps a second to play (default 12) and the window's frame rate
#                                 to expect (default 40; the run lasts as many frames as the
#                                 loops need at that rate)
#   SOAK_BUDGET=GB ...            the viewer's --memory-budget (default: its own)
#   ATMO_BUILD=build-asan ...     the ASan+UBSan build (scripts/sanitize.sh): LeakSanitizer
#                                 checks the run at exit
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/deps.sh"
atmo_install_missing
atmo_build

out=${1:-$ATMO_ROOT/docs/bench/soak_llvmpipe.csv}
grid=${SOAK_GRID:-100x100x40}
loops=${SOAK_LOOPS:-20}
speed=${SOAK_SPEED:-12}
fps=${SOAK_FPS:-40}
budget=()
[ -n "${SOAK_BUDGET:-}" ] && budget=(--memory-budget "$SOAK_BUDGET")
export LSAN_OPTIONS="suppressions=$ATMO_ROOT/tests/sanitize/lsan.supp:print_suppressions=0"
# The ASan build, run as scripts/sanitize.sh runs its tests: dlclose a no-op (the preload that
# script builds beside it, so the GL driver's leaks keep their module's name), leaks checked
# at exit, and a budget that leaves room for the shadow memory and the quarantine.
if [ -f "$ATMO_BUILD/keep_modules.so" ]; then
  export LD_PRELOAD=$ATMO_BUILD/keep_modules.so
  export ASAN_OPTIONS="detect_leaks=1:verify_asan_link_order=0:quarantine_size_mb=64"
  export ATMOGLOBE_MEMORY_BUDGET_BYTES=${ATMOGLOBE_MEMORY_BUDGET_BYTES:-8000000000}
fi
atmo_display
stats=$(mktemp --suffix=.json)
# Frames enough for the loops at the window's rate here (30 to 40 a second); the run ends
# after them, and the report counts the loops the data time actually made.
frames=$((loops * 48 * fps / speed + 100))
echo "soak: $loops loops of 48 steps at $speed steps/s, grid $grid, up to $frames frames"
"$ATMO_BUILD/bin/atmoglobe" view --grid "$grid" --play --play-speed "$speed" --size 320x180 \
  --frames "$frames" --stats "$stats" --log-level warn "${budget[@]}"
python3 - "$stats" "$out" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
rows, loop, last = [], 0, None
for m in j["memory"]:
    if last is not None and m["data_time"] < last - 24: loop += 1  # wrapped to the first step
    last = m["data_time"]
    rows.append((m["frame"], m["seconds"], m["data_time"], loop, m["resident_bytes"] / 2**20, m["gpu_bytes"] / 2**20))
with open(sys.argv[2], "w") as f:
    f.write("frame,seconds,data_time,loop,resident_mib,gpu_mib\n")
    for r in rows: f.write("%d,%.2f,%.3f,%d,%.1f,%.1f\n" % r)
after = [r for r in rows if r[3] >= 1]
# Per loop, its median and its peak: where steps come and go (the full grid: one 100 MB step
# more or less at any moment) a single sample says only where in that swing it fell.
import statistics
def loop_rows(n): return [r[4] for r in rows if r[3] == n]
medians = {n: statistics.median(loop_rows(n)) for n in range(loop + 1) if loop_rows(n)}
first_peak = max(loop_rows(0), default=0)  # the first loop: every step loaded once
first = medians.get(1, 0)
peak = max((r[4] for r in after), default=0)
whole = [n for n in range(1, loop) if n in medians]  # loops run to their end
late = medians[whole[-1]] - medians[whole[len(whole) // 2]] if len(whole) >= 2 else 0  # growth over the second half
gpu = sorted({round(r[5], 1) for r in after})
# GPU memory held may move between a few textures (the full grid's pool, issue 16): after the
# first loop it must never exceed what the first loop reached.
gpu_first = max((r[5] for r in rows if r[3] == 0), default=0)
p = j["playback"]
late_waits = p["waited_frames_after_first_second"]
print("soak: %d loops in %.0f s, %d frames; waited frames %d (%d after the first second), step misses %d" % (loop, rows[-1][1], j["frames"], p["waited_frames"], late_waits, p["step_misses"]))
print("soak: resident memory: the first loop's peak %.1f MiB; per loop median %s MiB; peak after the first loop %.1f MiB; %+.1f MiB between the medians over the second half; GPU memory held %s MiB (first loop's peak %.1f)" % (first_peak, [round(medians[n], 1) for n in sorted(medians)], peak, late, gpu, gpu_first))
ok = loop >= 2 and peak <= first_peak * 1.05 and late <= 0.01 * first and max((r[5] for r in after), default=0) <= gpu_first and late_waits == 0
print("soak: %s (after the first loop: its peak within 5 %% of the first loop's, medians growing under 1 %% over the second half, GPU memory within the first loop's, no frame waited after the first second)" % ("flat" if ok else "GROWS"))
sys.exit(0 if ok else 1)
PY
rm -f "$stats"
