#!/usr/bin/python3
"""Figures of a Malpasset run (Debian's python3-gdal and python3-matplotlib: run with /usr/bin/python3).

  tools/plot_malpasset.py OUT [--case cases/malpasset] [--docs docs] [--resolution 20m]

writes DOCS/malpasset_max_depth.png (the flood_max_depth.tif map over the bed, with the gauges S6-S14) and
DOCS/malpasset_gauges.png (measured against computed maximum surface and arrival time per gauge, from OUT/gauges.csv
and the case's model_gauges.csv, arrival = the depth first above the case's arrival_depth). With --resolution 10m the
bed is malpasset_bed_10m.tif and the files are DOCS/malpasset_10m_max_depth.png and DOCS/malpasset_10m_gauges.png."""
import argparse, csv, os, re
import numpy as np
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
from osgeo import gdal

p = argparse.ArgumentParser()
p.add_argument("out")
p.add_argument("--case", default="cases/malpasset")
p.add_argument("--docs", default="docs")
p.add_argument("--resolution", default="20m", choices=["20m", "10m"])
a = p.parse_args()
prefix = "malpasset_" if a.resolution == "20m" else "malpasset_10m_"

text = open(os.path.join(a.case, "case.toml")).read()
arrival_depth = float(re.search(r"arrival_depth\s*=\s*([0-9.eE+-]+)", text).group(1))
meas = list(csv.DictReader(open(os.path.join(a.case, "model_gauges.csv"))))
rows = list(csv.reader(open(os.path.join(a.out, "gauges.csv"))))
head, data = rows[0], np.array([[float(v) for v in r] for r in rows[1:]])
t = data[:, 0]

def read(path):
    ds = gdal.Open(path)
    b = ds.GetRasterBand(1)
    v = b.ReadAsArray().astype(float)
    v[v == b.GetNoDataValue()] = np.nan
    g = ds.GetGeoTransform()
    return v, [g[0], g[0] + g[1] * ds.RasterXSize, g[3] + g[5] * ds.RasterYSize, g[3]]

bed, ext = read(os.path.join(a.case, f"malpasset_bed_{a.resolution}.tif"))
hmax, ext2 = read(os.path.join(a.out, "flood_max_depth.tif"))
fig, ax = plt.subplots(figsize=(9, 4.6))
ax.imshow(bed, extent=ext, cmap="gray", vmin=-20, vmax=150)
im = ax.imshow(hmax, extent=ext2, cmap="viridis", vmin=0, vmax=40)
fig.colorbar(im, ax=ax, shrink=0.8, label="maximum depth [m]")
for m in meas:
    ax.plot(float(m["x_m"]), float(m["y_m"]), "r^", ms=5)
    ax.annotate(m["gauge"], (float(m["x_m"]), float(m["y_m"])), xytext=(3, 4), textcoords="offset points",
                color="r", fontsize=7)
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
ax.set_title(f"Malpasset at {a.resolution[:-1]} m: maximum depth to t = {t[-1]:.0f} s")
fig.tight_layout()
fig.savefig(os.path.join(a.docs, prefix + "max_depth.png"), dpi=90)

names, ms, cs, ma, ca = [], [], [], [], []
for m in meas:
    n = m["gauge"].lower()
    d = data[:, head.index(n + "_depth")]
    s = data[:, head.index(n + "_surface")]
    names.append(m["gauge"])
    ms.append(float(m["max_surface_m"]))
    cs.append(s.max())
    ma.append(float(m["arrival_s"]))
    wet = np.nonzero(d > arrival_depth)[0]
    ca.append(t[wet[0]] if len(wet) else np.nan)
fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
x = np.arange(len(names))
a1.plot(x, ms, "ko", label="scale model")
a1.plot(x, cs, "bs", mfc="none", label=f"swsph {a.resolution[:-1]} m")
a1.set_xticks(x, names)
a1.set_ylabel("maximum surface [m]")
a1.legend()
a2.plot(x, ma, "ko", label="scale model")
a2.plot(x, ca, "bs", mfc="none", label=f"swsph {a.resolution[:-1]} m")
a2.set_xticks(x, names)
a2.set_ylabel("arrival time [s]")
mae = np.mean(np.abs(np.array(cs) - np.array(ms)))
rel = np.nanmean(np.abs(np.array(ca) - np.array(ma)) / np.array(ma))
fig.suptitle(f"Malpasset gauges S6-S14: max-surface MAE {mae:.2f} m, arrival mean relative error {100 * rel:.1f} %"
             f" (to t = {t[-1]:.0f} s)", fontsize=9)
fig.tight_layout()
fig.savefig(os.path.join(a.docs, prefix + "gauges.png"), dpi=90)
print(f"MAE {mae:.3f} m, arrival mean relative error {rel:.4f}, t_end {t[-1]:.1f} s")
