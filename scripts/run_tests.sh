#!/usr/bin/env bash
# The test suite: set up everything (first time only), build the CPU variant (Serial +
# OpenMP) and run every test through CTest on 2 threads.
#   scripts/run_tests.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/scripts/stage_time.sh"
timed "bootstrap" "$root/scripts/bootstrap.sh"
build=${MILLFIRE_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
timed "Release build" cmake --build "$build" -j"$(nproc)"
cd "$build"
timed "Release tests" env OMP_NUM_THREADS=2 OMP_PROC_BIND=false ctest --output-on-failure -j1 --timeout 900
