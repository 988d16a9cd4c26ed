#include "cell_grid.hpp"

namespace millfire {

GridShape make_grid_shape(Vec3 half_extent, double min_cell_size) {
  GridShape g;
  g.cell_size = min_cell_size;
  auto cells_along = [&](double half) { return static_cast<int>(kmath::ceil(2 * half / min_cell_size)) + 2; };
  g.nx = cells_along(half_extent.x);
  g.ny = cells_along(half_extent.y);
  g.nz = cells_along(half_extent.z);
  g.lower = {-0.5 * g.nx * min_cell_size, -0.5 * g.ny * min_cell_size, -0.5 * g.nz * min_cell_size};
  return g;
}

}  // namespace millfire
