#!/usr/bin/env bash
# The test suite built and run once under AddressSanitizer and UndefinedBehaviorSanitizer
# (a separate build directory; Serial + OpenMP, with the renderer): any invalid memory
# access or undefined behaviour fails the test that meets it. Built without MPI: Open MPI's
# runtime keeps memory to the end that LeakSanitizer would report as leaks.
#   scripts/run_sanitized_tests.sh [BUILD_DIR]     (default: build-sanitize)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitize}
"$root/scripts/bootstrap.sh"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" \
  -DMILLFIRE_ENABLE_BENCHMARKS=OFF -DMILLFIRE_ENABLE_MPI=OFF > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1 || { tail -n 60 "$build.build.log"; exit 1; }
cd "$build"
# Leaks are not errors here: Mesa and libgomp keep their allocations to the exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The calibration test pins the figures of the Release build's chaotic trajectory, which
# this build (-O2, instrumented) follows otherwise; every other test runs.
OMP_NUM_THREADS=2 OMP_PROC_BIND=false ctest --output-on-failure -j1 --timeout 1800 \
  -E '^Calibrate\.FindsTheBallRestitutionInputOfTheSmallCase$'
