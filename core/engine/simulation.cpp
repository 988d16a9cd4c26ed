#include "engine/simulation.hpp"

#include <algorithm>
#include <stdexcept>

#include "engine/simulation_on.hpp"

namespace millfire {

ReactionModel reaction_model_from(const ReactionParams& p) {
  ReactionModel m;
  m.rate_constant = p.rate_constant;
  m.avrami_exponent = p.avrami_exponent;
  m.time_unit = p.time_unit;
  m.initial_temperature = p.initial_temperature;
  m.maximum_temperature = p.maximum_temperature;
  m.ignition_temperature = p.ignition_temperature;
  m.ignition_distance = p.ignition_distance;
  m.thermal_spread = p.spread == "thermal";
  return m;
}

ThermalModel thermal_model_from(const RunConfig& c) {
  ThermalModel m;
  const Material& powder = c.materials.at(c.powder.material);
  m.powder_conductivity = powder.thermal_conductivity;
  m.powder_heat_capacity = powder.heat_capacity;
  m.vial_conductivity = c.materials.at(c.vial.material).thermal_conductivity;
  m.vial_temperature = c.thermal.vial_temperature;
  m.vial_heat_capacity = c.thermal.vial_heat_capacity;
  m.initial_temperature = c.reaction.initial_temperature;
  m.dissipation_heats = c.thermal.dissipation_heats;
  return m;
}

std::vector<std::string> available_backends() {
  std::vector<std::string> names;
#ifdef KOKKOS_ENABLE_CUDA
  names.push_back("cuda");
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  names.push_back("openmp");
#endif
#ifdef KOKKOS_ENABLE_SERIAL
  names.push_back("serial");
#endif
  return names;
}

std::unique_ptr<Simulation> make_simulation(const RunConfig& config, const std::string& requested) {
  const auto names = available_backends();
  const std::string backend = requested.empty() ? names.front() : requested;
#ifdef KOKKOS_ENABLE_CUDA
  if (backend == "cuda") return std::make_unique<SimulationOn<Kokkos::Cuda>>(config);
#endif
#ifdef KOKKOS_ENABLE_OPENMP
  if (backend == "openmp") return std::make_unique<SimulationOn<Kokkos::OpenMP>>(config);
#endif
#ifdef KOKKOS_ENABLE_SERIAL
  if (backend == "serial") return std::make_unique<SimulationOn<Kokkos::Serial>>(config);
#endif
  std::string list;
  for (auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("--backend " + backend + ": not compiled into this binary; use one of " + list);
}

}  // namespace millfire
