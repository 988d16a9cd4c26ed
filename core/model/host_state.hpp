#pragma once
// A host copy of the state, for output and observers (no Kokkos: host code includes it).
#include <vector>

namespace millfire {

// The bodies' state in the grains' own numbering: a copy out of the engine, or a start
// for one (Simulation::start_from).
struct HostState {
  double time = 0;
  std::vector<double> powder_position, powder_velocity, powder_radius;  // xyz interleaved, vial frame
  std::vector<double> ignition_time, temperature;
  std::vector<double> ball_position, ball_velocity, ball_radius;
  std::vector<double> powder_spin, ball_spin;  // xyz interleaved, rad/s; with friction only
};

}  // namespace millfire
