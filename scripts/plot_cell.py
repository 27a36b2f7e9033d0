#!/usr/bin/python3
"""Figures of a cell run (rbcsph run cases/poiseuille.toml or cases/shear.toml), like the paper's
(with several cells the one-cell figures show cell 0, and cells.png shows them all, coloured
by cell; suspension.png the rheology of suspension.csv):

  outlines.png   the membrane at the frame times (paper Fig. 5 for Poiseuille: the shape at
                 0, 2, ..., 10 ms side by side; Fig. 6 for shear: the tagged particle 0, the
                 paper's black dot, moving round the membrane)
  velocity.png   the velocity field of plasma and cytoplasm at one frame (paper Fig. 7), and the
                 cytoplasm's velocity relative to the cell (its circulation)
  cell_series.png  cell velocity (with the plasma's mean and max), inclination, tagged
                 material angle (unwrapped) and deformation index against time
  cell_vessel.png  among [[wall]] bodies (cell_vessel.csv): the cell's outlines in the vessel as
                 it passes the throat, and its speed, deformation index and energy against x
                 with the vessel's gap (walls drawn as their particles, walls.csv)
  phases.png     among [[wall]] bodies: the particles of the first frame coloured by phase

    /usr/bin/python3 scripts/plot_cell.py RUN_DIR [--velocity-time T]
"""
import json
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
        name = da.get("Name")
        vals = np.array(da.text.split(), dtype=float) if da.text else np.zeros(0)
        comps = int(da.get("NumberOfComponents", "1"))
        if name is None:  # the Points array
            name = "points"
        arrays[name] = vals.reshape(-1, comps) if comps > 1 else vals
    return arrays


def frames_of(run):
    root = ET.parse(run / "run.pvd").getroot()
    return [(float(d.get("timestep")), run / d.get("file")) for d in root.iter("DataSet")]


def draw_walls(ax, run, cfg, shift=0.0):
    """The walls as they are: their particles (walls.csv) for [[wall]] bodies, else the plates."""
    if (run / "walls.csv").exists():
        w = read_csv(run / "walls.csv")
        ax.plot((w["x"] - shift) * 1e6, w["y"] * 1e6, ".", color="k", ms=1.2)
        return
    ax.axhline(0, color="k", lw=2)
    ax.axhline(cfg["width"] * 1e6, color="k", lw=2)


def outlines(run, cfg, mem, out):
    times = np.unique(mem["time"])
    L = cfg["length"]
    W = cfg["width"]
    fig, ax = plt.subplots(figsize=(10, 3.2) if cfg["poiseuille"] else (6.4, 4.0))
    if cfg["poiseuille"]:
        # Side by side as in the paper's Figure 5: pick 6 frames evenly spread over the run.
        pick = times[np.linspace(0, len(times) - 1, min(6, len(times))).round().astype(int)]
        for k, t in enumerate(pick):
            m = mem["time"] == t
            x, y = mem["x"][m], mem["y"][m]
            x0 = x.mean()
            xs = (x - x0) * 1e6 + k * 9.0
            ax.fill(np.append(xs, xs[0]), np.append(y, y[0]) * 1e6, color="tab:red", alpha=0.35)
            ax.plot(np.append(xs, xs[0]), np.append(y, y[0]) * 1e6, "-", color="tab:red", lw=1)
            ax.text(k * 9.0, -1.0, f"{t * 1e3:.1f} ms", ha="center", fontsize=9)
        if (run / "walls.csv").exists():
            ax.axhline(0, color="k", lw=0.5, ls=":")
            ax.axhline(W * 1e6, color="k", lw=0.5, ls=":")
        else:
            ax.axhline(0, color="k", lw=2)
            ax.axhline(W * 1e6, color="k", lw=2)
        ax.set_xlim(-5, 9.0 * (len(pick) - 1) + 5)
        ax.set_ylim(-1.8, W * 1e6 + 0.5)
        ax.set_title("Cell shape in Poiseuille flow (flow to the right), paper Fig. 5")
    else:
        pick = times[np.linspace(0, len(times) - 1, min(5, len(times))).round().astype(int)]
        colors = plt.cm.viridis(np.linspace(0, 0.9, len(pick)))
        for t, col in zip(pick, colors):
            m = mem["time"] == t
            x, y = mem["x"][m] * 1e6, mem["y"][m] * 1e6
            ax.plot(np.append(x, x[0]), np.append(y, y[0]), "-", color=col, lw=1, label=f"{t * 1e3:.2f} ms")
            ax.plot(x[0], y[0], "o", color="k", ms=6)
            ax.plot(x[0], y[0], "o", color=col, ms=3)
        draw_walls(ax, run, cfg)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_title("Tank-treading: tagged particle 0 (dots) moves clockwise, paper Fig. 6")
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    fig.tight_layout()
    fig.savefig(out / "outlines.png", dpi=130)
    plt.close(fig)


def velocity(run, cfg, cell, t_want, out):
    frames = frames_of(run)
    if not frames:
        return
    t, path = min(frames, key=lambda f: abs(f[0] - t_want))
    a = read_vtu(path)
    pts, vel, phase = a["points"], a["velocity"], a["phase"].astype(int)
    k = np.argmin(np.abs(cell["time"] - t))
    cx, cy = cell["x"][k], cell["y"][k]
    vcx, vcy = cell["vx"][k], cell["vy"][k]
    L = cfg["length"]
    x = pts[:, 0] - cx
    x -= L * np.round(x / L)  # centre the cell
    y = pts[:, 1]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    fluid = (phase == 0) | (phase == 1)
    sub = fluid & ((np.arange(len(x)) % 2) == 0)
    speed = np.hypot(vel[:, 0], vel[:, 1])
    q = a1.quiver(x[sub] * 1e6, y[sub] * 1e6, vel[sub, 0], vel[sub, 1], speed[sub], cmap="viridis", scale_units="xy",
                  angles="xy", width=0.002)
    fig.colorbar(q, ax=a1, label="speed (m/s)")
    mem = phase == 2
    order = np.argsort(a["id"][mem])
    mx, my = x[mem][order] * 1e6, y[mem][order] * 1e6
    for ax in (a1, a2):
        ax.plot(np.append(mx, mx[0]), np.append(my, my[0]), "r-", lw=1.2)
        ax.set_aspect("equal")
        ax.set_xlabel("x - x_cell (um)")
        ax.set_ylabel("y (um)")
    a1.set_title(f"Velocity field, plasma and cytoplasm, t = {t * 1e3:.3g} ms (paper Fig. 7)", fontsize=9)
    cyto = phase == 1
    a2.quiver(x[cyto] * 1e6, y[cyto] * 1e6, vel[cyto, 0] - vcx, vel[cyto, 1] - vcy, color="tab:blue",
              angles="xy", width=0.003)
    a2.set_title("Cytoplasm velocity relative to the cell", fontsize=9)
    a2.set_xlim(mx.min() - 0.5, mx.max() + 0.5)
    a2.set_ylim(my.min() - 0.5, my.max() + 0.5)
    fig.tight_layout()
    fig.savefig(out / "velocity.png", dpi=130)
    plt.close(fig)


def series(cell, cfg, summary, out):
    t = cell["time"] * 1e3
    fig, ax = plt.subplots(2, 2, figsize=(10, 6.4))
    ax[0, 0].plot(t, cell["vx"] * 1e3, label="cell (membrane mean)")
    ax[0, 0].plot(t, cell["plasma_mean_vx"] * 1e3, "--", label="plasma mean")
    ax[0, 0].plot(t, cell["plasma_max_vx"] * 1e3, ":", label="plasma max")
    ax[0, 0].set_ylabel("x-velocity (mm/s)")
    ax[0, 0].legend(fontsize=8)
    ax[0, 1].plot(t, np.degrees(cell["inclination"]))
    ax[0, 1].set_ylabel("inclination of the major axis (deg)")
    phi = np.unwrap(cell["tagged_material_angle"])
    ax[1, 0].plot(t, np.degrees(phi - phi[0]), label="material angle phi (measured)")
    ks = summary.get("keller_skalak_rate_rad_per_s", 0.0)
    if cfg["shear"] and ks:
        ax[1, 0].plot(t, np.degrees(ks * cell["time"]), "--", label="Keller-Skalak rate")
    ax[1, 0].set_ylabel("tagged particle 0: angle advance (deg)")
    ax[1, 0].legend(fontsize=8)
    ax[1, 1].plot(t, cell["deformation_index"], label="deformation index (L-W)/(L+W)")
    if cfg["poiseuille"]:
        ax[1, 1].plot(t, cell["rear_depth"] / cell["length"], label="rear depth / L")
        ax[1, 1].plot(t, cell["front_depth"] / cell["length"], label="front depth / L")
    ax[1, 1].legend(fontsize=8)
    for a in ax.flat:
        a.set_xlabel("time (ms)")
    fig.tight_layout()
    fig.savefig(out / "cell_series.png", dpi=130)
    plt.close(fig)


def vessel_of(run, cfg, mem, summary):
    """cell_vessel.png for cell 0 of cell_vessel.csv."""
    vessel(run, cfg, mem, summary, run, select(read_csv(run / "cell_vessel.csv"), 0))


def vessel(run, cfg, mem, summary, out, v=None):
    """The cell in a vessel of [[wall]] bodies: outlines as it passes, metrics against x."""
    if v is None:
        v = read_csv(run / "cell_vessel.csv")
    L = cfg["length"]
    fig, ax = plt.subplots(4, 1, figsize=(10, 10), gridspec_kw={"height_ratios": [2.2, 1, 1, 1]}, sharex=True)
    w = read_csv(run / "walls.csv")
    # Outlines unwrapped along x; the walls drawn over every period the cell crosses.
    times = np.unique(mem["time"])
    pick = times[np.linspace(0, len(times) - 1, min(8, len(times))).round().astype(int)]
    xmin, xmax = mem["x"].min(), mem["x"].max()
    for k in range(int(np.floor(xmin / L)) - 1, int(np.ceil(xmax / L)) + 1):
        ax[0].plot((w["x"] + k * L) * 1e6, w["y"] * 1e6, ".", color="k", ms=1.0)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(pick)))
    for t, col in zip(pick, colors):
        m = mem["time"] == t
        x, y = mem["x"][m] * 1e6, mem["y"][m] * 1e6
        ax[0].fill(np.append(x, x[0]), np.append(y, y[0]), color=col, alpha=0.5, label=f"{t * 1e3:.2f} ms")
    throat = summary.get("throat_x_m")
    ax[0].set_xlim(xmin * 1e6 - 2, xmax * 1e6 + 2)
    ax[0].set_aspect("equal")
    ax[0].set_ylabel("y (um)")
    ax[0].legend(fontsize=7, ncol=4, loc="upper right")
    ax[0].set_title("the cell through the stenosis (flow to the right)", fontsize=9)
    x = v["x"] * 1e6
    ax[1].plot(x, v["vx"] * 1e3)
    ax[1].set_ylabel("cell speed (mm/s)")
    a = ax[1].twinx()
    a.plot(x, v["gap"] * 1e6, ":", color="tab:red")
    a.set_ylabel("gap at the cell (um)", color="tab:red")
    ax[2].plot(x, v["deformation_index"])
    ax[2].set_ylabel("deformation index")
    ax[3].plot(x, v["E"] / v["E"][0])
    ax[3].set_ylabel("energy / initial")
    ax[3].set_xlabel("cell centroid x (um)")
    for a in ax[1:]:
        if throat is not None:
            a.axvline(throat * 1e6, color="grey", ls="--", lw=0.8)
    fig.tight_layout()
    fig.savefig(out / "cell_vessel.png", dpi=130)
    plt.close(fig)


def select(table, k):
    """The rows of cell `k` of a table with a `cell` column (all rows if it has none)."""
    if "cell" not in table:
        return table
    m = table["cell"] == k
    return {n: v[m] for n, v in table.items()}


def cells(run, cfg, mem, out):
    """Several cells: every outline at the first and the last frame (and two between), each
    cell in its own colour, its number at its centre; the walls drawn."""
    ids = np.unique(mem["cell"]).astype(int)
    times = np.unique(mem["time"])
    pick = times[np.linspace(0, len(times) - 1, min(4, len(times))).round().astype(int)]
    L, W = cfg["length"], cfg["width"]
    fig, axes = plt.subplots(len(pick), 1, figsize=(10, 1.2 + len(pick) * 10 * W / L), squeeze=False)
    colors = plt.cm.tab20(np.linspace(0, 1, max(len(ids), 2)))
    for ax, t in zip(axes[:, 0], pick):
        for k in ids:
            m = (mem["time"] == t) & (mem["cell"] == k)
            x, y = mem["x"][m], mem["y"][m]
            shift = L * np.floor(x.mean() / L)  # the period the cell is in, wrapped back
            xs = np.append(x, x[0]) - shift
            ys = np.append(y, y[0])
            for image in (-L, 0.0, L):  # a cell across the seam shows on both sides
                ax.fill((xs + image) * 1e6, ys * 1e6, color=colors[k % len(colors)], alpha=0.6, lw=0)
            ax.text((x.mean() - shift) * 1e6, y.mean() * 1e6, str(k), ha="center", va="center", fontsize=6)
        draw_walls(ax, run, cfg)
        ax.set_xlim(0, L * 1e6)
        ax.set_ylim(-0.5, W * 1e6 + 0.5)
        ax.set_aspect("equal")
        ax.set_ylabel("y (um)")
        ax.set_title(f"{len(ids)} cells, t = {t * 1e3:.3g} ms (coloured by cell)", fontsize=9)
    axes[-1, 0].set_xlabel("x (um)")
    fig.tight_layout()
    fig.savefig(out / "cells.png", dpi=130)
    plt.close(fig)


def suspension(run, out):
    """suspension.csv: the rheology of a suspension against time."""
    s = read_csv(run / "suspension.csv")
    t = s["time"] * 1e3
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.2))
    ax[0].plot(t, s["relative_apparent_viscosity"])
    ax[0].set_ylabel("mu_app / mu_plasma")
    ax[1].plot(t, s["tube_hematocrit"], label="tube")
    ax[1].plot(t, s["discharge_hematocrit"], label="discharge")
    ax[1].legend(fontsize=7)
    ax[1].set_ylabel("hematocrit")
    ax[2].plot(t, s["cell_free_layer_bottom"] * 1e6, label="bottom")
    ax[2].plot(t, s["cell_free_layer_top"] * 1e6, label="top")
    ax[2].legend(fontsize=7)
    ax[2].set_ylabel("cell-free layer (um)")
    for a in ax:
        a.set_xlabel("t (ms)")
    fig.tight_layout()
    fig.savefig(out / "suspension.png", dpi=130)
    plt.close(fig)


def phases(run, out):
    frames = frames_of(run)
    if not frames:
        return
    a = read_vtu(frames[0][1])
    pts, phase = a["points"] * 1e6, a["phase"].astype(int)
    lx, ly = np.ptp(pts[:, 0]), np.ptp(pts[:, 1])
    fig, ax = plt.subplots(figsize=(12, 12 * ly / lx + 1.2))
    ms = max(0.3, 0.8 * 72 * 12 * np.sqrt(lx * ly / len(pts)) / lx)
    for ph, name, col in [(0, "plasma", "tab:blue"), (1, "cytoplasm", "tab:green"), (2, "membrane", "tab:red"),
                          (3, "wall", "k")]:
        m = phase == ph
        if m.any():
            ax.plot(pts[m, 0], pts[m, 1], ".", color=col, ms=ms, label=f"{name} ({m.sum()})")
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right", markerscale=3)
    ax.set_title(f"particles by phase, t = {frames[0][0]:.3g} s", fontsize=9)
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    fig.tight_layout()
    fig.savefig(out / "phases.png", dpi=130)
    plt.close(fig)


def read_case(run):
    text = (run / "config.resolved.toml").read_text()
    try:
        import tomllib
        cfg = tomllib.loads(text)
    except ModuleNotFoundError:  # Python < 3.11
        import toml
        cfg = toml.loads(text)
    return {
        "length": cfg["domain"]["length"],
        "width": cfg["domain"]["width"],
        "poiseuille": cfg["drive"]["body_force"] != 0,
        "shear": cfg.get("walls", {}).get("top_velocity", 0) != cfg.get("walls", {}).get("bottom_velocity", 0),
    }


def main(argv):
    if len(argv) < 2:
        sys.exit(__doc__)
    run = Path(argv[1])
    cfg = read_case(run)
    all_cells = read_csv(run / "cell.csv")
    all_mem = read_csv(run / "membrane.csv")
    summary = json.loads((run / "summary.json").read_text())
    if "cell" in all_mem and len(np.unique(all_mem["cell"])) > 1:
        cells(run, cfg, all_mem, run)
        if (run / "suspension.csv").exists():
            suspension(run, run)
    # The one-cell figures show cell 0.
    cell, mem = select(all_cells, 0), select(all_mem, 0)
    if "cells" in summary:
        summary = dict(summary, **summary["cells"][0])
    t_vel = float(argv[argv.index("--velocity-time") + 1]) if "--velocity-time" in argv else (
        3e-3 if cfg["shear"] else cell["time"][-1])
    outlines(run, cfg, mem, run)
    velocity(run, cfg, cell, t_vel, run)
    series(cell, cfg, summary, run)
    if (run / "cell_vessel.csv").exists():
        vessel(run, cfg, mem, summary, run) if "cell" not in all_mem else vessel_of(run, cfg, mem, summary)
        phases(run, run)


if __name__ == "__main__":
    main(sys.argv)
