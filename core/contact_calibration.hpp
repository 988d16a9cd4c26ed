#pragma once
// From the config's per-pair-type parameters to the kernels' PairLaw (model.md section 4):
//   beta = -ln e / sqrt(pi^2 + ln^2 e),  w0 = pi / (t_c sqrt(1 - beta^2)),
//   k_n = m* w0^2,  g_n = 2 beta m* w0      (m* = reduced mass; a wall has infinite mass)
// and back, for the unclamped oscillator.
#include <string>
#include <vector>

#include "../kernels/contact_law.hpp"
#include "parameters.hpp"

namespace millfire {

PairLaw pair_law_from(const PairParams& p);
ContactLaws contact_laws_from(const ContactParams& p);

double restitution_of(double k_n, double g_n, double reduced_mass);       // e
double contact_duration_of(double k_n, double g_n, double reduced_mass);  // t_c (inf if overdamped)

struct DurationCheck {
  std::string pair_name;
  double contact_duration = 0;  // shortest t_c of this pair type among the bodies of the config, s
  double stiffness = 0, damping = 0, reduced_mass = 0;  // of that shortest pair
};
// One entry per pair type that occurs in the config.
std::vector<DurationCheck> contact_duration_checks(const RunConfig& config);

}  // namespace millfire
