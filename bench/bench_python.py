#!/usr/bin/python3
"""Whole time steps driven from Python, measured as `rbcsph bench` measures them (src/app/
cmd_bench.cpp): build the case, initialise, warm up (at least 0.3 s and 20 steps, which also
calibrates the steps of a timed run), then `repeats` timed runs of a fixed number of steps, each
one call of Simulation.step(n); the median is reported with the min and max in the program's
format, "X M particle-steps/s [min-max]". bench/python_vs_cli.sh runs it alternately with the
program.

    PYTHONPATH=build/python /usr/bin/python3 bench/bench_python.py [-p shear] [-j 1] [-r 5] [--seconds 0.25]
"""
import argparse
import statistics
import time
from pathlib import Path

import rbcsph

CASES = {"shear": "shear.toml", "poiseuille-cell": "poiseuille.toml"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-p", "--problem", default="shear", choices=sorted(CASES))
    ap.add_argument("-j", "--threads", type=int, default=1)
    ap.add_argument("-r", "--repeats", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=2.0, help="target wall time of one timed run")
    ap.add_argument("--cases", default=str(Path(__file__).resolve().parents[1] / "cases"))
    a = ap.parse_args()
    sim = rbcsph.Case.from_file(Path(a.cases) / CASES[a.problem]).build(threads=a.threads)
    n = len(sim.particles)
    w0 = time.perf_counter()
    warm = 0
    while warm < 20 or time.perf_counter() - w0 < 0.3:
        sim.step()
        warm += 1
    per_step = (time.perf_counter() - w0) / warm
    steps = max(10, int(a.seconds / per_step))
    rates = []
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        sim.step(steps)
        rates.append(n * steps / (time.perf_counter() - t0))
    m = [r / 1e6 for r in rates]
    print(f"{a.problem} python threads={rbcsph.threads()} particles={n} steps={steps}: "
          f"{statistics.median(m):.2f} M particle-steps/s [{min(m):.2f}-{max(m):.2f}]")


if __name__ == "__main__":
    main()
