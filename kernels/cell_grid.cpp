#include "cell_grid.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace millfire {

GridShape make_grid_shape(Vec3 half_extent, double min_cell_size) {
  // Cells are numbered with an int (GridShape::flat); the config's validator refuses a reach
  // that would need more, so this guards only a caller that skips it.
  auto cells_along = [&](double half) { return std::ceil(2 * half / min_cell_size) + 2; };
  const double nx = cells_along(half_extent.x), ny = cells_along(half_extent.y), nz = cells_along(half_extent.z);
  if (!(nx * ny * nz < 2147483647.0))
    throw std::length_error("the neighbour grid would have " + std::to_string(nx * ny * nz) +
                            " cells, more than an int numbers: raise the cell size");
  GridShape g;
  g.cell_size = min_cell_size;
  g.nx = static_cast<int>(nx);
  g.ny = static_cast<int>(ny);
  g.nz = static_cast<int>(nz);
  g.lower = {-0.5 * g.nx * min_cell_size, -0.5 * g.ny * min_cell_size, -0.5 * g.nz * min_cell_size};
  return g;
}

}  // namespace millfire
