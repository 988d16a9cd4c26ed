#pragma once
// The grains' diameters and masses (docs/model.md section 3): one diameter for all, or a
// diameter per grain drawn from the config's size distribution, seeded by run.seed, so
// that a seed gives the same powder on every backend. A grain's mass follows from the
// powder's density (given, or that of a grain of powder.mass_g and powder.diameter_mm).
#include <vector>

#include "model/parameters.hpp"

namespace millfire {

struct GrainSizeRange {
  double smallest = 0, largest = 0;  // diameters, m (the distribution's bounds)
};
GrainSizeRange grain_size_range(const PowderParams& powder);

// powder.count diameters, largest first (the order of placement), m.
std::vector<double> grain_diameters(const PowderParams& powder, unsigned long long seed);

double grain_density(const PowderParams& powder);                // kg/m^3
double grain_mass(const PowderParams& powder, double diameter);  // kg (powder.mass at powder.diameter)

}  // namespace millfire
