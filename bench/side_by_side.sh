#!/bin/bash
# rbcsph and LAMMPS alternately on the LAMMPS in.poiseuille problem (docs/performance.md).
#   LMP=/tmp/lammps-sph/build/lmp RBCSPH=build/rbcsph bash bench/side_by_side.sh OUTDIR
# Writes OUTDIR/lammps.csv (particles,threads,particle_steps_per_second,run) and
# OUTDIR/rbcsph_<size>_<threads>_<run>.json; REPEAT rounds (default 3), sizes in SIZES.
set -euo pipefail
OUT="${1:?output directory}"
LMP="${LMP:-/tmp/lammps-sph/build/lmp}"
RBCSPH="${RBCSPH:-build/rbcsph}"
# The shared baseline beside the checkout (/work/main) or beside its worktree's folder (/work/wt/NAME).
HERE="$(cd "$(dirname "$0")/.." && pwd)"
for d in "$HERE/../shared" "$HERE/../../shared"; do [ -z "${IN:-}" ] && [ -f "$d/bench/lammps/in.poiseuille" ] && IN="$d/bench/lammps/in.poiseuille"; done
IN="${IN:?set IN to shared/bench/lammps/in.poiseuille}"
REPEAT="${REPEAT:-3}"
SIZES="${SIZES:-5k 20k 80k 320k}"
THREADS="${THREADS:-1 2}"
mkdir -p "$OUT"
echo "particles,threads,particle_steps_per_second,run" > "$OUT/lammps.csv"
geom() { case $1 in 5k) echo "50 100 4000" ;; 20k) echo "100 200 1000" ;; 80k) echo "200 400 250" ;; 320k) echo "400 800 60" ;; esac; }
for r in $(seq 1 "$REPEAT"); do
  for s in $SIZES; do
    read -r nx ny steps <<<"$(geom "$s")"
    for t in $THREADS; do
      if [ "$t" = 1 ]; then cmd="$LMP"; else cmd="mpirun --oversubscribe --allow-run-as-root -np $t $LMP"; fi
      (cd "$OUT" && $cmd -in "$IN" -log "lmp_${s}_${t}_$r.log" -screen none -var nx "$nx" -var ny "$ny" \
        -var nsteps "$steps" -var tag "${s}_$t" >/dev/null)
      python3 - "$OUT/lmp_${s}_${t}_$r.log" "$t" "$r" >> "$OUT/lammps.csv" <<'PY'
import re, sys
m = re.search(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", open(sys.argv[1]).read())
print(f"{m[4]},{sys.argv[2]},{int(m[4]) * int(m[3]) / float(m[1]):.6g},{sys.argv[3]}")
PY
      "$RBCSPH" bench -p "lammps-$s" -j "$t" --repeats 1 --seconds 2 --json "$OUT/rbcsph_${s}_${t}_$r.json"
      echo "round $r $s threads $t: lammps $(tail -1 "$OUT/lammps.csv") ($(cut -d' ' -f1-3 /proc/loadavg))"
    done
  done
done
