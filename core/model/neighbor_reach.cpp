#include "model/neighbor_reach.hpp"

#include <algorithm>
#include <cmath>

#include "model/grain_sizes.hpp"

namespace millfire {

double interaction_radius_of(const RunConfig& c) {
  double r = grain_size_range(c.powder).largest;  // 2 a_max: the largest pair of grains touches within it
  if (c.reaction.enabled) r = std::max(r, c.reaction.ignition_distance);
  return r;
}

double neighbor_grid_cells(const RunConfig& c) {
  const double cell = interaction_radius_of(c) + c.neighbors.skin;
  // As kernels/cell_grid.cpp lays it out: the box of the vial plus a cell on each side.
  auto along = [&](double extent) { return std::ceil(extent / cell) + 2; };
  return along(c.vial.length) * along(c.vial.diameter) * along(c.vial.diameter);
}

double neighbor_list_entries(const RunConfig& c) {
  const double reach = interaction_radius_of(c) + c.neighbors.skin;
  const double vial = M_PI * 0.25 * c.vial.diameter * c.vial.diameter * c.vial.length;
  const double n = c.powder.count;
  const double per_grain = std::min(std::max(n - 1, 0.0), n * (4.0 / 3.0) * M_PI * std::pow(reach, 3) / vial);
  return n * per_grain;
}

}  // namespace millfire
