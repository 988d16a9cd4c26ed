#pragma once
// The bed's settling in the vial at rest, before the shaking: blocks of damped steps until
// the bodies' mean kinetic energy (translation and rotation) falls below
// settling.kinetic_energy_per_body, or settling.max_time_s runs out (then not converged).
#include <cmath>

#include "engine/simulation.hpp"
#include "model/parameters.hpp"

namespace millfire {

// damped_steps(done, count): `count` more steps of the resting vial with the drag, after
// `done`; energy_per_body(): the mean kinetic energy now, J.
template <class DampedSteps, class EnergyPerBody>
SettlingResult settle_bed(const SettlingParams& p, double dt, DampedSteps&& damped_steps,
                          EnergyPerBody&& energy_per_body) {
  constexpr long check_every = 200;
  const long max_steps = static_cast<long>(std::ceil(p.max_time / dt));
  SettlingResult r;
  while (r.steps < max_steps) {
    damped_steps(r.steps, check_every);
    r.steps += check_every;
    r.kinetic_energy_per_body = energy_per_body();
    if (r.kinetic_energy_per_body < p.kinetic_energy_per_body && r.steps >= 2 * check_every) {
      r.converged = true;
      break;
    }
  }
  r.settling_time = r.steps * dt;
  return r;
}

}  // namespace millfire
