#!/usr/bin/python3
"""Relax a membrane ring from your own outline: the membrane model alone (rbcsph.membrane), no
fluid. The outline (a CSV of x,y in m, one point per line, or by default a lopsided ellipse) is
resampled to N points evenly spaced along its length; the preset's constants are taken for a
ring of that length (radius = perimeter / 2 pi) and a target area of area_fraction pi radius^2,
as a case's [membrane] does; then the energy is minimised.

    PYTHONPATH=build/python /usr/bin/python3 examples/relax_outline.py [--outline FILE.csv]
        [--preset section-2.1] [--particles 88] [--area-fraction 0.55] [--out relaxed.png]
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import rbcsph  # noqa: E402
from rbcsph import membrane as mb  # noqa: E402


def default_outline():
    """A lopsided ellipse 9 um by 5 um: nothing like a red cell."""
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    return np.c_[4.5e-6 * np.cos(t) * (1 + 0.15 * np.sin(t)), 2.5e-6 * np.sin(t)]


def resample(outline, n):
    """n points evenly spaced along the closed polyline, counter-clockwise."""
    closed = np.vstack([outline, outline[:1]])
    seg = np.hypot(*np.diff(closed, axis=0).T)
    s = np.r_[0, np.cumsum(seg)]
    u = np.linspace(0, s[-1], n, endpoint=False)
    ring = np.c_[np.interp(u, s, closed[:, 0]), np.interp(u, s, closed[:, 1])]
    x, y = ring.T
    if np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) < 0:  # clockwise: turn it round
        ring = ring[::-1].copy()
    return ring


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--outline", help="CSV of x,y (m); a header line is skipped")
    ap.add_argument("--preset", default="section-2.1", choices=mb.preset_names())
    ap.add_argument("--particles", type=int, default=88)
    ap.add_argument("--area-fraction", type=float, default=0.55)
    ap.add_argument("--out", default="relaxed.png")
    a = ap.parse_args()
    outline = np.loadtxt(a.outline, delimiter=",", skiprows=1) if a.outline else default_outline()
    start = resample(outline, a.particles)
    perimeter = mb.measure_shape(start)["perimeter"]
    params = mb.Params.from_preset(a.preset, n=a.particles, radius=perimeter / (2 * np.pi),
                                   area_fraction=a.area_fraction)
    before = mb.energies(start, params)
    r = mb.relax(start, params)
    shape = mb.measure_shape(r["ring"])
    print(f"{params}")
    print(f"energy {before['total']:.4g} -> {r['energies']['total']:.4g} J/m, max |F| {r['max_force']:.3g} N/m, "
          f"converged {r['converged']} after {r['evaluations']} evaluations")
    print(f"length {shape['length'] * 1e6:.3f} um, rim {shape['rim_thickness'] * 1e6:.3f} um, "
          f"centre {shape['centre_thickness'] * 1e6:.3f} um, area/se {shape['area'] / params.se:.4f}, "
          f"reduced area {shape['reduced_area']:.3f}")
    fig, ax = plt.subplots(figsize=(6, 4))
    for ring, style, label in [(start, "--", "start"), (r["ring"], "-", "relaxed")]:
        closed = np.vstack([ring, ring[:1]]) * 1e6
        ax.plot(closed[:, 0], closed[:, 1], style, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("x (um)")
    ax.set_ylabel("y (um)")
    ax.legend()
    ax.set_title(f"{a.preset}, N = {a.particles}: rbcsph {rbcsph.__version__}")
    fig.savefig(a.out, dpi=120, bbox_inches="tight")
    print(f"figure: {a.out}")
    if not r["converged"]:
        raise SystemExit("not converged")


if __name__ == "__main__":
    main()
