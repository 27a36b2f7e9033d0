#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: install what is missing, build (Release), run
# the default case and write its figures.
#   bash scripts/quickstart.sh [CASE.toml] [OUT_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
CASE="${1:-cases/shear.toml}"
OUT="${2:-runs/$(basename "$CASE" .toml)}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target rbcsph
./build/rbcsph run "$CASE" --out "$OUT" --overwrite
echo "== results in $OUT (open $OUT/run.pvd in ParaView; figures: $OUT/*.png; metrics: $OUT/summary.json)"
