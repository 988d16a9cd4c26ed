#pragma once
// Uniform cell grid over the vial's bounding box (fixed in the vial frame). The powder is
// dilute (the paper's case fills < 1 % of the vial), so most cells are empty: cell c goes
// to bucket c mod B, with B a power of two between N and 2N, and the grid is built by a
// counting sort over buckets, which costs O(N) whatever the size of the vial. A bucket may
// hold several cells; a search keeps only the slots whose cell is one it visits, so
// nothing is seen twice (the sort: kernels/counting_sort.hpp). Neighbouring cells along x are neighbouring buckets, so
// a search reads each of its nine rows of three cells as one contiguous run of slots, and each slot carries its
// particle's cell and position (no gather through the particle index). Slot positions are single precision (12 bytes a
// grain less): rounded to ~3e-8 m inside a 1 m vial, a pair's distance moves by < 1e-7 m, inside the 2 um the rebuild
// test keeps. Each bucket keeps its particles in increasing index order, so that every loop visits particles in the
// same order on every backend and thread count: forces and ignitions summed through the grid are then independent of
// the backend.
#include <Kokkos_Core.hpp>

#include "counting_sort.hpp"
#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "vec3.hpp"
#include "view_bytes.hpp"

namespace millfire {

struct GridShape {
  Vec3 lower;            // corner of cell (0,0,0), m
  double cell_size = 0;  // m
  int nx = 1, ny = 1, nz = 1;

  KOKKOS_INLINE_FUNCTION int clamp_index(double coordinate, double origin, int n) const {
    int i = static_cast<int>(kmath::floor((coordinate - origin) / cell_size));
    return i < 0 ? 0 : (i >= n ? n - 1 : i);
  }
  KOKKOS_INLINE_FUNCTION void cell_coordinates(Vec3 r, int& ix, int& iy, int& iz) const {
    ix = clamp_index(r.x, lower.x, nx);
    iy = clamp_index(r.y, lower.y, ny);
    iz = clamp_index(r.z, lower.z, nz);
  }
  KOKKOS_INLINE_FUNCTION int flat(int ix, int iy, int iz) const { return (iz * ny + iy) * nx + ix; }
  KOKKOS_INLINE_FUNCTION int cell_count() const { return nx * ny * nz; }
};

// Grid covering the box [-half_extent, +half_extent] plus one cell of margin on each side.
// Particles outside the box are clamped into the boundary cells, which keeps every pair
// within cell_size in the same or adjacent cells.
GridShape make_grid_shape(Vec3 half_extent, double min_cell_size);

// What a kernel needs to search the grid: copied into the kernel by value.
template <class MemorySpace>
struct CellSearch {
  using index_view = Kokkos::View<int*, MemorySpace>;
  using position_view = Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace>;
  GridShape shape;
  unsigned mask = 0;         // buckets - 1
  index_view bucket_start;   // first slot of each bucket; size buckets + 1
  index_view slot_particle;  // particle id in each slot
  index_view slot_cell;      // flat cell of the slot's particle
  position_view slot_position;

  // Calls run(begin, end, first_cell, last_cell) for each of the nine rows of three cells
  // (along x) around cell (ix, iy, iz): the slots begin .. end - 1 hold the row's particles
  // and those of the other cells folded onto its buckets, whose slot_cell lies outside
  // first_cell .. last_cell. In an order that depends only on the positions.
  template <class Run>
  KOKKOS_FORCEINLINE_FUNCTION void for_each_run(int ix, int iy, int iz, Run&& run) const {
    const int x0 = kmath::max(ix - 1, 0), x1 = kmath::min(ix + 1, shape.nx - 1);
    for (int cz = kmath::max(iz - 1, 0); cz <= kmath::min(iz + 1, shape.nz - 1); ++cz)
      for (int cy = kmath::max(iy - 1, 0); cy <= kmath::min(iy + 1, shape.ny - 1); ++cy) {
        const int first = shape.flat(x0, cy, cz), last = shape.flat(x1, cy, cz);
        const unsigned b0 = static_cast<unsigned>(first) & mask, b1 = static_cast<unsigned>(last) & mask;
        if (b0 <= b1) {
          run(bucket_start(b0), bucket_start(b1 + 1), first, last);
        } else {  // the row wraps around the last bucket
          run(bucket_start(b0), bucket_start(mask + 1), first, last);
          run(bucket_start(0), bucket_start(b1 + 1), first, last);
        }
      }
  }

  // Calls visit(j, r_j) for every particle j in the 27 cells around cell (ix, iy, iz), in
  // an order that depends only on the positions.
  template <class Visit>
  KOKKOS_INLINE_FUNCTION void for_each_near(int ix, int iy, int iz, Visit&& visit) const {
    for_each_run(ix, iy, iz, [&](int begin, int end, int first_cell, int last_cell) {
      for (int a = begin; a < end; ++a) {
        const int c = slot_cell(a);
        if (c >= first_cell && c <= last_cell)
          visit(slot_particle(a), Vec3{slot_position(a, 0), slot_position(a, 1), slot_position(a, 2)});
      }
    });
  }
};

template <class MemorySpace>
class CellGrid {
 public:
  using index_view = Kokkos::View<int*, MemorySpace>;
  using position_view = Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace>;

  CellGrid() = default;
  explicit CellGrid(GridShape shape) : shape_(shape) {}

  template <class ExecSpace, class PositionView>
  void rebuild(const ExecSpace& exec, const PositionView& position);

  const GridShape& shape() const { return shape_; }
  CellSearch<MemorySpace> search() const {
    return {shape_, bucket_mask_, bucket_start_, slot_particle_, slot_cell_, slot_position_};
  }
  index_view bucket_start() const { return bucket_start_; }    // size buckets+1
  index_view slot_particle() const { return slot_particle_; }  // particle ids by bucket
  index_view slot_cell() const { return slot_cell_; }          // flat cell of each slot
  position_view slot_position() const { return slot_position_; }
  unsigned bucket_mask() const { return bucket_mask_; }
  std::size_t device_bytes() const { return view_bytes(bucket_start_, slot_particle_, slot_cell_, slot_position_); }

  KOKKOS_INLINE_FUNCTION static unsigned bucket_of(int cell, unsigned mask) {
    return static_cast<unsigned>(cell) & mask;
  }

 private:
  GridShape shape_;
  unsigned bucket_mask_ = 0;
  index_view bucket_start_, slot_particle_, slot_cell_;
  position_view slot_position_;
};

template <class MemorySpace>
template <class ExecSpace, class PositionView>
void CellGrid<MemorySpace>::rebuild(const ExecSpace& exec, const PositionView& position) {
  const int n = static_cast<int>(position.extent(0));
  if (static_cast<int>(slot_particle_.extent(0)) != n || bucket_start_.extent(0) == 0) {
    unsigned buckets = 64;
    while (buckets < static_cast<unsigned>(n)) buckets *= 2;
    bucket_mask_ = buckets - 1;
    bucket_start_ = index_view("millfire::cells::bucket_start", buckets + 1);
    slot_particle_ = index_view("millfire::cells::slot_particle", n);
    slot_cell_ = index_view("millfire::cells::slot_cell", n);
    slot_position_ = position_view("millfire::cells::slot_position", n);
  }
  const GridShape g = shape_;
  const unsigned mask = bucket_mask_;
  auto members = slot_particle_;
  auto slot_cell = slot_cell_;
  auto slot_position = slot_position_;

  sort_into_bins(
      exec, "millfire::cells", n,
      KOKKOS_LAMBDA(int i) {
        int ix, iy, iz;
        g.cell_coordinates({position(i, 0), position(i, 1), position(i, 2)}, ix, iy, iz);
        return static_cast<int>(bucket_of(g.flat(ix, iy, iz), mask));
      },
      bucket_start_, slot_particle_);
  // Every slot gets its particle's cell and position.
  Kokkos::parallel_for(
      "millfire::cells::slots", light_policy(exec, n), KOKKOS_LAMBDA(int a) {
        const int i = members(a);
        const Vec3 r{position(i, 0), position(i, 1), position(i, 2)};
        int ix, iy, iz;
        g.cell_coordinates(r, ix, iy, iz);
        slot_cell(a) = g.flat(ix, iy, iz);
        slot_position(a, 0) = static_cast<float>(r.x);
        slot_position(a, 1) = static_cast<float>(r.y);
        slot_position(a, 2) = static_cast<float>(r.z);
      });
}

}  // namespace millfire
