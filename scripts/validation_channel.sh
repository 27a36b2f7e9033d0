#!/usr/bin/env bash
# Channel-flow validation figures for docs/validation.md: the four channel cases at their own
# resolution, and the Morris 1997 cases at 20, 40 and 80 particles across; prints Markdown tables
# of the profile errors (relative to the peak speed) at the comparison times.
#   bash scripts/validation_channel.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
B="${1:-build}/rbcsph"
OUT="${2:-runs/validation}"
mkdir -p "$OUT"
run() { "$B" run "$1" --out "$OUT/$2" --overwrite --no-plots --set output.frames=false "${@:3}" 2>/dev/null; }
for c in poiseuille_startup couette_startup poiseuille_capillary couette_capillary; do run "cases/$c.toml" "$c"; done
for n in 20 40 80; do
  sp=$(/usr/bin/python3 -c "print(repr(1e-3/$n))"); len=$(/usr/bin/python3 -c "print(repr(10*1e-3/$n))")
  for c in poiseuille_startup couette_startup; do
    run "cases/$c.toml" "${c}_$n" --set fluid.spacing="$sp" --set domain.length="$len"
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
def row(name, label):
    s = json.load(open(f"{out}/{name}/summary.json"))
    t, l2, li = s["profile_times_s"], s["profile_error_l2"], s["profile_error_linf"]
    pick = [1, 2, 5, 10, len(t) - 1]
    cells = " | ".join(f"{100*li[k]:.2f} / {100*l2[k]:.2f}" for k in pick)
    return f"| {label} | {s['fluid_particles_across']} | {cells} | {s['timing']['wall_seconds']:.1f} |"
print("| case | across | t1 | t2 | t3 | t4 | steady | wall s |")
print("|---|---|---|---|---|---|---|---|")
for c in ["poiseuille_startup", "couette_startup", "poiseuille_capillary", "couette_capillary"]:
    print(row(c, c))
print()
print("| Morris 1997 case | across | t1 | t2 | t3 | t4 | steady | wall s |")
print("|---|---|---|---|---|---|---|---|")
for c in ["poiseuille_startup", "couette_startup"]:
    for n in [20, 40, 80]:
        print(row(f"{c}_{n}", c))
PY
