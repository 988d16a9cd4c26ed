#include "engine/stirred_gas.hpp"

#include <cmath>
#include <random>

namespace millfire {

std::vector<double> stirred_velocities(const RunConfig& config, double stir_speed) {
  std::vector<double> v(3 * static_cast<size_t>(config.powder.count));
  std::mt19937_64 rng(static_cast<unsigned long>(config.run.seed));
  std::normal_distribution<double> component(0.0, stir_speed / std::sqrt(3.0));
  for (double& c : v) c = component(rng);
  return v;
}

void start_stirred(Simulation& sim, const std::vector<double>& velocities) {
  HostState s = sim.copy_state(StateParts::bodies_and_velocities);
  s.powder_velocity = velocities;
  sim.start_from(s, 0);
  sim.ignite(0);
}

std::unique_ptr<Simulation> make_stirred_gas(const RunConfig& config, const std::string& backend, double stir_speed) {
  auto sim = make_simulation(config, backend);
  start_stirred(*sim, stirred_velocities(config, stir_speed));
  return sim;
}

}  // namespace millfire
