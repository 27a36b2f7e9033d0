#!/bin/bash
# The fifth round's tables (docs/performance.md, "Fifth round"), in one window:
#   bash bench/fifth_round.sh OUTDIR BASE_BINARY [NEW_BINARY] [V3_BINARY]
# BASE_BINARY: rbcsph at 4f4fb23 built with its own defaults (-march=native); NEW_BINARY:
# build/rbcsph (default); V3_BINARY: a build with -DCMAKE_CXX_FLAGS=-march=x86-64-v3 (optional).
# LMP (default /tmp/lammps-sph/build/lmp) for the side-by-side rounds; SHEAR=0 skips the whole
# shear run. On a host that schedules per session (autogroup: nice in another session does not
# yield), run it as `setsid bash -c 'echo -19 > /proc/self/autogroup; bash bench/fifth_round.sh ...'`.
set -u
cd "$(dirname "$0")/.."
OUT=${1:?output directory}; BASE=${2:?4f4fb23 binary}; NEW=${3:-build/rbcsph}; V3=${4:-}
LMP=${LMP:-/tmp/lammps-sph/build/lmp}
mkdir -p "$OUT"
load() { echo "load: $(cut -d' ' -f1-3 /proc/loadavg)"; }
alt() { bash bench/alternate.sh -r 5 -n 3 -s 0.4 "$@"; load; }
{
  load; grep -m1 "model name" /proc/cpuinfo
  echo "== the AVX-512 path against 4f4fb23"
  for p in lammps-20k lammps-80k; do for j in 1 2; do alt -p $p -j $j "$BASE" "$NEW"; done; done
  echo "== AVX2 against AVX-512, one thread (RBCSPH_SIMD)"
  for p in lammps-20k shear; do alt -p $p -j 1 -t "avx512 avx2" "$NEW"; done
  echo "== two threads against one"
  for p in shear lammps-20k lammps-80k poiseuille-cell; do alt -p $p -j "1 2" "$NEW"; done
  if [ -n "$V3" ]; then
    echo "== a build for x86-64-v3 (AVX2 everywhere outside the kernels) against the default build"
    alt -p lammps-20k -j 1 "$NEW" "$V3"
    alt -p lammps-20k -j 1 -t avx2 "$NEW" "$V3"
  fi
} 2>&1 | tee "$OUT/alternate.txt"
if [ -x "$LMP" ]; then
  for t in avx512 avx2; do
    RBCSPH_SIMD=$t LMP="$LMP" RBCSPH="$NEW" SIZES="5k 20k 80k" REPEAT=3 bash bench/side_by_side.sh "$OUT/sbs_$t" > "$OUT/sbs_$t.log" 2>&1
    python3 bench/summarise_side_by_side.py "$OUT/sbs_$t" | tee "$OUT/sbs_$t.txt"
  done
fi
if [ "${SHEAR:-1}" != 0 ]; then
  load | tee "$OUT/shear_run.txt"
  /usr/bin/time -f "%e s wall, %U s user" "$NEW" run cases/shear.toml --out "$OUT/shear" --threads 2 --overwrite \
    2>&1 | tail -2 | tee -a "$OUT/shear_run.txt"
  load | tee -a "$OUT/shear_run.txt"
fi
