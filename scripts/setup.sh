#!/usr/bin/env bash
# Installs the Debian packages zoo needs when they are missing, then
# configures and builds zoo into build/ (Ninja, -j2, ccache when present).
# Usage: scripts/setup.sh [cmake --build target ...]   (no target: everything)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ cmake ninja-build ccache
  libtorch-dev libopenblas0-openmp   # without OpenBLAS libtorch uses the ~20x slower reference BLAS
  libeigen3-dev libboost-dev libboost-program-options-dev
  libtomlplusplus-dev libfmt-dev libgtest-dev libbenchmark-dev
  zlib1g-dev                         # reads the shipped .csv.gz samples
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "zoo setup: installing ${missing[*]}" >&2
  sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo > /dev/null || { echo "zoo setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi

jobs=${ZOO_JOBS:-2}
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DZOO_BUILD_TESTS=ON > build.configure.log 2>&1 \
    || { cat build.configure.log >&2; exit 1; }
  mv build.configure.log build/configure.log
fi
if [ $# -gt 0 ]; then
  cmake --build build -j"$jobs" --target "$@"
else
  cmake --build build -j"$jobs"
fi
