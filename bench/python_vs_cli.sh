#!/bin/bash
# Stepping from Python (Simulation.step, bench/bench_python.py) against the program
# (`rbcsph bench`) on the same problem, alternately in one window so that both see the same
# minutes of the host's load (docs/performance.md), and the ratio of the medians of the rounds'
# medians. Both build the case the same way and time whole steps after the same warm-up.
#   bash bench/python_vs_cli.sh [-p shear] [-j 1] [-r 9] [-s 0.25] [-n 5] [BUILD_DIR]
set -euo pipefail
problem=shear threads=1 rounds=9 seconds=0.25 runs=5
while getopts "p:j:r:s:n:" o; do
  case $o in
    p) problem=$OPTARG ;; j) threads=$OPTARG ;; r) rounds=$OPTARG ;; s) seconds=$OPTARG ;; n) runs=$OPTARG ;;
    *) echo "usage: $0 [-p problem] [-j threads] [-r rounds] [-s seconds] [-n runs] [BUILD_DIR]" >&2; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
build=${1:-build}
here=$(cd "$(dirname "$0")" && pwd)
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
pattern="[0-9.]+ M particle-steps/s \[[0-9.]+-[0-9.]+\]"
for r in $(seq 1 "$rounds"); do
  # Alternate which goes first, so that neither always follows the other.
  if [ $((r % 2)) -eq 1 ]; then order="cli python"; else order="python cli"; fi
  for who in $order; do
    if [ "$who" = cli ]; then
      line=$("$build/rbcsph" bench -p "$problem" -j "$threads" -r "$runs" --seconds "$seconds" 2>&1 | grep -oE "$pattern")
    else
      line=$(PYTHONPATH="$build/python" /usr/bin/python3 "$here/bench_python.py" -p "$problem" -j "$threads" \
        -r "$runs" --seconds "$seconds" 2>&1 | grep -oE "$pattern")
    fi
    echo "$who $(echo "$line" | sed -E 's/^([0-9.]+) .*\[([0-9.]+)-([0-9.]+)\]$/\1 \2 \3/')" >> "$rows"
  done
done
/usr/bin/python3 - "$problem" "$threads" "$rows" <<'PY'
import statistics as st
import sys

med = {"cli": [], "python": []}
for row in open(sys.argv[3]):
    who, m, lo, hi = row.split()
    med[who].append(float(m))
print(f"{sys.argv[1]}, {sys.argv[2]} thread(s), M particle-steps/s, median of each run's repeats, by round:")
for who, v in med.items():
    print(f"  {who:6s}: median {st.median(v):.3f}  ({' '.join(f'{x:.2f}' for x in v)})")
ratios = [c / p for c, p in zip(med["cli"], med["python"])]
print(f"  cli/python per round: {' '.join(f'{x:.4f}' for x in ratios)}")
print(f"  Python overhead: {100 * (st.median(med['cli']) / st.median(med['python']) - 1):+.2f} % "
      f"(ratio of the medians), {100 * (st.median(ratios) - 1):+.2f} % (median of the rounds' ratios)")
PY
