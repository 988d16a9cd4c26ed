#!/usr/bin/env bash
# Compiles and links the CUDA variant of the whole project (Serial + OpenMP + CUDA,
# nvcc 13, AMPERE80; the H100 JITs its PTX). Nothing runs it here: a binary with the
# CUDA backend needs a GPU driver at Kokkos::initialize. Its host code is built for the
# compiler's default target: the bundle runs on another machine's CPU.
#   scripts/build_cuda.sh [BUILD_DIR]     (default: build-cuda)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-cuda}
"$root/scripts/bootstrap.sh" --cuda
export PATH=/usr/local/cuda/bin:$PATH
cache=${MILLFIRE_CACHE:-/opt/millfire}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DMILLFIRE_KOKKOS_VARIANT=serial-openmp-cuda-ampere80 \
  -DCMAKE_CXX_COMPILER="$cache/kokkos-3.4.01-serial-openmp-cuda-ampere80/bin/nvcc_wrapper" \
  -DMILLFIRE_HOST_ARCH= -DMILLFIRE_ENABLE_TESTS=OFF > "$build.configure.log" 2>&1 || { cat "$build.configure.log"; exit 1; }
# nvcc repeats Eigen's host/device warnings for every instantiation: keep them in the log.
if ! cmake --build "$build" -j"$(nproc)" > "$build.build.log" 2>&1; then
  grep -E "error|Error" -A5 "$build.build.log" | head -n 60
  echo "CUDA variant: build failed (full log: $build.build.log)"
  exit 1
fi
test -x "$build/core/millfire"
echo "CUDA variant built: $build/core/millfire (backends: cuda, openmp, serial)"
