#pragma once
// When a run's reaction starts and which grain starts it (docs/model.md section 6): at
// step round(t_ign0 / dt) one grain is ignited, chosen with the run's seed, or, with
// reaction.start = "hardest_hit", the grain the ball hit hardest over the vial cycle before
// (the ball's hits are tracked from one period before t_ign0); with reaction.start =
// "dose", the first grain whose dose (kernels/dissipation.hpp) reaches
// reaction.critical_dose_J, at the end of the step it does (checked every
// reaction.check_interval_steps steps until then).
#include "engine/simulation.hpp"
#include "model/parameters.hpp"

namespace millfire {

class IgnitionSchedule {
 public:
  IgnitionSchedule(const RunConfig& config, const Simulation& sim);
  // Does what is due at the simulation's current step (start tracking, ignite).
  void act(Simulation& sim) const;
  // Steps from step k to the next event, or `limit` when none comes sooner.
  long steps_until_next(long k, long limit) const;

 private:
  const RunConfig& config_;
  bool active_ = false;           // the reaction is on and there is powder
  long ignition_step_ = 0;        // the first ignition
  long tracking_step_ = 0;        // hardest_hit: the ball's hits tracked from here
  mutable bool started_ = false;  // dose: the first grain ignited (act() learns it from the simulation)
};

}  // namespace millfire
