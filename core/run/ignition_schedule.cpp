#include "run/ignition_schedule.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace millfire {
namespace {

// The first ignited grain.
int first_particle(const RunConfig& c, Simulation& sim) {
  if (c.reaction.start == IgnitionStart::hardest_hit) {
    const int hit = sim.hardest_hit_particle();
    if (hit >= 0) return hit;
    fmt::print(stderr, "millfire: no particle was hit by a ball in the cycle before t_ign0; igniting a random one\n");
  }
  std::mt19937_64 rng(c.run.seed ^ 0x9e3779b97f4a7c15ull);
  return static_cast<int>(std::uniform_int_distribution<int>(0, c.powder.count - 1)(rng));
}

}  // namespace

IgnitionSchedule::IgnitionSchedule(const RunConfig& config, const Simulation& sim) : config_(config) {
  const double dt = config.run.time_step;
  active_ = config.reaction.enabled && config.powder.count > 0;
  ignition_step_ = static_cast<long>(std::llround(config.reaction.ignition_start_time / dt));
  tracking_step_ = ignition_step_ - static_cast<long>(std::llround(sim.motion().period() / dt));
}

void IgnitionSchedule::act(Simulation& sim) const {
  if (!active_) return;
  const long k = sim.step_index();
  if (config_.reaction.start == IgnitionStart::dose) {
    started_ = started_ || sim.reaction_started();
    if (started_ || k % std::max(1, config_.reaction.check_interval_steps) != 0) return;
    const auto [grain, dose] = sim.most_dosed_grain(config_.reaction.critical_dose);
    if (grain >= 0 && dose >= config_.reaction.critical_dose) {
      sim.ignite(grain);
      started_ = true;
    }
    return;
  }
  if (config_.reaction.start == IgnitionStart::hardest_hit && k == std::max(0L, tracking_step_))
    sim.track_ball_hits(true);
  if (k == ignition_step_) {
    sim.track_ball_hits(false);
    sim.ignite(first_particle(config_, sim));
  }
}

long IgnitionSchedule::steps_until_next(long k, long limit) const {
  if (!active_) return limit;
  if (config_.reaction.start == IgnitionStart::dose) {
    if (started_) return limit;
    const long every = std::max(1, config_.reaction.check_interval_steps);
    return std::min(limit, every - k % every);  // the next step the dose is checked at
  }
  if (k < ignition_step_) limit = std::min(limit, ignition_step_ - k);
  if (k < tracking_step_) limit = std::min(limit, tracking_step_ - k);
  return limit;
}

}  // namespace millfire
