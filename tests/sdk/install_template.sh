#!/usr/bin/env bash
# The walk of examples/plugin-template/README.md, as a new author does it:
# install zoo into a prefix, copy the template, change its name in one
# place, build it against the installed SDK, run its tests (zoo check as a
# library call among them), `zoo check` it, and `zoo run` the experiment
# comparing it with constant velocity on the installed US-101 sample.
# Usage: install_template.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
work=$(cd "$build" && pwd)/sdk-test  # fixed paths, so ccache hits on the next run
src=$(cd "$src" && pwd)
rm -rf "$work/prefix" "$work/my-model/src" "$work/my-model/config" "$work/runs"
mkdir -p "$work"
export ZOO_CACHE_DIR="$work/cache"  # the sample's windows, kept between runs
step() { echo "sdk: $1 ($SECONDS s)"; }

cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
zoo="$work/prefix/bin/zoo"
step "installed"

# Copy, and set the name in the one place it is set.
mkdir -p "$work/my-model"
cp -r "$src/examples/plugin-template/." "$work/my-model/"
sed -i 's/set(ZOO_MODEL_NAME "template-linear")/set(ZOO_MODEL_NAME "my-model")/' \
  "$work/my-model/CMakeLists.txt"
grep -q '"my-model"' "$work/my-model/CMakeLists.txt" || { echo "the name did not change"; exit 1; }
launcher=()
if command -v ccache > /dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S "$work/my-model" -B "$work/my-model/build" -G Ninja \
  -DCMAKE_PREFIX_PATH="$work/prefix" "${launcher[@]}" > "$work/configure.log"
cmake --build "$work/my-model/build" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
step "built"
ctest --test-dir "$work/my-model/build" --output-on-failure > "$work/ctest.log" 2>&1 ||
  { cat "$work/ctest.log"; exit 1; }
step "its tests passed"

export ZOO_PLUGIN_PATH="$work/my-model/build"
json=$("$zoo" plugins --json)
grep -q '"name":"my-model"' <<< "$json" || { echo "my-model not listed: $json"; exit 1; }
grep -q '"key":"hidden"' <<< "$json" || { echo "its schema is not listed: $json"; exit 1; }
grep -q '"name":"cv"' <<< "$json" || { echo "installed baselines not listed: $json"; exit 1; }

# A misspelt key is rejected by the installed zoo, naming the model.
if "$zoo" config check "$work/my-model/build/model.toml" --set model.hiden=8 2> "$work/err"; then
  echo "misspelt key accepted"; exit 1
fi
grep -q "model 'my-model' has no key 'hiden' (did you mean 'hidden'?" "$work/err" ||
  { cat "$work/err"; exit 1; }
# The conformance check, as a third-party author runs it on their plugin.
if ! "$zoo" check "$work/my-model/build/model.toml" --threads 2 > "$work/check.log" 2>&1; then
  cat "$work/check.log"; exit 1
fi
grep -q "my-model: 8 of 8 properties passed" "$work/check.log" || { cat "$work/check.log"; exit 1; }
step "zoo check passed"

# A second model in the same plugin, as its README says: its own two files,
# its config, and its .cpp in the plugin's source list. No other file is
# edited: the model registers itself (ZOO_REGISTER), no central list names it.
m="$work/my-model"
files() { (cd "$m" && find . -path ./build -prune -o -type f -print | sort | xargs md5sum); }
files > "$work/before.md5"
cp "$m/CMakeLists.txt" "$work/CMakeLists.before"
rename=(-e 's/LinearMotionModel/SecondMotionModel/g' -e 's/NetImpl/SecondNetImpl/g'
  -e 's/\bNet\b/SecondNet/g' -e 's/"model.h"/"second.h"/' -e 's/ZOO_MODEL_NAME/"my-second-model"/')
sed "${rename[@]}" "$m/src/model.h" > "$m/src/second.h"
sed "${rename[@]}" "$m/src/model.cpp" > "$m/src/second.cpp"
sed -i 's#SOURCES src/model.cpp src/plugin.cpp#SOURCES src/model.cpp src/second.cpp src/plugin.cpp#' \
  "$m/CMakeLists.txt"
sed 's/^name = "my-model"/name = "my-second-model"/' "$m/build/model.toml" > "$m/config/second.toml"
changed=$(files | { diff "$work/before.md5" - || true; } | grep '^[<>]' | awk '{print $3}' |
  sort -u | tr '\n' ' ')
[ "$changed" = "./CMakeLists.txt ./config/second.toml ./src/second.cpp ./src/second.h " ] ||
  { echo "a second model touched: $changed"; exit 1; }
[ "$({ diff "$work/CMakeLists.before" "$m/CMakeLists.txt" || true; } | grep -c '^[<>]')" = 2 ] ||
  { echo "CMakeLists.txt changed beyond its source list"; exit 1; }
cmake --build "$m/build" -j2 > "$work/build2.log" || { cat "$work/build2.log"; exit 1; }
json=$("$zoo" plugins --json)
grep -q '"name":"my-second-model"' <<< "$json" || { echo "my-second-model not listed: $json"; exit 1; }
grep -q '"name":"my-model"' <<< "$json" || { echo "my-model lost: $json"; exit 1; }
if ! "$zoo" check "$m/config/second.toml" --threads 2 > "$work/check2.log" 2>&1; then
  cat "$work/check2.log"; exit 1
fi
grep -q "my-second-model: 8 of 8 properties passed" "$work/check2.log" ||
  { cat "$work/check2.log"; exit 1; }
step "a second model: four files, zoo check passed"

# The comparison with constant velocity on the installed US-101 sample.
(cd "$work" && "$zoo" run my-model/build/compare.toml --threads 2 --quiet) > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; exit 1; }
report="$work/runs/compare-my-model/report.md"
for run in cv model; do
  [ -s "$work/runs/compare-my-model/$run/metrics.json" ] || { echo "no metrics for $run"; exit 1; }
done
grep -q '"model":"my-model"' "$work/runs/compare-my-model/model/metrics.json" ||
  { echo "the model run is not my-model"; exit 1; }
grep -q "ngsim-us101-sample" "$report" || { cat "$report"; exit 1; }
step "zoo run compared it with CV"
echo "sdk: the template walk works: copy, one name, build, test, check, run"
