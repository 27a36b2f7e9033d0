#!/usr/bin/env python3
"""Summarise a bench/side_by_side.sh directory: per size and thread count, the median
particle-steps/s of both codes over the rounds, the ratio of the medians and the ratio in each
round (the two codes ran back to back in a round), and rbcsph's phase breakdown and peak RSS.
Usage: summarise_side_by_side.py DIR"""
import csv
import glob
import json
import os
import re
import statistics as st
import sys

d = sys.argv[1]
lmp = {}
for r in csv.DictReader(open(os.path.join(d, "lammps.csv"))):
    lmp[(int(r["particles"]), int(r["threads"]), int(r["run"]))] = float(r["particle_steps_per_second"])
ours = {}
phases = {}
for f in glob.glob(os.path.join(d, "rbcsph_*.json")):
    size, t, run = re.match(r".*rbcsph_(\w+)_(\d+)_(\d+)\.json", f).groups()
    m = json.load(open(f))["measurements"]["0"]
    ours[(m["particles"], int(t), int(run))] = m["particle_steps_per_second"]
    phases.setdefault((m["particles"], int(t)), []).append(m)
print(f"{'N':>7} {'thr':>3} | {'rbcsph M/s':>10} {'LAMMPS M/s':>10} | {'ratio':>5} | per-round ratios      | rbcsph phases (median run)")
for n, t in sorted({(k[0], k[1]) for k in ours}):
    runs = sorted(k[2] for k in ours if k[:2] == (n, t))
    a = [ours[(n, t, r)] for r in runs]
    b = [lmp[(n, t, r)] for r in runs if (n, t, r) in lmp]
    ratios = [ours[(n, t, r)] / lmp[(n, t, r)] for r in runs if (n, t, r) in lmp]
    ms = sorted(phases[(n, t)], key=lambda m: m["particle_steps_per_second"])[len(phases[(n, t)]) // 2]
    ph = " ".join(f"{k} {100 * v['fraction']:.0f}%" for k, v in ms["phases"].items())
    print(f"{n:>7} {t:>3} | {st.median(a) / 1e6:10.2f} {st.median(b) / 1e6:10.2f} | {st.median(a) / st.median(b):5.2f} | "
          f"{' '.join(f'{x:.2f}' for x in ratios):21s} | {ph}; RSS {ms['peak_rss_bytes_per_particle']:.0f} B/particle")
