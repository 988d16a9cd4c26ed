#pragma once
// The neighbour search of one grain at a list build: every grain within sqrt(radius_sq) of
// r_i (i's own slot position) in the 27 cells around it, written in the grid's order
// (kernels/cell_grid.hpp) from entries(first) on, into at most `capacity` places; returns
// how many it found. Without a branch on the distance: about one candidate in six is a
// neighbour, and a mispredicted branch per hit cost more than the search. A candidate is
// written at the next free place whether near or not, so a row needs one place beyond its
// neighbours (the scratch for the last candidate): found + 1 > capacity means the row must
// be searched again with more room. Places from `found` on hold nothing anybody reads.
//
// Two forms with one answer (tests/neighbor_list_test.cpp, NeighborRowFill): one candidate
// at a time on a GPU; on the host, the slots of each run of cells (CellSearch::for_each_run)
// in blocks, first whether each is a neighbour (a loop without a branch that the compiler
// vectorises), then the block written. The distance is the same arithmetic in both.
#include <Kokkos_Core.hpp>

#include "cell_grid.hpp"
#include "vec3.hpp"

namespace millfire {

namespace detail {
template <class MemorySpace>
KOKKOS_INLINE_FUNCTION int fill_row_one_by_one(const CellSearch<MemorySpace>& cells, int i, const Vec3& ri,
                                               double radius_sq, int* row, int capacity) {
  int ix, iy, iz;
  cells.shape.cell_coordinates(ri, ix, iy, iz);
  int found = 0;
  cells.for_each_near(ix, iy, iz, [&](int j, const Vec3& rj) {
    const Vec3 d = ri - rj;
    row[found < capacity ? found : capacity - 1] = j;
    found += (dot(d, d) < radius_sq) & (j != i);
  });
  return found;
}

template <class MemorySpace>
KOKKOS_INLINE_FUNCTION int fill_row_in_blocks(const CellSearch<MemorySpace>& cells, int i, const Vec3& ri,
                                              double radius_sq, int* row, int capacity) {
  constexpr int block = 16;
  int ix, iy, iz;
  cells.shape.cell_coordinates(ri, ix, iy, iz);
  int found = 0;
  const int* const particle = cells.slot_particle.data();
  const int* const cell = cells.slot_cell.data();
  const float* const position = cells.slot_position.data();
  cells.for_each_run(ix, iy, iz, [&](int begin, int end, int first_cell, int last_cell) {
    const unsigned span = static_cast<unsigned>(last_cell - first_cell);
    for (int a0 = begin; a0 < end; a0 += block) {
      const int m = end - a0 < block ? end - a0 : block;
      unsigned char near[block];
      for (int t = 0; t < m; ++t) {
        const int a = a0 + t;
        const Vec3 d{ri.x - position[3 * a], ri.y - position[3 * a + 1], ri.z - position[3 * a + 2]};
        near[t] = (dot(d, d) < radius_sq) & (static_cast<unsigned>(cell[a] - first_cell) <= span) & (particle[a] != i);
      }
      for (int t = 0; t < m; ++t) {
        row[found < capacity ? found : capacity - 1] = particle[a0 + t];
        found += near[t];
      }
    }
  });
  return found;
}

}  // namespace detail

template <class MemorySpace>
KOKKOS_INLINE_FUNCTION int fill_row(const CellSearch<MemorySpace>& cells, int i, const Vec3& ri, double radius_sq,
                                    const Kokkos::View<int*, MemorySpace>& entries, int first, int capacity) {
  int* const row = entries.data() + first;
#ifdef __CUDA_ARCH__
  return detail::fill_row_one_by_one(cells, i, ri, radius_sq, row, capacity);
#else
  return detail::fill_row_in_blocks(cells, i, ri, radius_sq, row, capacity);
#endif
}

}  // namespace millfire
