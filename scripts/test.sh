#!/usr/bin/env bash
# Set up, build everything (tests included) and run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build -j"${ZOO_JOBS:-2}" --output-on-failure
