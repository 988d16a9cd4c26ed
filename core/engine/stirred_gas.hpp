#pragma once
// The stirred gas: a config's random placement with every grain given an isotropic random
// velocity of RMS `stir_speed` (seeded by run.seed) and grain 0 burning. The step
// benchmark times it at every N, and the backend comparisons run it: from rest, the first
// hundred steps of a large system would have no contact and no rebuild.
#include <memory>
#include <string>
#include <vector>

#include "engine/simulation.hpp"

namespace millfire {

std::unique_ptr<Simulation> make_stirred_gas(const RunConfig& config, const std::string& backend, double stir_speed);

// The grains' stirred velocities (xyz interleaved, in the grains' own order).
std::vector<double> stirred_velocities(const RunConfig& config, double stir_speed);

// Starts `sim` (new, at t = 0) from its placement with these velocities, grain 0 burning.
void start_stirred(Simulation& sim, const std::vector<double>& velocities);

}  // namespace millfire
