#!/usr/bin/env bash
# The vector kernels on ARM without an ARM machine: cross-build the unit tests of the pair loop,
# the walls, the kicks, the screen and the EOS for aarch64 (Highway's NEON target and the
# portable fallback) and run them under qemu. Not part of scripts/test.sh (it installs a cross
# toolchain and arm64 libraries, ~300 MB, and takes minutes): run it after changing a kernel.
#   bash scripts/check_aarch64.sh            # needs root (apt) the first time
set -euo pipefail
cd "$(dirname "$0")/.."
OUT="${OUT:-/tmp/rbcsph-aarch64}"
mkdir -p "$OUT"
if ! command -v aarch64-linux-gnu-g++ >/dev/null || ! command -v qemu-aarch64 >/dev/null ||
   [ ! -e /usr/lib/aarch64-linux-gnu/libhwy.so ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO dpkg --add-architecture arm64
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends g++-aarch64-linux-gnu qemu-user \
    libhwy-dev:arm64 libfmt-dev:arm64 libgtest-dev:arm64 >/dev/null
fi
# The same target policy as src/CMakeLists.txt (rbcsph_simd), and the project's warnings.
FLAGS=(-std=c++20 -O2 -fopenmp -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion -Werror
  -Wno-stringop-overflow -Wno-array-bounds -Wno-restrict -idirafter /usr/include -Isrc
  -DHWY_COMPILE_ALL_ATTAINABLE "-DHWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_SVE|HWY_SVE2|HWY_SVE_256|HWY_SVE2_128)"
  "-DRBCSPH_SOURCE_DIR=\"$PWD\"" "-DRBCSPH_BINARY=\"/nonexistent\"")
objs=()
for f in src/core/particles.cpp src/neighbor/*.cpp src/simd/*.cpp src/sph/*.cpp src/boundary/*.cpp src/integrate/*.cpp; do
  o="$OUT/$(basename "$f").o"; objs+=("$o")
  aarch64-linux-gnu-g++ "${FLAGS[@]}" -c "$f" -o "$o" &
done
wait
export QEMU_LD_PREFIX=/usr/aarch64-linux-gnu LD_LIBRARY_PATH=/usr/lib/aarch64-linux-gnu OMP_NUM_THREADS=1
for t in test_pair_loop test_simd_kernels; do
  aarch64-linux-gnu-g++ "${FLAGS[@]}" "tests/unit/$t.cpp" "${objs[@]}" -o "$OUT/$t" -L/usr/lib/aarch64-linux-gnu \
    -Wl,-rpath-link,/usr/lib/aarch64-linux-gnu -lgtest_main -lgtest -lfmt -lhwy -lpthread
  # The tests that run the program (RbcsphSimd.*) need an ARM build of all of it: left out.
  qemu-aarch64 "$OUT/$t" --gtest_filter='-RbcsphSimd.*'
done
