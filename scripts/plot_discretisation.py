#!/usr/bin/python3
"""The particle discretisation of cell runs side by side (issue 17; docs/validation.md 3.6):

  top row     the frame at time T of each run, zoomed on the cell: plasma (blue), cytoplasm
              (red), membrane (black), each fluid particle's area scaled down where it has a
              neighbour closer than 0.5 dx (a clump shows as a pair of small dots)
  bottom row  series.csv of each run: nearest-neighbour 1st percentile and minimum, largest
              empty disc (dx), and the density deviation's 99th percentile per phase (%),
              against time, with the issue's thresholds dashed

    /usr/bin/python3 scripts/plot_discretisation.py --out FIG.png --time T RUN_DIR[=LABEL] ...
"""
import argparse
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from csv_table import read_csv  # noqa: E402  (scripts/csv_table.py, beside this file)


def read_vtu(path):
    root = ET.parse(path).getroot()
    arrays = {}
    for da in root.iter("DataArray"):
        vals = np.array(da.text.split(), dtype=float) if da.text else np.zeros(0)
        comps = int(da.get("NumberOfComponents", "1"))
        arrays[da.get("Name") or "points"] = vals.reshape(-1, comps) if comps > 1 else vals
    return arrays["points"][:, :2].copy(), arrays


def frame_at(run, t):
    root = ET.parse(run / "run.pvd").getroot()
    best = min(root.iter("DataSet"), key=lambda d: abs(float(d.get("timestep")) - t))
    return run / best.get("file"), float(best.get("timestep"))


def resolved(run, section, key):
    import tomllib
    with open(run / "config.resolved.toml", "rb") as f:
        return tomllib.load(f)[section][key]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", required=True)
    ap.add_argument("--time", type=float, default=1e9)
    a = ap.parse_args()
    runs = []
    for r in a.runs:
        path, _, label = r.partition("=")
        runs.append((Path(path), label or Path(path).name))
    fig, axes = plt.subplots(2, len(runs), figsize=(4.2 * len(runs), 6.4), squeeze=False)
    colours = {0: "tab:blue", 1: "tab:red", 2: "black"}
    for col, (run, label) in enumerate(runs):
        dx = resolved(run, "fluid", "spacing")
        length = resolved(run, "domain", "length")
        vtu, t = frame_at(run, a.time)
        xy, arr = read_vtu(vtu)
        ph = arr["phase"].astype(int)
        mem = xy[ph == 2]
        cx = mem[:, 0].mean()
        d = xy[:, 0] - cx
        xy[:, 0] = cx + d - length * np.round(d / length)  # the image nearest to the cell
        ax = axes[0, col]
        fluid = np.where(ph < 2)[0]
        f = xy[fluid]
        dd = f[:, None, :] - f[None, :, :]
        dd[..., 0] -= length * np.round(dd[..., 0] / length)
        r = np.sqrt((dd ** 2).sum(-1))
        np.fill_diagonal(r, np.inf)
        nn = r.min(1) / dx
        for k in (0, 1):
            m = ph[fluid] == k
            ax.scatter(f[m, 0] * 1e6, f[m, 1] * 1e6, s=np.where(nn[m] < 0.5, 1.0, 5.0), c=colours[k], lw=0)
        ax.plot(mem[:, 0] * 1e6, mem[:, 1] * 1e6, ".", ms=2.5, color="black")
        ax.set_xlim((cx - 6e-6) * 1e6, (cx + 6e-6) * 1e6)
        ax.set_aspect("equal")
        ax.set_title(f"{label}, t = {t * 1e3:.3g} ms", fontsize=9)
        ax.set_xlabel("x (um)")
        ax.set_ylabel("y (um)")
        s = read_csv(run / "series.csv")
        ax = axes[1, col]
        tm = s["time"] * 1e3
        ax.plot(tm, s["nn_p1"], label="nn 1st pct (dx)")
        ax.plot(tm, s["nn_min"], label="nn min (dx)")
        ax.plot(tm, s["empty_disc"], label="empty disc (dx)")
        for y in (0.5, 0.7, 1.5):
            ax.axhline(y, ls="--", lw=0.6, color="grey")
        ax.set_ylim(0, 2.8)
        ax.set_xlabel("t (ms)")
        ax2 = ax.twinx()
        for name, c in (("plasma", "tab:blue"), ("cytoplasm", "tab:red")):
            ax2.plot(tm, 100 * s[name + "_density_dev_p99"], ":", color=c, label=name + " density p99 (%)")
        ax2.axhline(1.0, ls="--", lw=0.6, color="tab:red")
        ax2.set_ylim(0, 14)
        if col == 0:
            ax.legend(fontsize=7, loc="upper left")
            ax2.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(a.out, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
