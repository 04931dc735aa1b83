#!/usr/bin/env bash
# Installs zoo into a prefix, builds examples/plugin-template against it out
# of tree, and checks that the installed `zoo` finds and runs the template.
# Usage: install_template.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(cd "$build" && pwd)/sdk-test  # fixed paths, so ccache hits on the next run
src=$(cd "$src" && pwd)
rm -rf "$work"
mkdir -p "$work"

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$src/examples/plugin-template" -B "$work/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" "${launcher[@]}" > "$work/configure.log"
cmake --build "$work/build" -j2 > "$work/build.log"

zoo="$work/prefix/bin/zoo"
json=$(ZOO_PLUGIN_PATH="$work/build" "$zoo" plugins --json)
grep -q '"name":"template-linear"' <<< "$json" || { echo "template-linear not listed: $json"; exit 1; }
grep -q '"name":"cv"' <<< "$json" || { echo "installed baselines not listed: $json"; exit 1; }

out=$(ZOO_PLUGIN_PATH="$work/build" "$zoo" demo "$src/examples/plugin-template/config/template.toml" --threads 1)
grep -q "model 'template-linear'" <<< "$out" || { echo "template did not predict: $out"; exit 1; }
[ "$(grep -c ' s ' <<< "$out")" -eq 5 ] || { echo "expected 5 horizons: $out"; exit 1; }

# A misspelt key in the template's config is caught by the installed zoo.
if ZOO_PLUGIN_PATH="$work/build" "$zoo" config check \
    "$src/examples/plugin-template/config/template.toml" --set model.hiden=8 2> "$work/err"; then
  echo "misspelt key accepted"; exit 1
fi
grep -q "did you mean 'model.hidden'" "$work/err" || { cat "$work/err"; exit 1; }
# The conformance check, as a third-party author runs it on their plugin.
if ! ZOO_PLUGIN_PATH="$work/build" "$zoo" check "$src/examples/plugin-template/config/template.toml" \
    --threads 1 > "$work/check.log" 2>&1; then
  cat "$work/check.log"; exit 1
fi
grep -q "template-linear: 8 of 8 properties passed" "$work/check.log" || { cat "$work/check.log"; exit 1; }
echo "sdk: installed zoo lists, runs and checks the out-of-tree template"
