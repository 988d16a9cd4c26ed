#pragma once
// A host copy of the state, for output and observers (no Kokkos: host code includes it).
#include <vector>

namespace millfire {

// Host copy of the state, for output only.
struct HostState {
  double time = 0;
  std::vector<double> powder_position, powder_velocity, powder_radius;  // xyz interleaved, vial frame
  std::vector<double> ignition_time, temperature;
  std::vector<double> ball_position, ball_velocity, ball_radius;
};

}  // namespace millfire
