#pragma once
// The range policy of the step's per-grain kernels: dynamic scheduling in chunks. The two
// vCPUs of a virtual machine need not run at the same speed: on the project's 2-core
// machine, perf showed the master thread taking 1.6x as long as the other for the same
// half of a uniform kick loop, so with a static split the faster thread spent a fifth of
// the run waiting. Which thread runs a grain changes no result: each grain writes only its
// own data, and the reductions run over these policies (maxima, counts) are exact in any
// order. (CUDA ignores the schedule.)
#include <Kokkos_Core.hpp>

namespace millfire {

template <class ExecSpace>
Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>> grain_policy(const ExecSpace& exec, int n) {
  Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>> policy(exec, 0, n);
  // About 16 chunks per thread, at least 64 grains each.
  const int chunk = n / (16 * exec.concurrency());
  return policy.set_chunk_size(chunk > 64 ? chunk : 64);
}

}  // namespace millfire
