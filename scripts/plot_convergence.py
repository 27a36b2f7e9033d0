#!/usr/bin/env python3
"""The converged-cells study (issue 14; scripts/study_convergence.sh): the headline metrics of
the shear and Poiseuille cell runs against the fluid spacing, as a table (markdown, on stdout)
and a figure.

    /usr/bin/python3 scripts/plot_convergence.py OUT_DIR FIGURE.png

OUT_DIR holds the study's run directories shear_dx0.4, shear_dx0.2, shear_dx0.1, poiseuille_dx...
(each with its summary.json). The change between the two finest spacings is given relative to
the finest run's value.
"""
import json
import math
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SPACINGS = ["0.4", "0.2", "0.1"]
# (case, key in summary.json, label, factor to the shown unit)
METRICS = [
    ("shear", "final_inclination_rad", "inclination (deg)", 180 / math.pi),
    ("shear", "inclination_mean_rad", "inclination, mean (deg)", 180 / math.pi),
    ("shear", "membrane_rotation_mean_rad_per_s", "membrane rotation (rad/s)", 1.0),
    ("shear", "final_deformation_index", "shear D.I.", 1.0),
    ("poiseuille", "final_rear_depth_m", "rear depth (um)", 1e6),
    ("poiseuille", "cell_velocity_x_m_per_s", "cell speed (mm/s)", 1e3),
    ("poiseuille", "final_deformation_index", "Poiseuille D.I.", 1.0),
]


def load(out, case, dx):
    p = pathlib.Path(out) / f"{case}_dx{dx}" / "summary.json"
    return json.loads(p.read_text()) if p.exists() else None


def main():
    out, fig_path = sys.argv[1], sys.argv[2]
    runs = {(c, dx): load(out, c, dx) for c in ("shear", "poiseuille") for dx in SPACINGS}
    print("| metric | " + " | ".join(f"dx = {dx} um" for dx in SPACINGS) + " | change 0.2 -> 0.1 |")
    print("|---|" + "---:|" * (len(SPACINGS) + 1))
    rows = []
    for case, key, label, f in METRICS:
        vals = [runs[(case, dx)][key] * f if runs[(case, dx)] else float("nan") for dx in SPACINGS]
        change = abs(vals[2] - vals[1]) / abs(vals[2]) if vals[2] else float("nan")
        print(f"| {label} | " + " | ".join(f"{v:.4g}" for v in vals) + f" | {100 * change:.2f} % |")
        rows.append((label, vals))
    fig, axes = plt.subplots(2, 4, figsize=(11, 5.2))
    flat = list(axes.flat)
    dxs = [float(d) for d in SPACINGS]
    for ax, (label, vals) in zip(flat, rows):
        ax.plot(dxs, vals, "o-")
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(dxs)
        ax.set_xticklabels(SPACINGS)
        ax.set_xlabel("dx (um)")
        ax.set_title(label, fontsize=9)
        ax.invert_xaxis()
    for ax in flat[len(rows):]:
        ax.axis("off")
    fig.suptitle("shear (top) and Poiseuille (bottom) cell cases against the fluid spacing", fontsize=10)
    fig.tight_layout()
    fig.savefig(fig_path, dpi=110)


if __name__ == "__main__":
    main()
