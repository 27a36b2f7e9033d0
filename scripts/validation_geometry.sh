#!/usr/bin/env bash
# Validation of walls of any shape (docs/geometry.md, docs/validation.md section 4): Taylor-Couette
# flow with the inner or the outer circle spinning, both wall layouts, two resolutions; the flux
# through a gentle periodic stenosis; a flat channel given as [[wall]] plates and as a polygon.
# Prints Markdown tables of the errors.
#   bash scripts/validation_geometry.sh [BUILD_DIR] [OUT_DIR]      (Release build: a few minutes)
set -euo pipefail
cd "$(dirname "$0")/.."
B="${1:-build}/rbcsph"
OUT="${2:-runs/validation_geometry}"
mkdir -p "$OUT"
run() { OMP_NUM_THREADS=1 "$B" run "$1" --out "$OUT/$2" --overwrite --no-plots --set output.frames=false "${@:3}" 2>/dev/null; }
for layout in fitted lattice; do
  for sp in 2e-7 1e-7; do
    run cases/taylor_couette.toml "tc_inner_${layout}_$sp" --set walls.layout=$layout --set fluid.spacing=$sp
    run cases/taylor_couette.toml "tc_outer_${layout}_$sp" --set walls.layout=$layout --set fluid.spacing=$sp \
      --set 'wall[0].angular_velocity=0' --set 'wall[1].angular_velocity=200'
  done
  for sp in 5e-7 2.5e-7; do run cases/stenosis_flux.toml "stenosis_${layout}_$sp" --set walls.layout=$layout --set fluid.spacing=$sp; done
done
for c in poiseuille couette; do
  for w in plates polygon; do run "tests/data/geometry/${c}_${w}.toml" "${c}_${w}"; done
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
out = sys.argv[1]
def s(name): return json.load(open(f"{out}/{name}/summary.json"))
print("| Taylor-Couette | layout | gap / dx | steady Linf / L2 (% of peak) | max start-up Linf (%) | within 1 % of steady from (s) | wall s |")
print("|---|---|---|---|---|---|---|")
for spin in ["inner", "outer"]:
    for layout in ["fitted", "lattice"]:
        for sp, n in [("2e-7", 15), ("1e-7", 30)]:
            r = s(f"tc_{spin}_{layout}_{sp}")
            print(f"| {spin} spinning | {layout} | {n} | {100*r['final_steady_error_linf']:.3f} / {100*r['final_steady_error_l2']:.3f} | "
                  f"{100*r['max_startup_error_linf']:.2f} | {r['time_within_1pct_of_steady_s']:.3g} | {r['timing']['wall_seconds']:.1f} |")
print()
print("| stenosis | layout | width / dx | flux spread between sections (%) | against lubrication (%) | wall s |")
print("|---|---|---|---|---|---|")
for layout in ["fitted", "lattice"]:
    for sp, n in [("5e-7", 20), ("2.5e-7", 40)]:
        r = s(f"stenosis_{layout}_{sp}")
        print(f"| severity 0.3, L = 10 W | {layout} | {n} | {100*r['flux_section_deviation']:.2f} | {100*r['flux_lubrication_error']:+.2f} | {r['timing']['wall_seconds']:.1f} |")
print()
print("| flat channel | walls | t1 | t2 | t3 | t4 | steady (Linf / L2 %) |")
print("|---|---|---|---|---|---|---|")
for c in ["poiseuille", "couette"]:
    for w in ["plates", "polygon"]:
        r = s(f"{c}_{w}"); li, l2 = r["profile_error_linf"], r["profile_error_l2"]
        pick = [1, 2, 5, 10, len(li) - 1]
        print(f"| {c} | [[wall]] {w} | " + " | ".join(f"{100*li[k]:.2f} / {100*l2[k]:.2f}" for k in pick) + " |")
PY
