#!/usr/bin/python3
"""Splits each gauge's NMAE (as in metrics.json) into the parts that come from windows of time.

usage: tools/gauge_errors.py OUT_DIR [OUT_DIR ...] --measured FILE [--pair h1=h3_m ...] [--windows 0,0.9,1.8,6]

For each run directory (holding gauges.csv) and each gauge <g> with a measured column (<g>_m, or the one
given by --pair), prints a markdown row: the total NMAE, i.e. mean |computed - measured| over the measured
samples in the first and last window edge (computed series linearly interpolated) divided by the measured
peak there, then the share of it each window contributes. The shares add up to the total, so the row shows
where in time a gauge's error is made. The total agrees with metrics.json's <g>_nmae to interpolation
round-off when the windows span 0-6 s.
Needs Debian's python3-numpy (run with /usr/bin/python3).
"""
import os
import sys

import numpy as np


def read(path):
    if not os.path.exists(path):
        sys.exit(f"gauge_errors: {path}: no such file")
    return np.genfromtxt(path, delimiter=",", names=True)


def main(argv):
    runs, measured, pairs, edges = [], None, {}, [0.0, 0.9, 1.8, 6.0]
    args = iter(argv)
    for a in args:
        if a == "--measured":
            measured = next(args)
        elif a == "--pair":
            k, _, v = next(args).partition("=")
            pairs[k] = v
        elif a == "--windows":
            edges = [float(x) for x in next(args).split(",")]
        elif a.startswith("-"):
            print(__doc__)
            return 2
        else:
            runs.append(a)
    if not runs or measured is None or len(edges) < 2 or sorted(edges) != edges:
        print(__doc__)
        return 2
    m = read(measured)
    tm = m["time_s"]
    head = " | ".join(f"{edges[i]:g}-{edges[i + 1]:g} s" for i in range(len(edges) - 1))
    print(f"| run | gauge | NMAE | {head} |")
    print("|---|---|---|" + "---|" * (len(edges) - 1))
    for run in runs:
        a = read(os.path.join(run, "gauges.csv"))
        names = [n[: -len("_depth")] for n in a.dtype.names if n.endswith("_depth")]
        for g in names:
            col = pairs.get(g, g + "_m")
            if col not in m.dtype.names:
                continue
            keep = (tm >= edges[0]) & (tm <= edges[-1])
            t, hm = tm[keep], m[col][keep]
            hc = np.interp(t, a["time"], a[g + "_depth"])
            err = np.abs(hc - hm) / hm.max()
            total = err.mean()
            parts = []
            for i in range(len(edges) - 1):
                w = (t >= edges[i]) & ((t < edges[i + 1]) if i + 2 < len(edges) else (t <= edges[i + 1]))
                parts.append(err[w].sum() / len(err))
            cells = " | ".join(f"{100 * p:.1f} %" for p in parts)
            print(f"| {os.path.basename(os.path.normpath(run))} | {g} | {100 * total:.1f} % | {cells} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
