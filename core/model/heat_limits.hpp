#pragma once
// The bound the config checks the heat's explicit step against (docs/model.md section 12).
#include <cmath>

namespace millfire {

// At most this many contacts conduct into one grain: twelve equal neighbours, the vial's
// side and its base.
inline constexpr int conduction_contacts = 14;

// k_eff of two materials' conductivities in series, W/(m K) (kernels/heat_conduction.hpp).
inline double effective_conductivity(double k1, double k2) { return 2 * k1 * k2 / (k1 + k2); }

// The largest dt at which a grain of radius a keeps its temperature between its partners'
// (dt sum_j H_ij <= m c_p): its contacts at most conduction_contacts, each at an overlap of
// a whole radius at most (a_c <= a, H <= 2 k_eff a), so dt <= m c_p / (2 Z k_eff a).
inline double conduction_time_step_limit(double radius, double density, double heat_capacity, double conductivity) {
  const double heat_capacity_of_grain = 4.0 / 3.0 * M_PI * radius * radius * radius * density * heat_capacity;
  return heat_capacity_of_grain / (2.0 * conduction_contacts * conductivity * radius);
}

}  // namespace millfire
