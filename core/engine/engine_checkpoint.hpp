#pragma once
// The engine's whole state between two steps, as plain host data: what a checkpoint holds
// so that a run continued from it takes the steps, bit for bit, that it would have taken
// without the stop (run/checkpoint.hpp writes it to disk). Arrays are in the grains'
// current order (the space order of the last renumbering), with each grain's own number.
#include <vector>

#include "kernels/neighbor_list_state.hpp"
#include "model/host_state.hpp"

namespace millfire {

struct BodiesState {
  std::vector<double> position, velocity, force;  // xyz interleaved
  std::vector<double> radius, mass;
  std::vector<double> spin, torque;  // xyz interleaved, with friction (else empty)
};

// The tangential springs of the frictional contacts (kernels/contact_history.hpp), empty
// without friction: the grain pairs' in the list's row order, the other tables as they are.
struct ContactSpringsState {
  std::vector<double> pairs, wall, ball_particle, ball_wall, ball_ball;
};

struct EngineCheckpoint {
  long step = 0;
  BodiesState powder, balls;
  std::vector<int> original_id;  // the grain's own number, by current index
  std::vector<double> ignition_time, conversion, temperature;
  std::vector<double> hardest_hit;  // per grain while the ball's hits are tracked, else empty
  // The balls' contacts open at the step, by (ball, wall or other ball): kernels/ball_impacts.hpp.
  std::vector<int> impact_in_contact;
  std::vector<double> impact_time_in, impact_speed_in, impact_free_approach;
  NeighborListState neighbors;
  ContactSpringsState springs;
  int builds_at_reorder = 0;
  long renumberings = 0, steps_since_health = 0, timed_steps = 0;
  bool reaction_active = false, tracking_hits = false;
};

}  // namespace millfire
