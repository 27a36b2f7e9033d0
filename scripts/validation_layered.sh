#!/usr/bin/env bash
# Two-layer Couette and Poiseuille flows (issue 14; docs/validation.md section 5.1): plasma
# below y = W/2, a fluid 5 or 20 times more viscous above, 40 and 80 particles across, the
# explicit and the implicit viscous step; the steady Linf and L2 errors against the piecewise
# solution (analysis/layered.hpp) in % of its peak speed, one line per run.
#   bash scripts/validation_layered.sh BUILD_DIR OUT_DIR
# About 10 minutes on one core (the explicit runs at 80 across are most of it).
set -euo pipefail
BUILD="${1:?build directory}"
OUT="${2:?output directory}"
cd "$(dirname "$0")/.."
mkdir -p "$OUT"
printf "flow\tratio\tacross\tstep\tdt_s\tsteps\titerations_mean\tsteady_linf_pct\tsteady_l2_pct\n" > "$OUT/layered.tsv"
for flow in couette poiseuille; do
  for mu2 in 6e-3 24e-3; do
    for across in 40 80; do
      dx=$([ "$across" = 40 ] && echo 0.25e-6 || echo 0.125e-6)
      for step in explicit implicit; do
        name="${flow}_${mu2}_${across}_${step}"
        OMP_NUM_THREADS=1 nice -n 19 "$BUILD/rbcsph" run "cases/${flow}_layered.toml" --out "$OUT/$name" --overwrite \
          --no-plots --threads 1 --set "region[0].viscosity=$mu2" --set fluid.spacing="$dx" \
          --set time.viscosity="$step" --set output.frames=false > "$OUT/$name.log" 2>&1
        /usr/bin/python3 - "$OUT/$name/summary.json" "$flow" "$mu2" "$across" "$step" >> "$OUT/layered.tsv" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
v = s["viscous_step"]
ratio = round(float(sys.argv[3]) / 1.2e-3)
print("\t".join([sys.argv[2], str(ratio), sys.argv[4], sys.argv[5], "%.4g" % s["dt_s"], str(s["timing"]["steps"]),
                 "%.2f" % v.get("iterations_mean", 0), "%.3f" % (100 * s["steady_error_linf"]),
                 "%.3f" % (100 * s["steady_error_l2"])]))
PY
      done
    done
  done
done
column -t "$OUT/layered.tsv"
