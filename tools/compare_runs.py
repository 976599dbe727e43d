#!/usr/bin/python3
"""Compares two runs of the same case (e.g. with and without particle merging).

usage: compare_runs.py REF_DIR RUN_DIR [--png FILE]
Prints a markdown table: wall time, steps, particle counts (initial, final, max) from run_summary.json and
particle_count.csv, and the differences of RUN from REF in the gauge series (gauges.csv: RMS and max of each
depth column over the common output times, relative to REF's max depth there) and in the final centre-line
probe (probe_*.csv: RMS and max depth difference at the last time). With --png, draws particle count over
time for both runs.
"""
import csv
import json
import math
import os
import sys


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def main(argv):
    png = None
    if "--png" in argv:
        k = argv.index("--png")
        png = argv[k + 1]
        argv = argv[:k] + argv[k + 2:]
    if len(argv) != 2:
        print(__doc__)
        return 2
    ref, run = argv
    out = []
    summaries = [json.load(open(os.path.join(d, "run_summary.json"))) for d in (ref, run)]
    counts = [read_csv(os.path.join(d, "particle_count.csv")) for d in (ref, run)]
    metrics = [json.load(open(os.path.join(d, "metrics.json"))) for d in (ref, run)]
    out.append("| quantity | %s | %s |" % (os.path.basename(ref.rstrip("/")), os.path.basename(run.rstrip("/"))))
    out.append("|---|---|---|")
    out.append("| wall time [s] | %.1f | %.1f |" % (summaries[0]["wall_seconds"], summaries[1]["wall_seconds"]))
    out.append("| steps | %d | %d |" % (summaries[0]["steps"], summaries[1]["steps"]))
    for label, key in (("particles, initial", "particles_initial"), ("particles, final", "particles_final"),
                       ("splits", "splits_total"), ("merges", "merges_total"),
                       ("mass balance error", "mass_relative_drift"), ("wall crossings", "wall_crossings")):
        vals = [m.get(key) for m in metrics]
        out.append("| %s | %s | %s |" % (label, *("n/a" if v is None else "%.4g" % v for v in vals)))
    peak = [max(int(r["particles"]) for r in c) for c in counts]
    out.append("| particles, max over outputs | %d | %d |" % tuple(peak))
    # Particle-steps: integrate the count over steps approximately by the mean count.
    mean = [sum(int(r["particles"]) for r in c) / len(c) for c in counts]
    out.append("| particles, mean over outputs | %.0f | %.0f |" % tuple(mean))
    print("\n".join(out))
    print()
    # Gauges.
    g = [read_csv(os.path.join(d, "gauges.csv")) for d in (ref, run)]
    if g[0] and g[1]:
        times = {round(float(r["time"]), 9): r for r in g[1]}
        cols = [c for c in g[0][0] if c.endswith("_depth")]
        print("| gauge | max depth (ref) [m] | RMS difference [m] | max difference [m] | RMS / max |")
        print("|---|---|---|---|---|")
        for c in cols:
            diffs, peak_ref = [], 0.0
            for r in g[0]:
                t = round(float(r["time"]), 9)
                if t in times:
                    diffs.append(float(times[t][c]) - float(r[c]))
                    peak_ref = max(peak_ref, float(r[c]))
            rms = math.sqrt(sum(d * d for d in diffs) / len(diffs))
            mx = max(abs(d) for d in diffs)
            print("| %s | %.4f | %.2e | %.2e | %.1f %% |" % (c[:-6], peak_ref, rms, mx, 100 * rms / peak_ref if peak_ref else 0))
        print()
    probes = sorted(f for f in os.listdir(ref) if f.startswith("probe_") and f.endswith(".csv"))
    for p in probes:
        a, b = read_csv(os.path.join(ref, p)), read_csv(os.path.join(run, p))
        tl = max(float(r["time"]) for r in a)
        da = [float(r["depth"]) for r in a if abs(float(r["time"]) - tl) < 1e-9]
        db = [float(r["depth"]) for r in b if abs(float(r["time"]) - tl) < 1e-9]
        d = [y - x for x, y in zip(da, db)]
        rms = math.sqrt(sum(v * v for v in d) / len(d))
        print("%s at t = %g s: RMS depth difference %.2e m, max %.2e m (ref max depth %.4f m, RMS/max %.1f %%)"
              % (p[6:-4], tl, rms, max(abs(v) for v in d), max(da), 100 * rms / max(da)))
    if png:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(6, 3.5))
        for c, label in zip(counts, (os.path.basename(ref.rstrip("/")), os.path.basename(run.rstrip("/")))):
            ax.plot([float(r["time"]) for r in c], [int(r["particles"]) for r in c], marker="o", label=label)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("fluid particles")
        ax.grid(True, alpha=0.3)
        ax.legend()
        fig.tight_layout()
        fig.savefig(png, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
