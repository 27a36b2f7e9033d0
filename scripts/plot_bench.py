#!/usr/bin/env python3
"""Plot `rbcsph bench --json` results, optionally beside LAMMPS figures measured in the same
window. Usage:
  plot_bench.py OUT.png RESULT.json [RESULT.json ...] [--lammps lammps.csv]
lammps.csv: lines "particles,threads,particle_steps_per_second" (from run_lammps_baseline.sh).
Left: particle-steps/s per core against particle count (LAMMPS problem), one line per code and
thread count. Right: the per-phase breakdown (fraction of the step) of each measurement."""
import json
import statistics
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    args = sys.argv[1:]
    lammps = None
    if "--lammps" in args:
        k = args.index("--lammps")
        lammps = args[k + 1]
        del args[k:k + 2]
    out, files = args[0], args[1:]
    meas = []
    for f in files:
        with open(f) as fh:
            meas += list(json.load(fh)["measurements"].values())
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.5))
    for t in sorted({m["threads"] for m in meas}):
        by_n = {}
        for m in meas:
            if m["threads"] == t and m["problem"].startswith("lammps"):
                by_n.setdefault(m["particles"], []).append(m["particle_steps_per_second"] / t)
        pts = sorted((n, statistics.median(v)) for n, v in by_n.items())
        if pts:
            a1.plot([p[0] for p in pts], [p[1] / 1e6 for p in pts], "o-", label=f"rbcsph, {t} thread(s)")
    if lammps:
        rows = [tuple(float(v) for v in line.split(",")) for line in open(lammps) if line.strip() and line[0].isdigit()]
        for t in sorted({int(r[1]) for r in rows}):
            by_n = {}
            for r in rows:
                if int(r[1]) == t:
                    by_n.setdefault(r[0], []).append(r[2] / t)
            pts = sorted((n, statistics.median(v)) for n, v in by_n.items())
            a1.plot([p[0] for p in pts], [p[1] / 1e6 for p in pts], "s--", label=f"LAMMPS SPH, {t} rank(s)")
    a1.set_xscale("log")
    a1.set_xlabel("particles")
    a1.set_ylabel("M particle-steps/s per core")
    a1.set_title("LAMMPS in.poiseuille problem (support 3 dx, dt 1 ns)")
    a1.grid(True, which="both", alpha=0.3)
    a1.legend()
    # Breakdown: the median run of each (problem, threads).
    groups = {}
    for m in meas:
        groups.setdefault((m["particles"], m["problem"], m["threads"]), []).append(m)
    meas = [sorted(g, key=lambda m: m["particle_steps_per_second"])[len(g) // 2] for _, g in sorted(groups.items())]
    names = []
    for m in meas:
        for n in m["phases"]:
            if n not in names:
                names.append(n)
    labels = [f'{m["problem"]}\n{m["threads"]}t' for m in meas]
    bottoms = [0.0] * len(meas)
    for n in names:
        vals = [m["phases"].get(n, {}).get("fraction", 0.0) for m in meas]
        a2.bar(range(len(meas)), vals, bottom=bottoms, label=n)
        bottoms = [b + v for b, v in zip(bottoms, vals)]
    a2.set_xticks(range(len(meas)))
    a2.set_xticklabels(labels, fontsize=7, rotation=90)
    a2.set_ylabel("fraction of the step")
    a2.set_title("per-phase breakdown")
    a2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
