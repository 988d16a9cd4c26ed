#pragma once
// The contact time scales of a config (docs/model.md section 4), without Kokkos: the config
// checker is host code (and is compiled by the host compiler in a CUDA build).
#include <string>
#include <vector>

#include "model/parameters.hpp"

namespace millfire {

double restitution_of(double k_n, double g_n, double reduced_mass);       // e
double contact_duration_of(double k_n, double g_n, double reduced_mass);  // t_c (inf if overdamped)
// k_n and g_n of one pair type for a pair of reduced mass m*.
void pair_constants(const PairParams& p, double reduced_mass, double& k_n, double& g_n);

struct DurationCheck {
  std::string pair_name;
  double contact_duration = 0;  // shortest t_c of this pair type among the bodies of the config, s
  double stiffness = 0, damping = 0, reduced_mass = 0;  // of that shortest pair
};
// One entry per pair type that occurs in the config.
std::vector<DurationCheck> contact_duration_checks(const RunConfig& config);

}  // namespace millfire
