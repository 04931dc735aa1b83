#!/usr/bin/env bash
# The main job: set up and build, then train and evaluate constant velocity,
# S-LSTM and CS-LSTM on the US-101 sample that ships with zoo (real NGSIM
# vehicles), and write the report, with the published figures beside ours,
# to runs/quick/report.md.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh zoo baselines
build/bin/zoo plugins
echo
# Two runs at a time, one thread each (unless the caller says otherwise).
parallel=(--jobs 2)
for a in "$@"; do case "$a" in --jobs* | --nproc*) parallel=() ;; esac; done
build/bin/zoo run configs/experiments/quick.toml "${parallel[@]}" "$@"
echo
echo "report: $(pwd)/runs/quick/report.md (and results.csv, intervals.csv, tables.tex, the SVG figures, per-run metrics.json and window_errors.csv beside it)"
