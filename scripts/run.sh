#!/usr/bin/env bash
# The main job: set up and build, list the plugins, and run the constant-
# velocity model on the built-in demo scene. (The pipeline issue replaces
# the demo with the quick experiment on the simulated highway.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh zoo baselines
build/bin/zoo plugins
echo
build/bin/zoo demo configs/models/cv.toml
