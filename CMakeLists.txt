cmake_minimum_required(VERSION 3.16)
project(millfire VERSION 0.1.0 LANGUAGES CXX)

# C++17: Kokkos 3.4 with nvcc refuses C++20. The code also compiles as C++20.
set(CMAKE_CXX_STANDARD 17 CACHE STRING "C++ standard")
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MILLFIRE_ENABLE_TESTS "Build the GoogleTest suite" ON)
option(MILLFIRE_ENABLE_BENCHMARKS "Build the benchmarks" ON)
option(MILLFIRE_ENABLE_RENDER "Build the OSMesa renderer" ON)
set(MILLFIRE_CACHE "/opt/millfire" CACHE PATH "Where scripts/bootstrap.sh caches Kokkos")
set(MILLFIRE_KOKKOS_VARIANT "serial-openmp" CACHE STRING
    "Bootstrapped Kokkos to fall back to: serial-openmp or serial-openmp-cuda-sm80-sm90")

# A user's own Kokkos (Kokkos_ROOT / CMAKE_PREFIX_PATH) wins; the bootstrapped one is the fallback.
find_package(Kokkos QUIET CONFIG)
if(NOT Kokkos_FOUND)
  find_package(Kokkos REQUIRED CONFIG
    PATHS "${MILLFIRE_CACHE}/kokkos-3.4.01-${MILLFIRE_KOKKOS_VARIANT}" NO_DEFAULT_PATH)
endif()
message(STATUS "millfire: Kokkos ${Kokkos_VERSION} from ${Kokkos_DIR}, devices: ${Kokkos_DEVICES}")

# GPU machine code beyond the architecture Kokkos was configured for. Kokkos::Cuda::initialize
# aborts when its own kernels run code compiled for another major compute capability than
# the device's (the bootstrapped Kokkos carries sm_90 code for that); millfire's kernels need
# machine code for each GPU generation too, or the driver compiles their PTX at every first
# start. Default: sm_90 (H100, H200) assembled from the compute_80 PTX that Kokkos' AMPERE80
# gives, which costs an assembler pass, not a second compilation of every kernel.
set(MILLFIRE_CUDA_GENCODE "arch=compute_80,code=sm_90" CACHE STRING
    "extra nvcc -gencode values for a CUDA build, ;-separated (empty: only Kokkos' architecture)")
if(Kokkos_ENABLE_CUDA OR "CUDA" IN_LIST Kokkos_DEVICES)
  foreach(gencode IN LISTS MILLFIRE_CUDA_GENCODE)
    add_compile_options("-gencode=${gencode}")
  endforeach()
  message(STATUS "millfire: extra CUDA code: ${MILLFIRE_CUDA_GENCODE}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(PNG REQUIRED)
find_package(Threads REQUIRED)

set(MILLFIRE_WARNINGS -Wall -Wextra)  # nvcc_wrapper hands these to the host compiler
# sqrt without the errno branch (a compare and a rarely taken call per contact, 10 % of the
# force kernel in perf): the results are the same bits, only errno is never set.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  add_compile_options(-fno-math-errno)
endif()
# Host code for the CPU that builds it (docs/performance.md): on the project's AMD EPYC the
# peer benchmark ran 6 % faster with -march=native, all of it from fused multiply-adds
# (with -ffp-contract=off it gained nothing). Results then differ from a generic build's in
# the last bits (and so, over a chaotic run, in its details), never between the backends
# of one build. Empty: the compiler's default target; x86-64-v3: any AVX2/FMA CPU, for a
# binary run on other machines (scripts/build_cuda.sh builds the device bundle so).
set(MILLFIRE_HOST_ARCH "native" CACHE STRING "-march for host code (empty: the compiler's default)")
if(MILLFIRE_HOST_ARCH AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag("-march=${MILLFIRE_HOST_ARCH}" MILLFIRE_HOST_ARCH_WORKS_${MILLFIRE_HOST_ARCH})
  if(MILLFIRE_HOST_ARCH_WORKS_${MILLFIRE_HOST_ARCH})
    add_compile_options(-march=${MILLFIRE_HOST_ARCH})
    # GCC 12 flags Eigen's AVX-512 transposes (inlined into our geometry code) as "may be
    # used uninitialized" in its own intrinsics headers, 43 times a build with -march=native
    # on an AVX-512 CPU: a known false positive that drowned the log.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      list(APPEND MILLFIRE_WARNINGS -Wno-maybe-uninitialized)
    endif()
  else()
    message(WARNING "millfire: the compiler rejects -march=${MILLFIRE_HOST_ARCH}; building for its default target")
  endif()
endif()
message(STATUS "millfire: host code for -march=${MILLFIRE_HOST_ARCH}")

add_subdirectory(kernels)
# render/ reads plain host snapshots and knows nothing of Kokkos; core/ links it when present.
if(MILLFIRE_ENABLE_RENDER AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render/CMakeLists.txt)
  add_subdirectory(render)
endif()
add_subdirectory(core)

if(MILLFIRE_ENABLE_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(MILLFIRE_ENABLE_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
