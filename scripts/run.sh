#!/usr/bin/env bash
# The main job: set up and build, then simulate the synthetic highway (or
# reuse its cache), train and evaluate constant velocity and V-LSTM on it,
# and write the report to runs/quick/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh zoo baselines
build/bin/zoo plugins
echo
build/bin/zoo run configs/experiments/quick.toml "$@"
echo
echo "report: $(pwd)/runs/quick/report.md (and results.csv, intervals.csv, tables.tex, the SVG figures, per-run metrics.json and window_errors.csv beside it)"
