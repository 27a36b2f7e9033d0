#!/usr/bin/python3
"""Sweep the membrane stiffness of the shear case (cases/shear.toml: a cell tank-treading between
plates) and plot its deformation index against membrane.stiffness_scale: each scale is built and
stepped in this process (Case.build, Simulation.run), the cell measured every sample.

    PYTHONPATH=build/python /usr/bin/python3 examples/stiffness_sweep.py [--end 3e-4]
        [--scales 0.1,1,10] [--threads 1] [--out stiffness_sweep.png]

The defaults take under a minute on one core: 0.3 ms of the paper's 10 ms, the start of the
deformation (softer cells deform faster; the differences grow with --end, 1e-2 is the
paper's whole run)."""
import argparse
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import rbcsph  # noqa: E402

CASE = Path(__file__).resolve().parents[1] / "cases" / "shear.toml"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default=str(CASE))
    ap.add_argument("--end", type=float, default=3e-4, help="simulated time of each run (s)")
    ap.add_argument("--scales", default="0.1,1,10", help="membrane.stiffness_scale values, comma-separated")
    ap.add_argument("--samples", type=int, default=20, help="measurements of the cell per run")
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="stiffness_sweep.png")
    a = ap.parse_args()
    scales = [float(s) for s in a.scales.split(",")]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    final = []
    for scale in scales:
        t0 = time.perf_counter()
        # time.end stays the case's: run(until=...) says how long to step.
        sim = rbcsph.Case.from_file(a.case, {"membrane.stiffness_scale": scale}).build(a.threads)
        series = [(0.0, sim.cells[0]["deformation_index"])]
        sim.run(until=a.end, every=a.end / a.samples,
                callback=lambda s: series.append((s.time, s.cells[0]["deformation_index"])))
        times, di = zip(*series)
        final.append(di[-1])
        left.plot([t * 1e3 for t in times], di, label=f"stiffness_scale {scale:g}")
        print(f"stiffness_scale {scale:g}: dt {sim.dt:.3g} s, {sim.step_count} steps, D.I. {di[0]:.4f} -> "
              f"{di[-1]:.4f} ({time.perf_counter() - t0:.1f} s)")
    left.set_xlabel("t (ms)")
    left.set_ylabel("deformation index (L - W)/(L + W)")
    left.legend()
    right.semilogx(scales, final, "o-")
    right.set_xlabel("membrane.stiffness_scale")
    right.set_ylabel(f"deformation index at t = {a.end * 1e3:g} ms")
    fig.suptitle(f"{Path(a.case).name}: a cell in shear flow, stiffness sweep")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"figure: {a.out}")


if __name__ == "__main__":
    main()
