#include "engine/kokkos_session.hpp"

#include <Kokkos_Core.hpp>
#include <cstdlib>
#ifdef KOKKOS_ENABLE_CUDA
#include <cuda_runtime_api.h>
#endif

namespace millfire {

void set_openmp_defaults() {
  // Unless the user chose otherwise: threads that spin a few microseconds, then sleep, while
  // they wait. A step is a handful of short kernels: on a machine shared with other work,
  // threads spinning without end made the OpenMP backend 5-25x slower, while threads that go
  // to sleep at once pay a wake-up per launch (23 us against 4 us here, more than a
  // 6000-grain kernel takes). GOMP_SPINCOUNT bounds libgomp's spin and wins over the passive
  // policy (docs/performance.md). Threads are not bound: bound, they ran no faster here, and
  // two runs on one machine would each pin their threads to the same first cores. (Said
  // explicitly, which also spares Kokkos' start-up warning about an unset OMP_PROC_BIND.)
  setenv("OMP_PROC_BIND", "false", 0);
  setenv("OMP_WAIT_POLICY", "passive", 0);
  setenv("GOMP_SPINCOUNT", "10000", 0);
}

namespace {
// The GPU for `device`: its number modulo the GPUs present; -1 without a GPU backend or GPU.
int gpu_for(int device) {
#ifdef KOKKOS_ENABLE_CUDA
  int gpus = 0;
  if (device >= 0 && cudaGetDeviceCount(&gpus) == cudaSuccess && gpus > 0) return device % gpus;
#endif
  (void)device;
  return -1;
}
}  // namespace

KokkosSession::KokkosSession(int threads, int device) {
  set_openmp_defaults();
  const int gpu = gpu_for(device);
#if KOKKOS_VERSION >= 40000
  Kokkos::InitializationSettings settings;
  if (threads > 0) settings.set_num_threads(threads);
  if (gpu >= 0) settings.set_device_id(gpu);
  Kokkos::initialize(settings);
#else
  Kokkos::InitArguments arguments;
  if (threads > 0) arguments.num_threads = threads;
  if (gpu >= 0) arguments.device_id = gpu;
  Kokkos::initialize(arguments);
#endif
}

KokkosSession::~KokkosSession() { Kokkos::finalize(); }

}  // namespace millfire
