#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: install what is missing, build
# (Release, warnings as errors) and run every tier (unit, validation, regression, scripts).
#   bash scripts/test.sh            # everything
#   CTEST_ARGS="-L unit" bash scripts/test.sh   # one tier
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh --test
JOBS="$(nproc)"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DRBCSPH_BUILD_TESTS=ON >/dev/null
cmake --build build -j"$JOBS"
# Tests run one thread each by default (they run side by side); tests that compare thread
# counts set their own.
(cd build && OMP_NUM_THREADS=1 ctest --output-on-failure -j"$JOBS" ${CTEST_ARGS:-})
[ -n "${CTEST_ARGS:-}" ] && exit 0

# The same code under AddressSanitizer + UndefinedBehaviorSanitizer (every SIMD target the
# machine has, as in the Release build): the unit and regression tiers. The validation tier runs the same code paths
# for longer and is left to the Release build above to keep CI short.
echo "== sanitizers (ASan + UBSan): unit and regression tiers"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRBCSPH_SANITIZE=ON -DRBCSPH_BUILD_BENCH=OFF >/dev/null
cmake --build build-asan -j"$JOBS"
(cd build-asan && OMP_NUM_THREADS=1 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 ctest --output-on-failure -j"$JOBS" -L "unit|regression")

# The case-file loader under libFuzzer for a fixed time (fuzz/build_and_run.sh).
echo "== fuzzing the case-file loader for ${FUZZ_SECONDS:-30} s"
FUZZ_SECONDS="${FUZZ_SECONDS:-30}" bash fuzz/build_and_run.sh
