#!/usr/bin/env python3
"""Tank-treading or tumbling against the viscosity ratio (issue 14; scripts/study_viscosity_ratio.sh):
for each run directory, the cell's major-axis angle over time unwrapped (the inclination is an
axis angle, defined modulo pi), printed as a table (markdown, on stdout) and drawn.

    /usr/bin/python3 scripts/plot_viscosity_ratio.py FIGURE.png RUN_DIR...

A tank-treading cell keeps its axis at a steady inclination (the unwrapped angle stays within a
few degrees); a tumbling one turns it through pi per half period (the unwrapped angle falls by
pi and more; the flip count says how many times the axis passed the vertical). The membrane's
own rotation (cell.csv's membrane_rotation, the mass-weighted angular speed of the membrane
about the centroid) is the tank-treading rate's measure.
"""
import csv
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def series(run):
    with open(pathlib.Path(run) / "cell.csv") as f:
        rows = list(csv.DictReader(f))
    t = [float(r["time [s]"]) for r in rows]
    a = [float(r["inclination [rad]"]) for r in rows]
    w = [float(r["membrane_rotation [rad/s]"]) for r in rows]
    # Unwrap an axis angle: steps larger than pi/2 are a pass through the vertical.
    un, flips = [a[0]], 0
    for k in range(1, len(a)):
        d = a[k] - a[k - 1]
        if d > math.pi / 2:
            d -= math.pi
            flips += 1
        elif d < -math.pi / 2:
            d += math.pi
            flips += 1
        un.append(un[-1] + d)
    return t, un, w, flips


def main():
    fig_path, runs = sys.argv[1], sys.argv[2:]
    print("| run | axis angle: start, min, max, end (deg) | passes through the vertical | membrane rotation, mean of the second half (rad/s) | state |")
    print("|---|---|---:|---:|---|")
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for run in runs:
        t, un, w, flips = series(run)
        half = len(w) // 2
        wmean = sum(w[half:]) / max(1, len(w) - half)
        deg = [math.degrees(v) for v in un]
        turned = deg[0] - min(deg)
        state = "tumbling" if turned > 90 else "tank-treading"
        name = pathlib.Path(run).name
        print(f"| {name} | {deg[0]:.1f}, {min(deg):.1f}, {max(deg):.1f}, {deg[-1]:.1f} | {flips} | {wmean:.2f} | {state} |")
        ax.plot([1e3 * v for v in t], deg, label=name)
    ax.set_xlabel("t (ms)")
    ax.set_ylabel("major axis angle, unwrapped (deg)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=110)


if __name__ == "__main__":
    main()
