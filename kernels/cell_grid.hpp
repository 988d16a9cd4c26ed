#pragma once
// Uniform cell grid over the vial's bounding box (fixed in the vial frame). The powder is
// dilute (the paper's case fills < 1 % of the vial), so most cells are empty: cells are
// hashed into N to 2N buckets and the grid is built by a counting sort over buckets, which
// costs O(N) whatever the size of the vial. A bucket may hold several cells; a search
// keeps only the particles whose own cell is the one it visits, so nothing is seen twice.
// Each bucket keeps its particles in increasing index order, so that every loop visits
// particles in the same order on every backend and thread count: forces and ignitions
// summed through the grid are then independent of the backend.
#include <Kokkos_Core.hpp>

#include "kernel_math.hpp"
#include "vec3.hpp"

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

template <class MemorySpace>
class CellGrid {
 public:
  using index_view = Kokkos::View<int*, MemorySpace>;

  CellGrid() = default;
  explicit CellGrid(GridShape shape) : shape_(shape) {}

  template <class ExecSpace, class PositionView>
  void rebuild(const ExecSpace& exec, const PositionView& position);

  const GridShape& shape() const { return shape_; }
  index_view bucket_start() const { return bucket_start_; }      // size buckets+1
  index_view bucket_particles() const { return bucket_particles_; }  // particle ids by bucket
  index_view particle_cell() const { return particle_cell_; }    // flat cell of each particle
  unsigned bucket_mask() const { return bucket_mask_; }

  KOKKOS_INLINE_FUNCTION static unsigned bucket_of(int cell, unsigned mask) {
    return (static_cast<unsigned>(cell) * 2654435761u) & mask;  // Knuth's multiplicative hash
  }

 private:
  GridShape shape_;
  unsigned bucket_mask_ = 0;
  index_view bucket_start_, bucket_fill_, bucket_particles_, particle_cell_;
};

// Calls visit(j) for every particle j in the 27 cells around cell (ix, iy, iz), in an
// order that depends only on the positions.
template <class Grid, class Visit>
KOKKOS_INLINE_FUNCTION void for_each_in_neighbor_cells(const GridShape& g, const Grid& start, const Grid& members,
                                                       const Grid& particle_cell, unsigned mask, int ix, int iy,
                                                       int iz, Visit&& visit) {
  for (int cz = kmath::max(iz - 1, 0); cz <= kmath::min(iz + 1, g.nz - 1); ++cz)
    for (int cy = kmath::max(iy - 1, 0); cy <= kmath::min(iy + 1, g.ny - 1); ++cy)
      for (int cx = kmath::max(ix - 1, 0); cx <= kmath::min(ix + 1, g.nx - 1); ++cx) {
        const int c = g.flat(cx, cy, cz);
        const unsigned b = (static_cast<unsigned>(c) * 2654435761u) & mask;
        for (int a = start(b); a < start(b + 1); ++a) {
          const int j = members(a);
          if (particle_cell(j) == c) visit(j);
        }
      }
}

template <class MemorySpace>
template <class ExecSpace, class PositionView>
void CellGrid<MemorySpace>::rebuild(const ExecSpace& exec, const PositionView& position) {
  const int n = static_cast<int>(position.extent(0));
  if (static_cast<int>(bucket_particles_.extent(0)) != n || bucket_start_.extent(0) == 0) {
    unsigned buckets = 64;
    while (buckets < static_cast<unsigned>(n)) buckets *= 2;
    bucket_mask_ = buckets - 1;
    bucket_start_ = index_view("millfire::cells::bucket_start", buckets + 1);
    bucket_fill_ = index_view("millfire::cells::bucket_fill", buckets);
    bucket_particles_ = index_view("millfire::cells::bucket_particles", n);
    particle_cell_ = index_view("millfire::cells::particle_cell", n);
  }
  const GridShape g = shape_;
  const unsigned mask = bucket_mask_;
  const int cells = static_cast<int>(mask + 1);  // buckets
  auto start = bucket_start_;
  auto fill = bucket_fill_;
  auto members = bucket_particles_;
  auto particle_cell = particle_cell_;

  Kokkos::deep_copy(exec, fill, 0);
  Kokkos::parallel_for(
      "millfire::cells::count", Kokkos::RangePolicy<ExecSpace>(exec, 0, n), KOKKOS_LAMBDA(int i) {
        int ix, iy, iz;
        g.cell_coordinates({position(i, 0), position(i, 1), position(i, 2)}, ix, iy, iz);
        const int c = g.flat(ix, iy, iz);
        particle_cell(i) = c;
        Kokkos::atomic_increment(&fill(bucket_of(c, mask)));
      });
  Kokkos::parallel_scan(
      "millfire::cells::offsets", Kokkos::RangePolicy<ExecSpace>(exec, 0, cells + 1),
      KOKKOS_LAMBDA(int c, int& running, bool final_pass) {
        const int count = c < cells ? fill(c) : 0;
        if (final_pass) start(c) = running;
        running += count;
      });
  Kokkos::deep_copy(exec, fill, 0);
  Kokkos::parallel_for(
      "millfire::cells::fill", Kokkos::RangePolicy<ExecSpace>(exec, 0, n), KOKKOS_LAMBDA(int i) {
        const unsigned c = bucket_of(particle_cell(i), mask);
        members(start(c) + Kokkos::atomic_fetch_add(&fill(c), 1)) = i;
      });
  // Atomic fill order depends on the threads; restore index order inside each bucket.
  Kokkos::parallel_for(
      "millfire::cells::order", Kokkos::RangePolicy<ExecSpace>(exec, 0, cells), KOKKOS_LAMBDA(int c) {
        const int begin = start(c), end = start(c + 1);
        for (int a = begin + 1; a < end; ++a) {
          const int id = members(a);
          int b = a - 1;
          while (b >= begin && members(b) > id) {
            members(b + 1) = members(b);
            --b;
          }
          members(b + 1) = id;
        }
      });
}

}  // namespace millfire
