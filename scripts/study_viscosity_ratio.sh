#!/usr/bin/env bash
# The cell in shear against the viscosity ratio lambda = mu_cytoplasm / mu_plasma (issue 14):
# lambda = 1, 2, 5, 10 (cytoplasm 1, 2, 5, 10 mPa s; plasma and membrane 1 mPa s), with the
# implicit viscous step,
#   - in the paper's 7 um channel (cases/shear.toml, 0.2 um, 20 ms): the tank-treading rate and
#     inclination against lambda (confined: the cell is longer than the gap and cannot turn);
#   - in a 16 um channel (cases/shear_wide.toml, 0.4 um, 60 ms): whether, and from which
#     lambda, the cell tumbles.
#   bash scripts/study_viscosity_ratio.sh BUILD_DIR OUT_DIR [narrow|wide|all]
# Each run writes summary.json (tank_treading_rate_rad_per_s, inclination_mean_rad, ...) and cell.csv;
# compare with scripts/keller_skalak_2d.py for the measured axes; scripts/plot_viscosity_ratio.py
# FIGURE.png OUT_DIR/wide_l* draws the axis angle against time (docs/validation.md 5.6).
# One run after another, one thread each, under nice.
set -euo pipefail
BUILD="${1:?build directory}"
OUT="${2:?output directory}"
WHICH="${3:-all}"
cd "$(dirname "$0")/.."
mkdir -p "$OUT"
for lam in 1 2 5 10; do
  if [ "$WHICH" = all ] || [ "$WHICH" = narrow ]; then
    OMP_NUM_THREADS=1 nice -n 19 "$BUILD/rbcsph" run cases/shear.toml --out "$OUT/narrow_l$lam" --overwrite --no-plots \
      --threads 1 --set cytoplasm.viscosity="${lam}e-3" --set time.end=2e-2 --set output.interval=1e-3 \
      --set output.cell_interval=1e-4 --set output.frames=false > "$OUT/narrow_l$lam.log" 2>&1
  fi
  if [ "$WHICH" = all ] || [ "$WHICH" = wide ]; then
    OMP_NUM_THREADS=1 nice -n 19 "$BUILD/rbcsph" run cases/shear_wide.toml --out "$OUT/wide_l$lam" --overwrite \
      --no-plots --threads 1 --set cytoplasm.viscosity="${lam}e-3" --set output.frames=false > "$OUT/wide_l$lam.log" 2>&1
  fi
done
