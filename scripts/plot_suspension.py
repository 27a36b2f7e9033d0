#!/usr/bin/python3
"""Suspension rheology (issue 13, docs/validation.md 5.8): the runs of scripts/study_suspension.sh.

    /usr/bin/python3 scripts/plot_suspension.py OUT_DIR FIGURE_PREFIX

For each run directory under OUT_DIR that has suspension.csv (ht15, ht25, ht35, stiff25 in
that order, any others after), prints the late means (the last third of the samples) of the
relative apparent viscosity, tube and discharge hematocrit and their ratio and the cell-free
layer at each wall, next to Pries' in-vitro laws for a tube of the channel's width (a 3D
yardstick: Pries et al. 1990, Fahraeus effect; Pries et al. 1992, relative apparent viscosity),
and draws FIGURE_PREFIX_series.png (mu_app / mu and the cell-free layer against time, from the
uniform start) and FIGURE_PREFIX_profile.png (the velocity profile and where the cells are,
averaged over the last third of the frames, against the plasma's Poiseuille profile; and the
cells' share of the particles within 2 um of a wall against time: the layer forming).
"""
import json
import math
import os
import sys

import numpy as np

from csv_table import read_csv  # noqa: E402  (scripts/csv_table.py, beside this file)

ORDER = ["ht15", "ht25", "ht35", "stiff25"]


def pries_viscosity(hd, d_um):
    """Relative apparent viscosity in a glass tube of diameter d_um (Pries et al. 1992, in vitro)."""
    eta45 = 220 * math.exp(-1.3 * d_um) + 3.2 - 2.44 * math.exp(-0.06 * d_um ** 0.645)
    s = 1 / (1 + 1e-11 * d_um ** 12)
    c = (0.8 + math.exp(-0.075 * d_um)) * (-1 + s) + s
    return 1 + (eta45 - 1) * ((1 - hd) ** c - 1) / ((1 - 0.45) ** c - 1)


def pries_fahraeus(hd, d_um):
    """Tube over discharge hematocrit in a tube of diameter d_um (Pries et al. 1990)."""
    return hd + (1 - hd) * (1 + 1.7 * math.exp(-0.35 * d_um) - 0.6 * math.exp(-0.01 * d_um))


def mean_profile(p, times):
    """The profile (y, vx, cell_fraction) of suspension_profile.csv averaged over these frames."""
    sel = np.isin(p["time"], times)
    y = np.unique(p["y"][sel])
    rows = [sel & (p["y"] == yy) for yy in y]
    return y, np.array([p["vx"][r].mean() for r in rows]), np.array([p["cell_fraction"][r].mean() for r in rows])


def label(ax, xlabel, ylabel, title, **legend):
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(**legend)


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    out_dir, prefix = sys.argv[1], sys.argv[2]
    names = [n for n in ORDER if os.path.exists(os.path.join(out_dir, n, "suspension.csv"))]
    names += sorted(n for n in os.listdir(out_dir)
                    if n not in names and os.path.exists(os.path.join(out_dir, n, "suspension.csv")))
    if not names:
        raise SystemExit(f"{out_dir}: no run with suspension.csv")
    runs = {}
    for n in names:
        d = os.path.join(out_dir, n)
        s = read_csv(os.path.join(d, "suspension.csv"))
        summary = {}  # a run still going has none yet: its rows so far are shown
        if os.path.exists(os.path.join(d, "summary.json")):
            with open(os.path.join(d, "summary.json")) as f:
                summary = json.load(f)
        with open(os.path.join(d, "config.resolved.toml")) as f:
            cfg = f.read()
        width = float(cfg.split("[domain]")[1].split("width = ")[1].split("\n")[0])
        runs[n] = (s, summary, width, read_csv(os.path.join(d, "suspension_profile.csv")))
    # Where the cells are: the share of the particles within BAND of either wall that belong to
    # a cell (suspension_profile.csv, every frame), relative to the share over the whole width.
    band = 2e-6
    wall_share = {}
    for n, (_, _, width, p) in runs.items():
        times = np.unique(p["time"])
        near, whole = [], []
        for t in times:
            sel = p["time"] == t
            y, f = p["y"][sel], p["cell_fraction"][sel]
            near.append(f[(y < band) | (y > width - band)].mean())
            whole.append(f.mean())
        wall_share[n] = (times, np.array(near), np.array(whole))
    # The cell-free layer as the edge of the time-averaged cell distribution: from each wall, the
    # distance to the first bin of the late frames' mean profile where more than 1 % of the
    # particles belong to a cell (a cell's membrane and cytoplasm).
    edge = {}
    for n, (_, _, width, p) in runs.items():
        times = np.unique(p["time"])
        out = []
        for when in (times[:1], times[times >= times[-1] * 2 / 3]):
            y, _, f = mean_profile(p, when)
            h = y[1] - y[0]
            occupied = np.nonzero(f > 0.01)[0]
            out.append((y[occupied[0]] - h / 2, width - (y[occupied[-1]] + h / 2)) if len(occupied) else (np.nan, np.nan))
        edge[n] = out
    print("cell-free layer from the edge of the mean cell distribution (share > 1 %), bottom / top (um):")
    for n, (start, late) in edge.items():
        print(f"  {n}: t = 0: {start[0]*1e6:.2f} / {start[1]*1e6:.2f}; late frames: {late[0]*1e6:.2f} / {late[1]*1e6:.2f}")
    print(f"cells' share of the particles within {band*1e6:.0f} um of a wall over their share across the channel "
          "(1: uniform, 0: a cell-free band):")
    for n, (times, near, whole) in wall_share.items():
        late = times >= times[-1] * 2 / 3
        print(f"  {n}: t = 0: {near[0] / whole[0]:.3f}; late frames ({times[late][0]*1e3:.0f}-{times[-1]*1e3:.0f} ms): "
              f"{np.mean(near[late] / whole[late]):.3f}")
    print("| run | cells | Ht (tube) | Hd (discharge) | Ht/Hd | mu_app/mu | CFL bottom (um) | CFL top (um) "
          "| CFL at t=0 (um) | t_end (ms) | max wrong side | max area change | Pries: mu_rel at Hd | Pries: Ht/Hd |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for n, (s, summary, width, _) in runs.items():
        t = s["time"]
        late = t >= t[-1] * 2 / 3
        m = {k: float(np.nanmean(s[k][late])) for k in ("tube_hematocrit", "discharge_hematocrit",
                                                         "tube_to_discharge", "relative_apparent_viscosity",
                                                         "cell_free_layer_bottom", "cell_free_layer_top")}
        d_um = width * 1e6
        hd = m["discharge_hematocrit"]
        ncell = summary.get("cells", summary.get("cell_count", "?"))
        if isinstance(ncell, list):
            ncell = len(ncell)
        print(f"| {n} | {ncell} | {m['tube_hematocrit']:.3f} | {hd:.3f} | {m['tube_to_discharge']:.3f} | "
              f"{m['relative_apparent_viscosity']:.3f} | {m['cell_free_layer_bottom']*1e6:.2f} | "
              f"{m['cell_free_layer_top']*1e6:.2f} | {s['cell_free_layer_bottom'][0]*1e6:.2f} / "
              f"{s['cell_free_layer_top'][0]*1e6:.2f} | {t[-1]*1e3:.1f} | {summary.get('max_wrong_side', '?')} | "
              f"{summary.get('max_area_change', float('nan')):.2e} | {pries_viscosity(hd, d_um):.3f} | "
              f"{pries_fahraeus(hd, d_um):.3f} |")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.2))
    for n, (s, _, _, _) in runs.items():
        t = s["time"] * 1e3
        line, = a.plot(t[1:], s["relative_apparent_viscosity"][1:], label=n)
        b.plot(t, s["cell_free_layer_bottom"] * 1e6, color=line.get_color(), label=f"{n} bottom")
        b.plot(t, s["cell_free_layer_top"] * 1e6, "--", color=line.get_color(), label=f"{n} top")
        c.plot(t[1:], s["tube_to_discharge"][1:], color=line.get_color(), label=n)
    a.set_ylim(1, None)
    label(a, "t (ms)", "mu_app / mu_plasma", "relative apparent viscosity", fontsize=8)
    label(b, "t (ms)", "cell_free_layer_bottom, _top (um)",
          "suspension.csv: wall to nearest membrane point, per 1 um column", fontsize=7, ncol=2)
    c.set_ylim(0.5, 1.2)
    c.axhline(1, color="0.6", lw=0.8)
    label(c, "t (ms)", "Ht / Hd", "Fahraeus effect", fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + "_series.png", dpi=110)
    print(f"wrote {prefix}_series.png")

    fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.2))
    for n, (times, near, whole) in wall_share.items():
        c.plot(times * 1e3, near / whole, "o-", ms=3, label=n)
    c.axhline(1, color="0.6", lw=0.8)
    c.set_ylim(0, None)
    label(c, "t (ms)", f"cell share within {band*1e6:.0f} um of a wall / mean", "the cell-free layer forming",
          fontsize=8)
    for n, (_, summary, width, p) in runs.items():
        times = np.unique(p["time"])
        y, vx, frac = mean_profile(p, times[times >= times[-1] * 2 / 3])
        line, = a.plot(y * 1e6, vx * 1e3, label=n)
        b.plot(y * 1e6, frac, color=line.get_color(), label=n)
    umax = summary.get("plasma_max_speed_no_cell_m_per_s")
    if umax:
        yy = np.linspace(0, width, 200)
        a.plot(yy * 1e6, 4 * umax * yy / width * (1 - yy / width) * 1e3, "k:", label="plasma alone (Poiseuille)")
    label(a, "y (um)", "vx (mm/s)", "velocity across the channel (late frames)", fontsize=8)
    label(b, "y (um)", "share of particles in a cell", "where the cells are (late frames)", fontsize=8)
    fig.tight_layout()
    fig.savefig(prefix + "_profile.png", dpi=110)
    print(f"wrote {prefix}_profile.png")


if __name__ == "__main__":
    main()
