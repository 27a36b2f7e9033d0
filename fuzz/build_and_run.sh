#!/usr/bin/env bash
# Build the libFuzzer target for the case-file loader and run it for a fixed time.
#
#   fuzz/build_and_run.sh                 # 60 s
#   FUZZ_SECONDS=600 fuzz/build_and_run.sh
#
# Environment: FUZZ_SECONDS (default 60), FUZZ_BUILD_DIR (default build-fuzz in the repo root),
# FUZZ_CXX (default clang++-14), FUZZ_MAX_LEN (default 16384 bytes per input),
# FUZZ_TOML=shared (default: link Debian's -ltomlplusplus, as the program does) or header (compile
# toml++ header-only so its parser is instrumented too: better coverage guidance into the parser).
# Needs Debian's clang-14 and libclang-rt-14-dev (libFuzzer). Not part of the CMake build (gcc).
#
# Seeds: cases/*.toml and tests/data/bad_cases/*.toml, plus a few override inputs. New inputs go
# to $FUZZ_BUILD_DIR/corpus (kept between runs); a crash, sanitizer report, leak or an input
# slower than 10 s is written to $FUZZ_BUILD_DIR/artifacts/ and the script exits non-zero.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${FUZZ_BUILD_DIR:-$ROOT/build-fuzz}
SECS=${FUZZ_SECONDS:-60}
CXX=${FUZZ_CXX:-clang++-14}
MAX_LEN=${FUZZ_MAX_LEN:-16384}
TOML=${FUZZ_TOML:-shared}

command -v "$CXX" >/dev/null || { echo "build_and_run.sh: $CXX not found (apt-get install clang-14 libclang-rt-14-dev)" >&2; exit 2; }
mkdir -p "$BUILD/corpus" "$BUILD/artifacts"
rm -rf "$BUILD/seeds"
mkdir -p "$BUILD/seeds"

case "$TOML" in
  shared) TOML_FLAGS=(-DTOML_HEADER_ONLY=0 -DTOML_SHARED_LIB=1); TOML_LIBS=(-ltomlplusplus) ;;
  # toml++ 3.3's debug assertion in parse_key() fires on headers like "[+a]" or "[[[1]]]" before
  # the parser reports a normal parse error (marzer/tomlplusplus PR #301, fixed after 3.3).
  # Debian's GCC-built libtomlplusplus.so compiles it out (no NDEBUG assumption under GCC 12),
  # so it is compiled out here too; ASan and UBSan still watch the parser.
  header) TOML_FLAGS=(-DTOML_HEADER_ONLY=1 "-DTOML_ASSERT(expr)=static_cast<void>(0)"); TOML_LIBS=() ;;
  *) echo "build_and_run.sh: FUZZ_TOML must be shared or header" >&2; exit 2 ;;
esac

echo "build_and_run.sh: building $BUILD/fuzz_config ($CXX, toml++ $TOML)" >&2
"$CXX" -std=c++20 -g -O1 -fno-omit-frame-pointer \
  -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror \
  "${TOML_FLAGS[@]}" -I "$ROOT/src" \
  "$ROOT/fuzz/fuzz_config.cpp" "$ROOT/src/io/config.cpp" \
  "${TOML_LIBS[@]}" -o "$BUILD/fuzz_config"

cp "$ROOT"/cases/*.toml "$BUILD/seeds/"
cp "$ROOT"/tests/data/bad_cases/*.toml "$BUILD/seeds/"
printf '!fluid.spacing=1e-6\n[fluid]\nspacing = 2.5e-5\n' > "$BUILD/seeds/override_number.toml"
printf '!time.dt=auto\n[time]\ndt = 1e-9\n' > "$BUILD/seeds/override_word.toml"
printf '!domain.length.x=1\n[domain]\nlength = 1.0\n' > "$BUILD/seeds/override_below_value.toml"
echo "build_and_run.sh: $(ls "$BUILD/seeds" | wc -l) seeds, $(ls "$BUILD/corpus" | wc -l) inputs kept from earlier runs; running ${SECS} s" >&2

# libFuzzer exits 0 when the time is up with no finding, non-zero on a crash, leak or timeout.
set +e
"$BUILD/fuzz_config" -max_total_time="$SECS" -max_len="$MAX_LEN" -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$BUILD/artifacts/" "$BUILD/corpus" "$BUILD/seeds" 2>&1 | tee "$BUILD/fuzz.log"
rc=${PIPESTATUS[0]}
set -e
execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$BUILD/fuzz.log" | grep -o '[0-9]*$' || echo "?")
if [ "$rc" -ne 0 ]; then
  echo "build_and_run.sh: FOUND a problem (libFuzzer exit $rc); reproducer in $BUILD/artifacts/" >&2
  exit 1
fi
echo "build_and_run.sh: no finding in ${SECS} s, ${execs} executions (toml++ $TOML)" >&2
