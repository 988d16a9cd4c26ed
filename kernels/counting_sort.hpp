#pragma once
// Stable counting sort of items 0..n-1 into bins, for the cell grid (bins: buckets of cells)
// and the space-filling order (bins: blocks of the Morton curve). One view holds each
// bin's count, then (an inclusive scan) its end, and each item is placed by taking one
// from its bin's end, which leaves every bin's start. The atomic placement order depends
// on the threads, so each bin is then put back in increasing item order: the result
// depends only on bin_of, the same on every backend and thread count.
#include <Kokkos_Core.hpp>
#include <string>

#include "grain_policy.hpp"

namespace millfire {

// bin_start (size bins + 1): bin b holds members(bin_start(b)) to members(bin_start(b + 1) - 1).
// bin_of(i) must be in [0, bins) and callable in a kernel. Kernels are labelled label::count,
// label::ends, label::fill, label::order (label::one_pass for a small sort on the host).
// On a host backend a sort of up to this many items runs as one work item (one thread):
// the peer system's 6000 grains took 267 us a build on 2 threads in the four parallel
// kernels (their atomics on the folded buckets' counters, which both threads' grains hit
// all over) and 146 us on Serial, where one pass over the items and the bins does it in a
// fraction (docs/performance.md). The result is the parallel sort's to the last element.
inline constexpr int host_sort_in_one_pass_up_to = 1 << 16;

// (one_pass_up_to: the tests compare the two ways.)
template <class ExecSpace, class BinOf, class MemorySpace>
void sort_into_bins(const ExecSpace& exec, const std::string& label, int n, const BinOf& bin_of,
                    const Kokkos::View<int*, MemorySpace>& bin_start, const Kokkos::View<int*, MemorySpace>& members,
                    int one_pass_up_to = host_sort_in_one_pass_up_to) {
  const int bins = static_cast<int>(bin_start.extent(0)) - 1;
  if constexpr (Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible) {
    if (n <= one_pass_up_to) {
      // Count, turn the counts into ends, then place the items from the last to the first,
      // each taking one from its bin's end: bins in increasing item order, starts left.
      Kokkos::parallel_for(
          label + "::one_pass", light_policy(exec, 1), KOKKOS_LAMBDA(int) {
            for (int b = 0; b <= bins; ++b) bin_start(b) = 0;
            for (int i = 0; i < n; ++i) ++bin_start(bin_of(i));
            int running = 0;
            for (int b = 0; b <= bins; ++b) {
              running += b < bins ? bin_start(b) : 0;
              bin_start(b) = running;
            }
            for (int i = n - 1; i >= 0; --i) members(--bin_start(bin_of(i))) = i;
          });
      return;
    }
  }
  Kokkos::deep_copy(exec, bin_start, 0);
  Kokkos::parallel_for(
      label + "::count", light_policy(exec, n), KOKKOS_LAMBDA(int i) { Kokkos::atomic_add(&bin_start(bin_of(i)), 1); });
  Kokkos::parallel_scan(
      label + "::ends", light_policy(exec, bins + 1), KOKKOS_LAMBDA(int b, int& running, bool final_pass) {
        running += b < bins ? bin_start(b) : 0;
        if (final_pass) bin_start(b) = running;
      });
  Kokkos::parallel_for(
      label + "::fill", light_policy(exec, n),
      KOKKOS_LAMBDA(int i) { members(Kokkos::atomic_fetch_sub(&bin_start(bin_of(i)), 1) - 1) = i; });
  Kokkos::parallel_for(
      label + "::order", light_policy(exec, bins), KOKKOS_LAMBDA(int b) {
        const int begin = bin_start(b), end = bin_start(b + 1);
        for (int a = begin + 1; a < end; ++a) {
          const int id = members(a);
          int k = a - 1;
          while (k >= begin && members(k) > id) {
            members(k + 1) = members(k);
            --k;
          }
          members(k + 1) = id;
        }
      });
}

}  // namespace millfire
