#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: install what is missing, build
# (Release, warnings as errors) and run every tier (unit, validation, regression, scripts).
#   bash scripts/test.sh            # everything
#   CTEST_ARGS="-L unit" bash scripts/test.sh   # one tier
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
JOBS="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRBCSPH_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$JOBS"
# Tests run one thread each by default (they run side by side); tests that compare thread
# counts set their own.
(cd build && OMP_NUM_THREADS=1 ctest --output-on-failure -j"$JOBS" ${CTEST_ARGS:-})
