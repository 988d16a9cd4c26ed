#pragma once
// The grains that escaped since the neighbour list was built, and the check that lets the
// list outlive them. A grain escapes when its displacement against the common drift c is
// beyond half the allowed separation change (kernels/displacement_bound.hpp): two grains
// that did not escape cannot have closed a missing pair, so when e_1 + e_2 fails the list
// is still exact if every pair within the interaction radius that has an escaped grain in
// it is listed. In the paper's case those are a few grains the ball throws across the empty
// vial, and they meet nobody for hundreds of steps; the classic test rebuilt the whole list
// every few steps for them.
//
// The kick-drift kernel marks each grain escaped or not (DisplacementWatch::add), one byte
// a grain written every step; the check (escaped_pairs_listed) then looks at the marked
// grains' current neighbourhoods through the grid of the build. (The marks replaced a list
// of escaped ids filled through a shared atomic counter: when a bed in flight spread out,
// hundreds of grains escaped a step and the two threads' atomics on one cache line took a
// quarter of the kick-drift kernel, which then ran no faster on two threads than on one.)
// A grain j within the interaction radius R of escaped grain i now sat at
// the build within R + |d_j - c| <= R + e_1 of r_i - c, so while R + e_1 is at most the
// cell size the 27 build-time cells around r_i - c hold every such j, escaped or not.
// The check's answer does not depend on the order it visits the grains in: the run stays
// the same on every backend. (Dynamic chunks: the escaped grains sit together in space,
// so in a few index ranges, and a static split left one thread with most of them.)
#include <Kokkos_Core.hpp>

#include "cell_grid.hpp"
#include "displacement_bound.hpp"
#include "grain_policy.hpp"

namespace millfire {

// What the kick-drift kernel needs to measure displacements and mark escapes.
template <class MemorySpace>
struct DisplacementWatch {
  Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace> reference;  // positions at the build
  Vec3 shift;                                                            // the common drift c
  double escape_sq = 0;                                                  // escape distance^2, m^2
  Kokkos::View<unsigned char*, MemorySpace> escaped;                     // 1 where grain k escaped

  // Grain k is at r: adds its displacement to `bound` and marks whether it escaped.
  KOKKOS_FORCEINLINE_FUNCTION void add(DisplacementBound& bound, int k, const Vec3& r) const {
    const Vec3 d{r.x - reference(k, 0), r.y - reference(k, 1), r.z - reference(k, 2)};
    escaped(k) = bound.add(d, shift, escape_sq);
  }
};

// True when every pair closer than `radius` at `position` that has a grain marked in
// `escaped` in it is in the list. `shift` is the drift the escapes were measured against;
// the caller makes sure that no grain moved farther from it than the grid's cell size
// less `radius`.
template <class ExecSpace, class MemorySpace, class Rows>
bool escaped_pairs_listed(const ExecSpace& exec, const CellSearch<MemorySpace>& cells, const Rows& list,
                          const Kokkos::View<double* [3], Kokkos::LayoutRight, MemorySpace>& position,
                          const Kokkos::View<unsigned char*, MemorySpace>& escaped, Vec3 shift, double radius) {
  const double radius_sq = radius * radius;
  int missing = 0;
  Kokkos::parallel_reduce(
      "millfire::neighbors::escaped_pairs", grain_policy(exec, static_cast<int>(escaped.extent(0))),
      KOKKOS_LAMBDA(int i, int& lost) MILLFIRE_INLINED_BODY {
        if (!escaped(i)) return;
        const Vec3 ri{position(i, 0), position(i, 1), position(i, 2)};
        const int listed = list.size(i);
        auto check = [&](int j) {
          if (j == i) return;
          const Vec3 d{ri.x - position(j, 0), ri.y - position(j, 1), ri.z - position(j, 2)};
          if (dot(d, d) >= radius_sq) return;
          for (int m = 0; m < listed; ++m)
            if (list(i, m) == j) return;
          ++lost;
        };
        int ix, iy, iz;
        cells.shape.cell_coordinates(ri - shift, ix, iy, iz);
        cells.for_each_near(ix, iy, iz, [&](int j, const Vec3&) { check(j); });
      },
      Kokkos::Sum<int>(missing));
  return missing == 0;
}

}  // namespace millfire
