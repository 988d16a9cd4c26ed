#!/usr/bin/env bash
# Makes the Kokkos 3.4.01 source tree build with nvcc 13 (idempotent).
#  1. Kokkos_Cuda_Half.hpp: CUDA 13's __half no longer converts the way Kokkos 3.4's
#     half_t expects; disable the CUDA half_t so the generic fallback in Kokkos_Half.hpp is used.
#  2. Kokkos_CudaSpace.cpp: CUDA 13's cudaMemPrefetchAsync takes a cudaMemLocation and flags.
#  3. bin/nvcc_wrapper: its default sm_35 is rejected by nvcc 13; default to sm_80
#     (Kokkos passes its own -arch for AMPERE80 anyway).
#  4. bin/nvcc_wrapper: it refuses a second architecture flag ("ARCH is being set twice"),
#     so Kokkos' -arch=sm_80 and millfire's -gencode=arch=compute_90,code=sm_90 could not
#     both reach nvcc; each -gencode=... now goes through beside the -arch.
set -euo pipefail
k=${1:?usage: patch_kokkos_cuda13.sh KOKKOS_SOURCE_DIR}
half="$k/core/src/Cuda/Kokkos_Cuda_Half.hpp"
space="$k/core/src/Cuda/Kokkos_CudaSpace.cpp"
wrap="$k/bin/nvcc_wrapper"
if ! grep -q MILLFIRE_PATCHED "$half"; then
  sed -i '0,/^#ifdef KOKKOS_ENABLE_CUDA$/s//#if defined(KOKKOS_ENABLE_CUDA) \&\& defined(MILLFIRE_PATCHED_ENABLE_CUDA_HALF)/' "$half"
  grep -q MILLFIRE_PATCHED "$half"
fi
if ! grep -q MILLFIRE_PATCHED "$space"; then
  python3 - "$space" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
old = """    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),
                                        space.cuda_stream()));"""
new = """#if CUDART_VERSION >= 13000  // MILLFIRE_PATCHED: CUDA 13 API
    cudaMemLocation location{};
    location.type = cudaMemLocationTypeDevice;
    location.id   = space.cuda_device();
    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, location, 0u,
                                        space.cuda_stream()));
#else
    CUDA_SAFE_CALL(cudaMemPrefetchAsync(ptr, bytes, space.cuda_device(),
                                        space.cuda_stream()));
#endif"""
assert old in s, "cudaMemPrefetchAsync call not found"
open(p, "w").write(s.replace(old, new))
PY
fi
sed -i 's/^default_arch="sm_35"/default_arch="sm_80"/' "$wrap"
if ! grep -q MILLFIRE_PATCHED "$wrap"; then
  python3 - "$wrap" <<'PY'
import sys
p = sys.argv[1]
s = open(p).read()
old = """  -arch=*|-gencode=*)
    if [ "$arch_set" -eq 0 ]; then"""
new = """  -gencode=*)  # MILLFIRE_PATCHED: several code generations, beside one -arch
    cuda_args="$cuda_args $1"
    ;;
  -arch=*)
    if [ "$arch_set" -eq 0 ]; then"""
assert old in s, "nvcc_wrapper's -arch case not found"
open(p, "w").write(s.replace(old, new))
PY
fi
