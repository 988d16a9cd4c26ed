#pragma once
// The range policies of the step's kernels.
//
// Every policy carries Kokkos' HintLightWeight: on CUDA, Kokkos passes a kernel's functor
// (its captured Views and parameters) through constant memory when it exceeds 512 bytes,
// which makes the host wait for the previous such launch before it can write the next; a
// light-weight launch passes the functor as a kernel argument (up to 4 KB) instead, and the
// step's launches queue without a wait. The host backends ignore the hint.
//
// grain_policy, for the per-grain kernels, also schedules dynamically in chunks. The two
// vCPUs of a virtual machine need not run at the same speed: on the project's 2-core
// machine, perf showed the master thread taking 1.6x as long as the other for the same
// half of a uniform kick loop, so with a static split the faster thread spent a fifth of
// the run waiting. Which thread runs a grain changes no result: each grain writes only its
// own data, and the reductions run over these policies (maxima, counts) are exact in any
// order. (CUDA ignores the schedule.)
#include <Kokkos_Core.hpp>
#include <cstdint>

// MILLFIRE_INLINED_BODY, after a kernel lambda's parameters, asks GCC and Clang to inline
// the lambda's body into the host backend's loop over the grains. Empty where nvcc
// compiles the lambda.
#if defined(__GNUC__) && !defined(__CUDACC__)
#define MILLFIRE_INLINED_BODY __attribute__((always_inline))
#else
#define MILLFIRE_INLINED_BODY
#endif

namespace millfire {

template <class ExecSpace>
auto light_policy(const ExecSpace& exec, std::int64_t n) {
  return Kokkos::Experimental::require(Kokkos::RangePolicy<ExecSpace>(exec, 0, n),
                                       Kokkos::Experimental::WorkItemProperty::HintLightWeight);
}

template <class ExecSpace>
auto grain_policy(const ExecSpace& exec, int n) {
  Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>> policy(exec, 0, n);
  // About 16 chunks per thread, at least 64 grains each.
  const int chunk = n / (16 * exec.concurrency());
  policy.set_chunk_size(chunk > 64 ? chunk : 64);
  return Kokkos::Experimental::require(policy, Kokkos::Experimental::WorkItemProperty::HintLightWeight);
}

}  // namespace millfire
