#!/usr/bin/env bash
# Compiles and links the CUDA variant of the whole project (Serial + OpenMP + CUDA, nvcc 13;
# GPU code for sm_80 and sm_90 with compute_80 PTX), its test suite and its benchmarks, for
# a GPU machine: the renderer with it (render.backend = "egl" draws the footage on the GPU;
# its tests run in the host builds), host code for the compiler's default target (the
# binaries run on another machine's CPU), the test files at -O1 (their host side is most of
# nvcc's time; the libraries they test keep -O3) and the kernel test files in groups
# (MILLFIRE_TEST_UNITY, tests/CMakeLists.txt). Nothing runs here: a binary with the CUDA
# backend needs a GPU and its driver at Kokkos::initialize.
#   scripts/build_cuda.sh [BUILD_DIR]     (default: build-cuda)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-cuda}
source "$root/scripts/stage_time.sh"
timed "bootstrap (CUDA Kokkos)" "$root/scripts/bootstrap.sh" --cuda
export PATH=/usr/local/cuda/bin:$PATH
cache=${MILLFIRE_CACHE:-/opt/millfire}
variant=serial-openmp-cuda-sm80-sm90
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMILLFIRE_KOKKOS_VARIANT=$variant \
  -DCMAKE_CXX_COMPILER="$cache/kokkos-3.4.01-$variant/bin/nvcc_wrapper" \
  -DMILLFIRE_HOST_ARCH= -DMILLFIRE_ENABLE_RENDER=ON -DMILLFIRE_ENABLE_TESTS=ON -DMILLFIRE_ENABLE_MPI=OFF \
  -DMILLFIRE_TEST_OPTIMIZATION=-O1 -DMILLFIRE_TEST_UNITY=ON \
  > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
# nvcc repeats Eigen's host/device warnings for every instantiation: keep them in the log.
if ! timed "CUDA build" cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1; then
  grep -E "error|Error" -A5 "$build.build.log" | head -n 80
  echo "CUDA variant: build failed (full log: $build.build.log)"
  exit 1
fi
for exe in core/millfire tests/millfire_tests benchmarks/millfire_step_benchmark benchmarks/render/millfire_render_benchmark; do
  test -x "$build/$exe"
done
echo "CUDA variant built in $build: core/millfire, tests/millfire_tests, benchmarks/millfire_step_benchmark," \
  "benchmarks/render/millfire_render_benchmark (backends: cuda, openmp, serial)"
