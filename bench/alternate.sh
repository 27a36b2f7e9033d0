#!/bin/bash
# Run `rbcsph bench` alternately for several binaries or thread counts, so that all of them see
# the same minutes of the host's load (docs/performance.md: the host's noise is 10-30 % and
# more), and print for each the best run and the median of each round's median.
#   bash bench/alternate.sh -p lammps-20k -j 1 -r 5 A_BINARY B_BINARY       # A/B of two builds
#   bash bench/alternate.sh -p lammps-20k -j "1 2" -r 5 build/rbcsph        # one thread against two
#   bash bench/alternate.sh -p shear -t "avx512 avx2" -r 5 build/rbcsph      # two SIMD targets
# Options: -p problem (rbcsph bench -p), -j thread counts (space-separated), -r rounds,
# -s seconds per timed run (default 0.25), -n timed runs per measurement (default 5),
# -t SIMD targets (RBCSPH_SIMD values, space-separated; default: the best the machine has).
set -euo pipefail
problem=lammps-20k threads=1 rounds=5 seconds=0.25 runs=5 targets=best
while getopts "p:j:r:s:n:t:" o; do
  case $o in
    p) problem=$OPTARG ;; j) threads=$OPTARG ;; r) rounds=$OPTARG ;; s) seconds=$OPTARG ;; n) runs=$OPTARG ;;
    t) targets=$OPTARG ;;
    *) echo "usage: $0 [-p problem] [-j 'threads'] [-r rounds] [-s seconds] [-n runs] [-t 'targets'] BINARY..." >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
[ $# -ge 1 ] || { echo "$0: give at least one rbcsph binary" >&2; exit 2; }
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for r in $(seq 1 "$rounds"); do
  for bin in "$@"; do
    for simd in $targets; do
      for t in $threads; do
        if [ "$simd" = best ]; then env=(); key="$bin"; else env=(RBCSPH_SIMD="$simd"); key="$bin simd=$simd"; fi
        line=$(env "${env[@]}" "$bin" bench -p "$problem" -j "$t" -r "$runs" --seconds "$seconds" 2>&1 |
          grep -oE "[0-9.]+ M particle-steps/s \[[0-9.]+-[0-9.]+\]")
        # "median M particle-steps/s [min-max]" -> binary [target] threads median max
        echo "${key// /_} threads=$t $(echo "$line" | sed -E 's/^([0-9.]+) .*-([0-9.]+)\]$/\1 \2/')" >> "$rows"
      done
    done
  done
done
python3 - "$problem" "$rows" <<'PY'
import statistics as st
import sys

med, best, order = {}, {}, []
for row in open(sys.argv[2]):
    b, t, m, x = row.split()
    k = f"{b} {t}"
    if k not in med:
        med[k], best[k] = [], 0.0
        order.append(k)
    med[k].append(float(m))
    best[k] = max(best[k], float(x))
print(f"{sys.argv[1]}, M particle-steps/s: best run, median of the rounds' medians (the rounds' medians)")
for k in order:
    rounds = " ".join(f"{v:.2f}" for v in med[k])
    print(f"  {k}: best {best[k]:.2f}  median {st.median(med[k]):.2f}  ({rounds})")
PY
