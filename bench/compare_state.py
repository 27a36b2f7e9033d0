#!/usr/bin/env python3
"""Compare two `rbcsph bench --dump` states (CSV sorted by id): the largest difference of each
column relative to the column's largest magnitude (velocity: relative to max |v|), and whether
they are bit-identical. Usage: compare_state.py A.csv B.csv [tolerance]"""
import csv
import sys


def load(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in r] for r in rows[1:]]


def main():
    ha, a = load(sys.argv[1])
    hb, b = load(sys.argv[2])
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-9
    assert ha == hb and len(a) == len(b), "different problems"
    worst = 0.0
    for k, name in enumerate(ha[1:], start=1):
        scale = max(max(abs(r[k]) for r in a), 1e-300)
        if name in ("vx", "vy"):  # velocity: relative to the largest speed component
            iv = (ha.index("vx"), ha.index("vy"))
            scale = max(max(abs(r[c]) for r in a for c in iv), 1e-300)
        if name == "p":  # pressure: relative to the largest pressure *difference* scale
            scale = max(max(r[k] for r in a) - min(r[k] for r in a), 1e-300)
        d = max(abs(ra[k] - rb[k]) for ra, rb in zip(a, b)) / scale
        worst = max(worst, d)
        print(f"{name:>4}: max |diff| / scale = {d:.3e}")
    print("bit-identical" if a == b else f"worst {worst:.3e} ({'within' if worst <= tol else 'ABOVE'} {tol:g})")
    sys.exit(0 if worst <= tol else 1)


if __name__ == "__main__":
    main()
