#!/usr/bin/env bash
# The test suite built and run once under AddressSanitizer and UndefinedBehaviorSanitizer
# (a separate build directory; Serial + OpenMP, with the renderer): any invalid memory
# access or undefined behaviour fails the test that meets it. Built without MPI: Open MPI's
# runtime keeps memory to the end that LeakSanitizer would report as leaks. -O1, the level
# AddressSanitizer's documentation advises (the build takes two thirds of -O2's CPU time),
# with line tables only (-g1: the reports' stack traces name files and lines; the code is
# that of -g, in a third less compile time). The executables are linked at a fixed address
# (-no-pie): the instrumented test binary then starts in half the time (0.17 s against
# 0.34 s, 2.4 million relocations less), and CTest starts it once a test. The kernel test
# files compile in groups (MILLFIRE_TEST_UNITY, tests/CMakeLists.txt).
#   scripts/run_sanitized_tests.sh [BUILD_DIR]     (default: build-sanitize)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-sanitize}
source "$root/scripts/stage_time.sh"
timed "bootstrap" "$root/scripts/bootstrap.sh"
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_EXE_LINKER_FLAGS="$flags -no-pie" \
  -DMILLFIRE_ENABLE_BENCHMARKS=OFF -DMILLFIRE_ENABLE_MPI=OFF -DMILLFIRE_TEST_UNITY=ON > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
timed "sanitized build" cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1 || { tail -n 60 "$build.build.log"; exit 1; }
cd "$build"
# Leaks are not errors here: Mesa and libgomp keep their allocations to the exit.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The calibration test pins the figures of the Release build's chaotic trajectory, which
# this build (-O1, instrumented) follows otherwise; every other test runs.
timed "sanitized tests" env OMP_NUM_THREADS=2 OMP_PROC_BIND=false ctest --output-on-failure -j1 --timeout 1800 \
  -E '^Calibrate\.FindsTheBallRestitutionInputOfTheSmallCase$'
