#pragma once
// A run that left the physical: what the engine throws when its periodic check of the state
// (kernels/health.hpp) fails, with one line that names the step, what went wrong, the pair
// type nearest its stability limits and the fix. No Kokkos: the driver catches it.
#include <stdexcept>
#include <string>

#include "model/parameters.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

class RunDiverged : public std::runtime_error {
 public:
  RunDiverged(const std::string& message, long step, double time)
      : std::runtime_error(message), step_(step), time_(time) {}
  long step() const { return step_; }
  double time() const { return time_; }

 private:
  long step_;
  double time_;
};

// What the check found, per kind of body.
struct HealthFindings {
  int non_finite = 0, outside = 0, too_fast = 0;
  double farthest_out = 0, fastest = 0;  // m beyond the wall; m/s
  bool sound() const { return non_finite == 0 && outside == 0 && too_fast == 0; }
};

// Faster than this (m/s, in the vial frame) no body of a sound run goes: 100 times the
// fastest point of the vial over a period, and at least 100 m/s.
double speed_limit_of(const VialMotion& motion, const VialParams& vial);

// "run diverged WHEN: ...; contact.P is nearest its limits ...: lower ...", WHEN "at step N
// (t = ... s)" or "while settling, after N steps".
std::string divergence_message(const RunConfig& config, const HealthFindings& grains, const HealthFindings& balls,
                               const std::string& when);

}  // namespace millfire
