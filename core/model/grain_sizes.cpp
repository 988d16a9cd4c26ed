#include "model/grain_sizes.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

namespace millfire {

GrainSizeRange grain_size_range(const PowderParams& p) {
  switch (p.distribution) {
    case SizeDistribution::monodisperse:
      return {p.diameter, p.diameter};
    case SizeDistribution::normal:
      return {p.min_diameter > 0 ? p.min_diameter : p.diameter - 3 * p.diameter_sd,
              p.max_diameter > 0 ? p.max_diameter : p.diameter + 3 * p.diameter_sd};
    case SizeDistribution::lognormal:
      return {p.min_diameter > 0 ? p.min_diameter : p.diameter / std::pow(p.geometric_sd, 3),
              p.max_diameter > 0 ? p.max_diameter : p.diameter * std::pow(p.geometric_sd, 3)};
    case SizeDistribution::table: {
      GrainSizeRange r{p.table_diameters.front(), p.table_diameters.front()};
      for (double d : p.table_diameters) r = {std::min(r.smallest, d), std::max(r.largest, d)};
      return r;
    }
  }
  return {p.diameter, p.diameter};
}

std::vector<double> grain_diameters(const PowderParams& p, unsigned long long seed) {
  const int n = std::max(p.count, 0);
  if (p.distribution == SizeDistribution::monodisperse) return std::vector<double>(n, p.diameter);
  // A stream of its own, so that the sizes do not shift the placement's random numbers.
  std::mt19937_64 rng(seed ^ 0x5eedd1a3e7e55ull);
  const GrainSizeRange range = grain_size_range(p);
  std::function<double()> draw;
  if (p.distribution == SizeDistribution::normal) {
    draw = [&, g = std::normal_distribution<double>(p.diameter, p.diameter_sd)]() mutable { return g(rng); };
  } else if (p.distribution == SizeDistribution::lognormal) {
    draw = [&, g = std::lognormal_distribution<double>(std::log(p.diameter), std::log(p.geometric_sd))]() mutable {
      return g(rng);
    };
  } else {
    draw = [&, g = std::discrete_distribution<size_t>(p.table_number_fractions.begin(),
                                                      p.table_number_fractions.end())]() mutable {
      return p.table_diameters[g(rng)];
    };
  }
  std::vector<double> d(n);
  for (double& x : d) {
    do x = draw();  // truncated: drawn again outside [smallest, largest]
    while (x < range.smallest || x > range.largest);
  }
  std::sort(d.begin(), d.end(), std::greater<double>());
  return d;
}

double grain_density(const PowderParams& p) {
  return p.density > 0 ? p.density : p.mass / (M_PI / 6 * p.diameter * p.diameter * p.diameter);
}

double grain_mass(const PowderParams& p, double diameter) {
  if (p.density == 0 && diameter == p.diameter) return p.mass;  // exactly the configured grain
  return grain_density(p) * M_PI / 6 * diameter * diameter * diameter;
}

}  // namespace millfire
