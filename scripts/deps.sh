#!/usr/bin/env bash
# Install the Debian 12 packages rbcsph needs, only those that are missing. Sourced by
# quickstart.sh and test.sh; safe to run repeatedly. Needs root (or sudo) only when something
# is missing.
set -euo pipefail
RBCSPH_PACKAGES=(
  g++ cmake make pkg-config git
  libtomlplusplus-dev libcli11-dev libfmt-dev libnlopt-cxx-dev   # config, CLI, formatting, minimiser
  libhwy-dev                                                    # Google Highway: one SIMD kernel source, every target
  libgtest-dev libbenchmark-dev                                 # tests and benchmarks
  python3-matplotlib python3-numpy python3-vtk9                 # figures; VTK reader for output tests
)
# The test suite also fuzzes the case-file loader with clang's libFuzzer.
if [ "${1:-}" = "--test" ]; then RBCSPH_PACKAGES+=(clang-14 libclang-rt-14-dev); fi
missing=()
for p in "${RBCSPH_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing missing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
