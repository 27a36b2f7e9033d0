#!/usr/bin/python3
"""Figures of a run among [[wall]] bodies without a cell (rbcsph run cases/taylor_couette.toml,
cases/stenosis_flux.toml, ...), each drawing the walls as they are (their particles, walls.csv):

  phases.png    the particles of the first frame coloured by phase (walls where they should be,
                no holes, no clumps) and of the last frame coloured by speed
  annulus.png   Taylor-Couette: the azimuthal velocity against radius at several times (dots)
                with the start-up solution (lines) and A r + B / r (dashed); the errors in time
  flux.png      a periodic vessel driven by a body force: the flux through each section against x
                (averaged over the second half of the run, and at the last frame) with lubrication
                theory's, and the gap h(x)
  profiles.png, errors.png   a flat channel: as scripts/plot_channel.py

    /usr/bin/python3 scripts/plot_vessel.py RUN_DIR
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

PHASES = [(0, "plasma", "tab:blue"), (1, "cytoplasm", "tab:green"), (2, "membrane", "tab:red"), (3, "wall", "k")]


def read_vtu(path):
    root = ET.parse(path).getroot()
    arrays = {}
    for da in root.iter("DataArray"):
        name = da.get("Name") or "points"
        vals = np.array(da.text.split(), dtype=float) if da.text else np.zeros(0)
        comps = int(da.get("NumberOfComponents", "1"))
        arrays[name] = vals.reshape(-1, comps) if comps > 1 else vals
    return arrays


def frames_of(run):
    if not (run / "run.pvd").exists():
        return []
    root = ET.parse(run / "run.pvd").getroot()
    return [(float(d.get("timestep")), run / d.get("file")) for d in root.iter("DataSet")]


def draw_walls(ax, walls, scale=1e6, **kw):
    """The wall particles as laid (walls.csv)."""
    ax.plot(walls["x"] * scale, walls["y"] * scale, ".", color=kw.get("color", "k"), ms=kw.get("ms", 1.5), zorder=3)


def phases(run, walls, out):
    frames = frames_of(run)
    if not frames:  # no frames written: the walls alone
        fig, ax = plt.subplots(figsize=(7, 5))
        draw_walls(ax, walls)
        ax.set_aspect("equal")
        ax.set_title("wall particles (walls.csv)")
        fig.savefig(out / "phases.png", dpi=130)
        plt.close(fig)
        return
    first, last = read_vtu(frames[0][1]), read_vtu(frames[-1][1])
    pts = first["points"] * 1e6
    lx, ly = np.ptp(pts[:, 0]), max(np.ptp(pts[:, 1]), 1e-12)
    spacing = np.sqrt(lx * ly / len(pts))  # about the particles' spacing (um)
    long = lx > 2.5 * ly
    # A long vessel: the whole of it, a close-up of its first stretch, and the speed.
    if long:
        fig, axes = plt.subplots(3, 1, figsize=(12, 3 * max(1.6, 12 * ly / lx) + 2.4))
        views = [(axes[0], None), (axes[1], (pts[:, 0].min(), pts[:, 0].min() + 3 * ly))]
        speed_ax = axes[2]
    else:
        fig, axes = plt.subplots(1, 2, figsize=(12, 5.6))
        views = [(axes[0], None)]
        speed_ax = axes[1]
    for ax, window in views:
        width_um = lx if window is None else window[1] - window[0]
        ms = max(0.3, (0.8 if window is None else 0.35) * 72 * (12 if long else 5.5) * spacing / width_um)
        for ph, name, col in PHASES:
            m = first["phase"].astype(int) == ph
            if window is not None:
                m &= (pts[:, 0] >= window[0]) & (pts[:, 0] <= window[1])
            if m.any():
                ax.plot(pts[m, 0], pts[m, 1], ".", color=col, ms=ms, label=f"{name} ({m.sum()})")
        if window is not None:
            ax.set_xlim(*window)
        ax.legend(fontsize=7, loc="upper right", markerscale=max(1, 4 / ms))
        ax.set_title(f"particles by phase, t = {frames[0][0]:.3g} s" + (" (close-up)" if window else ""), fontsize=9)
    p2 = last["points"] * 1e6
    fl = last["phase"].astype(int) != 3
    speed = np.hypot(last["velocity"][:, 0], last["velocity"][:, 1])
    ms = max(0.3, 0.8 * 72 * (12 if long else 5.5) * spacing / lx)
    sc = speed_ax.scatter(p2[fl, 0], p2[fl, 1], c=speed[fl], s=ms * ms, cmap="viridis")
    fig.colorbar(sc, ax=speed_ax, label="speed (m/s)")
    draw_walls(speed_ax, walls, ms=ms)
    speed_ax.set_title(f"speed, t = {frames[-1][0]:.3g} s", fontsize=9)
    for ax in axes:
        ax.set_aspect("equal")
        ax.set_xlabel("x (um)")
        ax.set_ylabel("y (um)")
    fig.tight_layout()
    fig.savefig(out / "phases.png", dpi=130)
    plt.close(fig)


def annulus(run, summary, out):
    prof = read_csv(run / "annulus_profiles.csv")
    times = np.unique(prof["time"])
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.2))
    pick = [t for t in times[np.unique(np.geomspace(1, len(times) - 1, 6).round().astype(int))]]
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(pick)))
    for t, col in zip(pick, colors):
        m = prof["time"] == t
        a1.plot(prof["r"][m] * 1e6, prof["vtheta_startup"][m] * 1e3, "-", color=col, lw=1)
        a1.plot(prof["r"][m] * 1e6, prof["vtheta"][m] * 1e3, "o", color=col, ms=3, label=f"t = {t * 1e6:.3g} us")
    m = prof["time"] == times[-1]
    a1.plot(prof["r"][m] * 1e6, prof["vtheta_steady"][m] * 1e3, "k--", lw=1, label="A r + B / r")
    a1.set_xlabel("r (um)")
    a1.set_ylabel("azimuthal velocity (mm/s)")
    a1.set_title("SPH (dots), start-up by finite differences (lines)", fontsize=9)
    a1.legend(fontsize=7)
    t = np.array(summary["profile_times_s"]) * 1e6
    a2.semilogy(t[1:], np.array(summary["steady_error_linf"])[1:], "o-", ms=3, label="against A r + B / r")
    a2.semilogy(t[1:], np.array(summary["startup_error_linf"])[1:], "s-", ms=3, label="against the start-up")
    a2.axhline(0.01, color="grey", ls=":", label="1 % of the peak")
    a2.set_xlabel("time (us)")
    a2.set_ylabel("Linf error / peak wall speed")
    a2.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "annulus.png", dpi=130)
    plt.close(fig)


def flux(run, summary, walls, out):
    f = read_csv(run / "flux.csv")
    times = np.unique(f["time"])
    x = f["x"][f["time"] == times[-1]]
    gap = f["gap"][f["time"] == times[-1]]
    mean = np.array(summary["flux_section_mean_m2_per_s"])
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 6.4), sharex=True)
    draw_walls(a1, walls)
    a1.set_aspect("equal")
    a1.set_ylabel("y (um)")
    a1.set_title("the vessel: its wall particles", fontsize=9)
    a2.plot(x * 1e6, f["flux"][f["time"] == times[-1]] * 1e12, "-", color="tab:grey", lw=0.8, label="last frame")
    a2.plot(x * 1e6, mean * 1e12, "-", color="tab:blue", label="mean over the second half")
    a2.axhline(summary["flux_lubrication_m2_per_s"] * 1e12, color="k", ls="--", label="lubrication theory")
    a2.set_xlabel("x (um)")
    a2.set_ylabel("flux (um^2/s)")
    a2.legend(fontsize=8, loc="lower left")
    a3 = a2.twinx()
    a3.plot(x * 1e6, gap * 1e6, ":", color="tab:red")
    a3.set_ylabel("gap h(x) (um)", color="tab:red")
    a2.set_title(f"flux through the sections: spread {100 * summary['flux_section_deviation']:.2f} %, "
                 f"lubrication {100 * summary['flux_lubrication_error']:+.2f} %", fontsize=9)
    fig.tight_layout()
    fig.savefig(out / "flux.png", dpi=130)
    plt.close(fig)


def main(run):
    run = Path(run)
    summary = json.loads((run / "summary.json").read_text())
    walls = read_csv(run / "walls.csv")
    phases(run, walls, run)
    if (run / "annulus_profiles.csv").exists():
        annulus(run, summary, run)
    if (run / "flux.csv").exists():
        flux(run, summary, walls, run)
    if (run / "profiles.csv").exists():
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import plot_channel
        plot_channel.main(run)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
