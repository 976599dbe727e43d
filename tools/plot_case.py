#!/usr/bin/python3
"""Plots what a run of `swsph run` wrote into its output directory, as PNGs in that directory.

usage: tools/plot_case.py OUT_DIR [--measured FILE] [--pair g=col ...] [--label L] [--also DIR=L ...]
                          [--particles N]
  profile_t*.csv   -> profile_t*.png     (1-D depth and speed against the analytical solution)
  gauges.csv       -> gauges.png         (gauge depths; with --measured, against the measured series,
                                          pairing gauge <name> with the column given by --pair or
                                          <name>_m; --also overlays the gauges.csv of other runs, e.g.
                                          other spacings, each labelled; --label names OUT_DIR's run)
  particles_*.csv  -> particles_*.png    (depth map of the particles; --particles N picks one, default last)
  particle_count.csv -> particle_count.png
  steady_profile.csv -> steady_profile.png (open-boundary channels: depth and discharge against the steady state)
  rest_series.csv, centre_series.csv, mass_balance.csv -> their time series
Needs Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import glob
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    return np.genfromtxt(path, delimiter=",", names=True)


def depth_and_second(f, a, exact_label, second, second_exact, second_label, title):
    """Depth (with its reference) over a second quantity along x, saved beside f as a PNG."""
    fig, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    ax[0].plot(a["x"], a["exact_depth"], "k-", lw=1, label=exact_label)
    ax[0].plot(a["x"], a["depth"], "o", ms=2.5, label="SPH")
    ax[0].set_ylabel("depth [m]")
    ax[0].legend()
    if second_exact:
        ax[1].plot(a["x"], a[second_exact], "k-", lw=1)
    ax[1].plot(a["x"], a[second], "o", ms=2.5)
    ax[1].set_ylabel(second_label)
    ax[1].set_xlabel("x [m]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(f[:-4] + ".png", dpi=110)
    plt.close(fig)


def profiles(out):
    for f in sorted(glob.glob(os.path.join(out, "profile_t*.csv"))):
        depth_and_second(f, read(f), "exact", "speed", "exact_speed", "speed [m/s]", os.path.basename(f)[:-4])


def steady_profile(out):
    f = os.path.join(out, "steady_profile.csv")
    if os.path.exists(f):
        depth_and_second(f, read(f), "steady state", "discharge", None, "u d [m²/s]",
                         "centre line at the final output")


def gauges(out, measured, pairs, label, also):
    f = os.path.join(out, "gauges.csv")
    if not os.path.exists(f):
        return
    a = read(f)
    others = [(read(os.path.join(d, "gauges.csv")), lab) for d, lab in also]
    names = [n[: -len("_depth")] for n in a.dtype.names if n.endswith("_depth")]
    m = read(measured) if measured else None
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.0 * len(names)), sharex=True)
    axes = np.atleast_1d(axes)
    for ax, n in zip(axes, names):
        if m is not None:
            col = pairs.get(n, n + "_m")
            if col in m.dtype.names:
                ax.plot(m["time_s"], m[col], "k-", lw=0.6, label=f"measured ({col})")
        for b, lab in others:
            if n + "_depth" in b.dtype.names:
                ax.plot(b["time"], b[n + "_depth"], "-", lw=0.9, label=lab)
        ax.plot(a["time"], a[n + "_depth"], "-", lw=1.2, label=label)
        ax.set_ylabel(f"{n} [m]")
        ax.legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t [s]")
    axes[-1].set_xlim(0, a["time"].max())
    fig.tight_layout()
    fig.savefig(os.path.join(out, "gauges.png"), dpi=110)
    plt.close(fig)


def particles(out, pick):
    files = sorted(glob.glob(os.path.join(out, "particles_*.csv")))
    if not files:
        return
    f = files[-1] if pick is None else os.path.join(out, f"particles_{pick:04d}.csv")
    a = read(f)
    fig, ax = plt.subplots(figsize=(8, 4))
    sc = ax.scatter(a["x"], a["y"], c=a["depth"], s=1.5, cmap="viridis", linewidths=0)
    fig.colorbar(sc, ax=ax, label="depth [m]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{os.path.basename(f)[:-4]}: {len(a)} particles")
    fig.tight_layout()
    fig.savefig(f[:-4] + ".png", dpi=120)
    plt.close(fig)


def series(out, name, columns, ylabel):
    f = os.path.join(out, name)
    if not os.path.exists(f):
        return
    a = read(f)
    fig, ax = plt.subplots(figsize=(7, 3))
    for c in columns:
        if c in a.dtype.names:
            ax.plot(a[a.dtype.names[0]], a[c], label=c)
    ax.set_xlabel(a.dtype.names[0])
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(f[:-4] + ".png", dpi=110)
    plt.close(fig)


def main(argv):
    if not argv or argv[0].startswith("-"):
        print(__doc__)
        return 2
    out = argv[0]
    measured, pick, pairs, label, also = None, None, {}, "SPH", []
    args = iter(argv[1:])
    for a in args:
        if a == "--measured":
            measured = next(args)
        elif a == "--particles":
            pick = int(next(args))
        elif a == "--pair":  # --pair h1=h3_m
            k, _, v = next(args).partition("=")
            pairs[k] = v
        elif a == "--label":
            label = next(args)
        elif a == "--also":  # --also out/box005=0.005 m
            d, _, lab = next(args).partition("=")
            also.append((d, lab or d))
    profiles(out)
    gauges(out, measured, pairs, label, also)
    particles(out, pick)
    series(out, "particle_count.csv", ["particles"], "fluid particles")
    steady_profile(out)
    series(out, "rest_series.csv", ["max_surface_deviation", "max_speed"], "max |eta - eta0| [m], max |u| [m/s]")
    series(out, "centre_series.csv", ["centre_depth", "exact_centre_depth"], "centre depth [m]")
    series(out, "mass_balance.csv", ["relative_drift"], "relative mass drift")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
