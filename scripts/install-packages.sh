#!/usr/bin/env bash
# Installs the Debian packages zoo needs, and those named on the command
# line, where they are missing (apt-get, as root or through sudo). Used by
# setup.sh, and by fuzz.sh with clang's.
set -euo pipefail
packages=(
  g++ cmake ninja-build ccache
  libtorch-dev libopenblas0-openmp   # without OpenBLAS libtorch uses the ~20x slower reference BLAS
  libeigen3-dev libboost-dev libboost-program-options-dev
  libtomlplusplus-dev libfmt-dev libgtest-dev libbenchmark-dev
  zlib1g-dev                         # reads the shipped .csv.gz samples
  libdnnl-dev ocl-icd-opencl-dev     # oneDNN: zoo::nn::linear's products (its CMake config wants OpenCL's)
  libgloo-dev                        # the headers of c10d's Gloo process group (data-parallel training)
  python3-dev python3-pybind11 python3-torch python3-pytest  # the Python module (python/) and its suite
  "$@"
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2> /dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "zoo setup: installing ${missing[*]}" >&2
sudo=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo > /dev/null || { echo "zoo setup: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo=(sudo)
fi
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
