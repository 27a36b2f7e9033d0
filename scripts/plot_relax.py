#!/usr/bin/python3
"""Figures of an `rbcsph relax` run directory (paper section 2.1, Figures 1-3).

Usage: /usr/bin/python3 scripts/plot_relax.py RUN_DIR

Writes RUN_DIR/shape.png (the rest shape beside the initial circle and the Evans & Fung 1972
section) and RUN_DIR/energy.png (the energy curve, as in the paper's Figure 3). Exits with
status 3 when matplotlib is missing so that the caller can warn and carry on.
"""
import csv
import json
import math
import sys
from pathlib import Path

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError as exc:  # the C++ caller turns this into a warning
    print(f"plot_relax.py: matplotlib not available ({exc})", file=sys.stderr)
    sys.exit(3)

UM = 1e6  # metres -> micrometres


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = list(zip(*[[float(v) for v in r] for r in rows[1:] if r]))
    return header, cols


def evans_fung(ef, n=400):
    """Evans & Fung (1972) section: x = D/2 cos p, y = D/4 sin p (c0 + c2 cos^2 p + c4 cos^4 p)."""
    d = ef["published"]["diameter_m"]
    c0, c2, c4 = ef["c0"], ef["c2"], ef["c4"]
    xs, ys = [], []
    for k in range(n + 1):
        p = 2 * math.pi * k / n
        c = math.cos(p)
        xs.append(d / 2 * c)
        ys.append(d / 4 * math.sin(p) * (c0 + c2 * c * c + c4 * c ** 4))
    return xs, ys


def plot_shape(run, summary):
    _, (x, y) = read_csv(run / "shape.csv")
    r0 = summary["initial_circle"]["radius_m"]
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    t = [2 * math.pi * k / 200 for k in range(201)]
    ax.plot([r0 * math.cos(a) * UM for a in t], [r0 * math.sin(a) * UM for a in t], "k:",
            lw=1, label=f"initial circle, R0 = {r0 * UM:.2f} um")
    ex, ey = evans_fung(summary["evans_fung"])
    ax.plot([v * UM for v in ex], [v * UM for v in ey], "C1--", lw=1.5,
            label="Evans & Fung 1972 section")
    xc, yc = list(x) + [x[0]], list(y) + [y[0]]
    ax.plot([v * UM for v in xc], [v * UM for v in yc], "C0-", lw=1.5)
    ax.plot([v * UM for v in x], [v * UM for v in y], "C0o", ms=2.5,
            label=f"model ({summary['membrane']['preset']}, N = {summary['membrane']['particles']})")
    s = summary["shape"]
    ax.set_title(f"rest shape: length {s['length_m'] * UM:.2f} um, rim {s['rim_thickness_m'] * UM:.2f} um, "
                 f"centre {s['centre_thickness_m'] * UM:.2f} um", fontsize=9)
    ax.set_aspect("equal")
    ax.set_xlabel("x [um]")
    ax.set_ylabel("y [um]")
    ax.legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(run / "shape.png", dpi=150)
    plt.close(fig)


def plot_energy(run, summary):
    header, cols = read_csv(run / "energy.csv")
    t, el, eb, es, e = cols[0], cols[1], cols[2], cols[3], cols[4]
    in_time = header[0].startswith("time")
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for vals, lab, sty in ((e, "E", "k-"), (el, "E_l", "C0--"), (eb, "E_b", "C1-."), (es, "E_s", "C2:")):
        a1.plot(t, [max(v, 1e-300) for v in vals], sty, label=lab)
    a1.set_yscale("log")
    a1.set_ylabel("energy [J/m]")
    a1.legend(fontsize=8)
    end = e[-1]
    a2.plot(t, e, "k-")
    a2.axhline(end, color="grey", lw=0.8, ls=":")
    # Figure 3 shows the slow approach to the plateau: zoom on it.
    a2.set_ylim(end * 0.9, end * 3.0)
    a2.set_ylabel("E [J/m] (zoom on the plateau)")
    for a in (a1, a2):
        a.set_xlabel("time [s]" if in_time else "iteration")
    if in_time and "dynamics" in summary:
        ts = summary["dynamics"]["settling_time_0p1pct_s"]
        a2.axvline(ts, color="C3", lw=0.8, ls="--", label=f"within 0.1 % after {ts:.3g} s")
        a2.legend(fontsize=8)
    fig.suptitle(f"membrane energy, {summary['method']} ({summary['membrane']['preset']})", fontsize=10)
    fig.tight_layout()
    fig.savefig(run / "energy.png", dpi=150)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    run = Path(sys.argv[1])
    summary = json.loads((run / "summary.json").read_text())
    plot_shape(run, summary)
    plot_energy(run, summary)
    return 0


if __name__ == "__main__":
    sys.exit(main())
