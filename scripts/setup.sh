#!/usr/bin/env bash
# Installs the Debian packages zoo needs when they are missing, then
# configures and builds zoo into build/ (Ninja, -j2, ccache when present).
# Usage: scripts/setup.sh [cmake --build target ...]   (no target: everything)
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-packages.sh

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
