#!/usr/bin/python3
"""Read a run directory (from `rbcsph run` or rbcsph.run_case) and plot one of its frames: the
particles coloured by speed, the membrane on top, the walls in grey.

    PYTHONPATH=build/python /usr/bin/python3 examples/plot_frame.py RUN_DIR [--time T] [--out FILE.png]

Only numpy and matplotlib: the frames are VTK XML files listed in run.pvd (docs/cases.md)."""
import argparse
import xml.etree.ElementTree as ET
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PLASMA, CYTOPLASM, MEMBRANE, WALL = 0, 1, 2, 3


def frames(run_dir):
    """(time, path) of every frame listed in run.pvd."""
    pvd = ET.parse(Path(run_dir) / "run.pvd").getroot()
    return [(float(d.get("timestep")), Path(run_dir) / d.get("file")) for d in pvd.iter("DataSet")]


def read_vtu(path):
    """The point arrays of a frame as numpy arrays: points (n, 3), velocity (n, 3), density, ..."""
    root = ET.parse(path).getroot()
    out = {}
    piece = root.find("UnstructuredGrid/Piece")
    for parent in (piece.find("Points"), piece.find("PointData")):
        for a in parent.findall("DataArray"):
            name = a.get("Name", "points")
            values = np.array(a.text.split(), dtype=np.int64 if a.get("type", "").startswith("Int") else float)
            comps = int(a.get("NumberOfComponents", "1"))
            out[name] = values.reshape(-1, comps) if comps > 1 else values
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--time", type=float, help="the frame nearest this time (s); default: the last")
    ap.add_argument("--out", help="PNG file (default: RUN_DIR/frame.png)")
    a = ap.parse_args()
    listed = frames(a.run_dir)
    t, path = listed[-1] if a.time is None else min(listed, key=lambda f: abs(f[0] - a.time))
    f = read_vtu(path)
    x, y = f["points"][:, 0] * 1e6, f["points"][:, 1] * 1e6
    speed = np.hypot(f["velocity"][:, 0], f["velocity"][:, 1]) * 1e3
    phase = f["phase"]
    fig, ax = plt.subplots(figsize=(8, 5))
    wall = phase == WALL
    ax.scatter(x[wall], y[wall], s=2, c="0.7", label="wall")
    fluid = (phase == PLASMA) | (phase == CYTOPLASM)
    sc = ax.scatter(x[fluid], y[fluid], s=3, c=speed[fluid], cmap="viridis")
    ring = phase == MEMBRANE
    if ring.any():
        order = np.argsort(f["id"][ring])  # membrane ids run round the ring
        ax.plot(x[ring][order], y[ring][order], ".-", color="crimson", ms=3, lw=1, label="membrane")
    fig.colorbar(sc, ax=ax, label="speed (mm/s)")
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    ax.set_title(f"{Path(a.run_dir).name}: t = {t * 1e3:.4g} ms ({path.name})")
    ax.legend(loc="upper right", fontsize=8)
    out = Path(a.out) if a.out else Path(a.run_dir) / "frame.png"
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"{out}: frame at t = {t:.6g} s, {len(x)} particles")


if __name__ == "__main__":
    main()
