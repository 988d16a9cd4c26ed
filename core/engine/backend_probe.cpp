#include "engine/backend_probe.hpp"

#include <fmt/format.h>

#include <Kokkos_Core.hpp>

#include "engine/simulation.hpp"

namespace millfire {
namespace {

// The sum of 0..n-1 on the backend; exact in double for this n.
template <class ExecSpace>
double index_sum(const ExecSpace& exec, int n) {
  double sum = 0;
  Kokkos::parallel_reduce(
      "millfire::probe::index_sum", Kokkos::RangePolicy<ExecSpace>(exec, 0, n),
      KOKKOS_LAMBDA(int i, double& s) { s += i; }, sum);
  return sum;
}

template <class ExecSpace>
BackendProbe probe(const std::string& name, const std::string& device) {
  ExecSpace exec;
  BackendProbe p;
  p.backend = name;
  p.device = device;
  constexpr int n = 100000;
  p.passed = index_sum(exec, n) == 0.5 * n * (n - 1.0);
  constexpr int launches = 200;
  Kokkos::Timer timer;
  for (int k = 0; k < launches; ++k) index_sum(exec, 1000);
  p.launch_us = timer.seconds() / launches * 1e6;
  return p;
}

#ifdef KOKKOS_ENABLE_CUDA
std::string cuda_device_text() {
  cudaDeviceProp prop{};
  const int id = Kokkos::Cuda().cuda_device();
  if (cudaGetDeviceProperties(&prop, id) != cudaSuccess) return fmt::format("device {}", id);
  return fmt::format("device {}: {}, compute capability {}.{}, {} SMs, {:.1f} GiB", id, prop.name, prop.major,
                     prop.minor, prop.multiProcessorCount, prop.totalGlobalMem / 1073741824.0);
}
#endif

}  // namespace

std::vector<BackendProbe> probe_backends() {
  std::vector<BackendProbe> probes;
  for (const auto& name : available_backends()) {
#ifdef KOKKOS_ENABLE_CUDA
    if (name == "cuda") probes.push_back(probe<Kokkos::Cuda>(name, cuda_device_text()));
#endif
#ifdef KOKKOS_ENABLE_OPENMP
    if (name == "openmp")
      probes.push_back(probe<Kokkos::OpenMP>(name, fmt::format("{} threads", Kokkos::OpenMP().concurrency())));
#endif
#ifdef KOKKOS_ENABLE_SERIAL
    if (name == "serial") probes.push_back(probe<Kokkos::Serial>(name, "1 thread"));
#endif
  }
  return probes;
}

}  // namespace millfire
