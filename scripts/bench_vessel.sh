#!/usr/bin/env bash
# Speed of a vessel of curved walls against the flat channel of the same width, length and
# resolution (docs/geometry.md, "Speed"; issue 12's target: the cost per fluid particle-step of
# the stenosis case within 20 % of the flat channel's). Both are cases/stenosis.toml (the cell
# included), the flat one with wall[0].severity = 0; `rbcsph bench` times whole steps, and a
# one-step run of each gives its particle counts.
#   bash scripts/bench_vessel.sh [BUILD_DIR] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
B="${1:-build}/rbcsph"
T="${2:-1}"
OUT=$(mktemp -d)
"$B" bench -p stenosis,stenosis-flat -j "$T" --repeats 5 --seconds 4 --cases cases --json "$OUT/bench.json" >/dev/null
"$B" run cases/stenosis.toml --out "$OUT/s" --no-plots --set time.end=1e-8 --set output.interval=1e-8 \
  --set output.cell_interval=1e-8 2>/dev/null
"$B" run cases/stenosis.toml --out "$OUT/f" --no-plots --set time.end=1e-8 --set output.interval=1e-8 \
  --set output.cell_interval=1e-8 --set 'wall[0].severity=0' 2>/dev/null
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
b = json.load(open(f"{out}/bench.json"))["measurements"]
rows = {m["problem"]: m for m in b.values()}
print("| problem | particles | fluid | walls | M particle-steps/s | ns per fluid particle-step | walls phase |")
print("|---|---|---|---|---|---|---|")
cost = {}
for name, d in [("stenosis", "s"), ("stenosis-flat", "f")]:
    s = json.load(open(f"{out}/{d}/summary.json"))
    m = rows[name]
    n, walls = m["particles"], s["wall_particles"]
    fluid = n - walls
    per_step = n / m["particle_steps_per_second"]          # s per step
    cost[name] = per_step / fluid * 1e9                    # ns per fluid particle-step
    print(f"| {name} | {n} | {fluid} | {walls} | {m['particle_steps_per_second'] / 1e6:.2f} | {cost[name]:.1f} | "
          f"{100 * m['phases']['walls']['fraction']:.0f} % |")
print(f"\nstenosis / flat channel, per fluid particle-step: {cost['stenosis'] / cost['stenosis-flat']:.3f}")
PY
rm -rf "$OUT"
