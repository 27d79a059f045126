#!/usr/bin/env python3
"""Turns an `atmoglobe bench` results.csv into the markdown tables of docs/BENCHMARKS.md.

Usage: scripts/bench_report.py RESULTS.csv > section.md   (standard library only)
Prints: the adaptive/paper ratio in time and error for every view, the median of every
configuration, and the Pareto front of (median GPU time, median RMSE) over configurations.
"""
import csv
import statistics
import sys


def label(row):
    """The configuration's label as `bench` prints it (summary.md, --only)."""
    method, setting, fmt = row["method"], row["setting"], row["format"]
    if method in ("paper", "cartesian"):
        return f"{method}/{setting}"
    extra = "" if fmt == "r32f" else f"/{fmt}"
    extra += "/no-skip" if "-noskip" in method else ""
    extra += "/no-preint" if "-nopreint" in method else ""
    extra += "/whole-mesh" if "-wholemesh" in method else ""
    extra += "/no-early-stop" if "-noearlystop" in method else ""
    extra += "/half" if "-half" in method else ""
    return f"adaptive/{setting}{extra}"


def main(path):
    rows = list(csv.DictReader(open(path)))
    if not rows:
        sys.exit("no rows")
    by_view = {}
    for r in rows:
        by_view.setdefault((float(r["vscale"]), float(r["distance_km"])), {})[label(r)] = r
    print(f"Renderer: `{rows[0]['renderer']}`, image {rows[0]['width']}x{rows[0]['height']}.\n")
    print("### Adaptive (default, 0.5 voxel) against paper/128, every view\n")
    print("| k | distance km | paper/128 ms | adaptive ms | time ratio paper/adaptive | "
          "paper RMSE | adaptive RMSE | error ratio adaptive/paper | adaptive max err |")
    print("|---|---|---|---|---|---|---|---|---|")
    ratios, slower, err_ok, err_strict = [], 0, 0, 0
    for (k, d), v in sorted(by_view.items()):
        p, a = v.get("paper/128"), v.get("adaptive/0.5")
        if not p or not a:
            continue
        tp, ta = float(p["gpu_ms_median"]), float(a["gpu_ms_median"])
        ep, ea = float(p["rmse"]), float(a["rmse"])
        ratios.append(tp / ta)
        slower += ta > tp
        err_ok += ea <= ep + 0.005
        err_strict += ea <= ep
        # As in summary.md: an error ratio means something only when both RMSEs exceed 0.01
        # (below that a handful of pixels one 8-bit step off decide).
        er = f"{ea / ep:.2f}" if ep > 0.01 and ea > 0.01 else "—"
        print(f"| {k:g} | {d:.0f} | {tp:.1f} | {ta:.1f} | {tp / ta:.2f} | {ep:.3f} | {ea:.3f} | "
              f"{er} | {float(a['max_err']):.0f} |")
    print(f"\nMedian time ratio {statistics.median(ratios):.2f} (target ≥ 3); adaptive slower in "
          f"{slower} of {len(ratios)} views; adaptive RMSE ≤ paper RMSE in {err_strict} of "
          f"{len(ratios)} views (≤ paper + 0.005 in {err_ok}).\n")
    configs = {}
    for r in rows:
        configs.setdefault(label(r), []).append(r)
    print("### Every configuration, median over the views\n")
    print("| configuration | GPU ms | RMSE | max err | samples/pixel |")
    print("|---|---|---|---|---|")
    med = {}
    for name, rs in configs.items():
        t = statistics.median(float(r["gpu_ms_median"]) for r in rs)
        e = statistics.median(float(r["rmse"]) for r in rs)
        m = statistics.median(float(r["max_err"]) for r in rs)
        s = statistics.median(float(r["samples_per_pixel"]) for r in rs)
        med[name] = (t, e)
        print(f"| {name} | {t:.1f} | {e:.3f} | {m:.0f} | {s:.1f} |")
    front = [n for n, (t, e) in med.items()
             if not any(t2 <= t and e2 <= e and (t2, e2) != (t, e) for t2, e2 in med.values())]
    print("\nPareto front (no other configuration is both faster and more accurate): "
          + ", ".join(sorted(front, key=lambda n: med[n][0])) + ".")
    passes_path = path.rsplit("/", 1)[0] + "/passes.csv"
    try:
        passes = list(csv.DictReader(open(passes_path)))
    except OSError:
        passes = []
    if passes:
        # Where the frame goes: each pass's median over the views, per configuration.
        names = list(dict.fromkeys(r["pass"] for r in passes))
        print("\n### Where the time goes: each pass, median over the views (ms)\n")
        print("| configuration | " + " | ".join(names) + " |")
        print("|---|" + "---|" * len(names))
        per = {}
        for r in passes:
            per.setdefault(r["configuration"], {}).setdefault(r["pass"], []).append(
                float(r["gpu_ms_median"]))
        for name, ps in per.items():
            cells = [f"{statistics.median(ps[n]):.2f}" if n in ps else "—" for n in names]
            print(f"| {name} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
