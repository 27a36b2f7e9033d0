#!/usr/bin/env bash
# Converged cells (issue 14): the shear and Poiseuille cell cases at fluid spacings of 0.4, 0.2
# and 0.1 um with the implicit viscous step, the membrane's particle count scaled with the
# spacing (44, 88, 176: its spacing l0 = 2 R0 sin(pi/N) stays near the fluid's) and its
# stiffnesses rescaled by membrane::makeParams as docs/membrane.md says (Kl ~ l0, Kb ~ 1/l0,
# Ks fixed). The shear channel is 8 um wide here (cases/shear.toml: 7 um, not a multiple of
# 0.4 um), the plates at +-2.286 mm/s for the same shear rate of 571 1/s.
#   [END=4e-3] bash scripts/study_convergence.sh BUILD_DIR OUT_DIR [shear|poiseuille|all] [0.4 0.2 0.1]
# Each run writes summary.json with the headline metrics; scripts/plot_convergence.py OUT_DIR
# FIGURE.png prints the table and draws the figure of docs/validation.md 5.5.
# Each run is END seconds of simulated time (default 4 ms: the shapes are not settled yet, but the
# comparison is at the same time for every spacing); one thread each, under nice. The 0.1 um runs
# take the longest (hours on the shared 2-core development machine).
set -euo pipefail
BUILD="${1:?build directory}"
OUT="${2:?output directory}"
WHICH="${3:-all}"
shift 3 || true
SPACINGS="${*:-0.4 0.2 0.1}"
END="${END:-4e-3}"
cd "$(dirname "$0")/.."
mkdir -p "$OUT"
particles() { case "$1" in 0.4) echo 44 ;; 0.2) echo 88 ;; 0.1) echo 176 ;; *) echo "spacing $1 not in 0.4 0.2 0.1" >&2; exit 2 ;; esac; }
for dx in $SPACINGS; do
  n=$(particles "$dx")
  if [ "$WHICH" = all ] || [ "$WHICH" = shear ]; then
    OMP_NUM_THREADS=1 nice -n 19 "$BUILD/rbcsph" run cases/shear.toml --out "$OUT/shear_dx$dx" --overwrite --no-plots \
      --threads 1 --set fluid.spacing="${dx}e-6" --set membrane.particles="$n" --set domain.width=8.0e-6 \
      --set walls.bottom_velocity=-2.2857142857142857e-3 --set walls.top_velocity=2.2857142857142857e-3 \
      --set output.frames=false --set time.end="$END" > "$OUT/shear_dx$dx.log" 2>&1
  fi
  if [ "$WHICH" = all ] || [ "$WHICH" = poiseuille ]; then
    OMP_NUM_THREADS=1 nice -n 19 "$BUILD/rbcsph" run cases/poiseuille.toml --out "$OUT/poiseuille_dx$dx" --overwrite \
      --no-plots --threads 1 --set fluid.spacing="${dx}e-6" --set membrane.particles="$n" \
      --set output.frames=false --set time.end="$END" > "$OUT/poiseuille_dx$dx.log" 2>&1
  fi
done
