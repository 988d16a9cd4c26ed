#pragma once
// Overlap-free random sequential placement of balls and powder inside the vial
// (docs/model.md section 7), seeded: the same seed gives the same start on every backend.
#include <array>
#include <vector>

#include "model/parameters.hpp"

namespace millfire {

struct Placement {
  std::vector<std::array<double, 3>> ball_position, powder_position;  // vial frame, m
  std::vector<double> powder_radius;                                  // m (model/grain_sizes.hpp)
};

// Throws ConfigError when the bodies cannot be placed without overlap.
Placement place_bodies(const RunConfig& config);

}  // namespace millfire
