#!/usr/bin/env bash
# Set up, build everything (tests included) and run the whole test suite.
#   scripts/test.sh              the suite (what CI runs)
#   scripts/test.sh --sanitize   the core, datasets and fuzz-replay suites built
#                                with AddressSanitizer + UndefinedBehaviorSanitizer
#                                into build-sanitize/ (README "Reliability")
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=${ZOO_JOBS:-2}
if [ "${1:-}" = "--sanitize" ]; then
  bash scripts/install-packages.sh
  if [ ! -f build-sanitize/build.ninja ]; then
    cmake -S . -B build-sanitize -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DZOO_SANITIZE=ON \
      -DZOO_BUILD_TESTS=ON > build-sanitize.configure.log 2>&1 \
      || { cat build-sanitize.configure.log >&2; exit 1; }
    mv build-sanitize.configure.log build-sanitize/configure.log
  fi
  fuzz=(csv ngsim highd ethucy config json window_cache checkpoint published)
  cmake --build build-sanitize -j"$jobs" --target zoo_core_tests zoo_datasets_tests \
    "${fuzz[@]/#/zoo_fuzz_replay_}"
  # scripts/leaks.supp says what is suppressed and why.
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export LSAN_OPTIONS=suppressions=$PWD/scripts/leaks.supp:print_suppressions=0
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ctest --test-dir build-sanitize -j"$jobs" --output-on-failure -R '^(core|datasets|fuzz)\.' \
    -E '^fuzz\.published$'
  exit 0
fi
bash scripts/setup.sh
ctest --test-dir build -j"$jobs" --output-on-failure
