#pragma once
// Uniform cell grid over the vial's bounding box (fixed in the vial frame), built by a
// counting sort. Each cell's particles are kept in increasing index order, so that every
// loop over a cell visits particles in the same order on every backend and thread count:
// forces and ignitions summed through the grid are then independent of the backend.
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
  explicit CellGrid(GridShape shape)
      : shape_(shape),
        cell_start_("millfire::cells::cell_start", shape.cell_count() + 1),
        cell_fill_("millfire::cells::cell_fill", shape.cell_count()) {}

  template <class ExecSpace, class PositionView>
  void rebuild(const ExecSpace& exec, const PositionView& position);

  const GridShape& shape() const { return shape_; }
  index_view cell_start() const { return cell_start_; }        // size cells+1
  index_view cell_particles() const { return cell_particles_; }  // particle ids by cell

 private:
  GridShape shape_;
  index_view cell_start_, cell_fill_, cell_particles_, particle_cell_;
};

template <class MemorySpace>
template <class ExecSpace, class PositionView>
void CellGrid<MemorySpace>::rebuild(const ExecSpace& exec, const PositionView& position) {
  const int n = static_cast<int>(position.extent(0));
  if (static_cast<int>(cell_particles_.extent(0)) != n) {
    cell_particles_ = index_view("millfire::cells::cell_particles", n);
    particle_cell_ = index_view("millfire::cells::particle_cell", n);
  }
  const GridShape g = shape_;
  const int cells = g.cell_count();
  auto start = cell_start_;
  auto fill = cell_fill_;
  auto members = cell_particles_;
  auto particle_cell = particle_cell_;

  Kokkos::deep_copy(exec, fill, 0);
  Kokkos::parallel_for(
      "millfire::cells::count", Kokkos::RangePolicy<ExecSpace>(exec, 0, n), KOKKOS_LAMBDA(int i) {
        int ix, iy, iz;
        g.cell_coordinates({position(i, 0), position(i, 1), position(i, 2)}, ix, iy, iz);
        const int c = g.flat(ix, iy, iz);
        particle_cell(i) = c;
        Kokkos::atomic_increment(&fill(c));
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
        const int c = particle_cell(i);
        members(start(c) + Kokkos::atomic_fetch_add(&fill(c), 1)) = i;
      });
  // Atomic fill order depends on the threads; restore index order inside each cell.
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
