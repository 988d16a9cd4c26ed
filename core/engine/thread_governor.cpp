#include "engine/thread_governor.hpp"

#include <algorithm>

namespace millfire {

void ThreadGovernor::after_step(double step_s) {
  ++steps_;
  if (team_ == HostTeam::one_thread) ++steps_on_one_;
  if (steps_ == 1) return;  // the first step touches the memory first: not a measure of either team
  ++window_steps_;
  window_s_ += step_s;
  if (window_s_ < timing_.window_s) return;
  window_closed(window_s_ / window_steps_);
  window_s_ = 0;
  window_steps_ = 0;
}

void ThreadGovernor::window_closed(double seconds_per_step) {
  cost_[index(team_)] = seconds_per_step;
  if (probing_) {
    probing_ = false;
    ++probes_;
    if (seconds_per_step < timing_.switch_margin * cost_[index(chosen_)]) {
      chosen_ = team_;
      wait_windows_ = 1;  // the load is changing: look again soon
    } else {
      wait_windows_ = std::min(2 * wait_windows_, timing_.longest_wait_windows);
    }
    team_ = chosen_;
    chosen_cost_at_probe_ = cost_[index(chosen_)];
    windows_since_probe_ = 0;
    return;
  }
  ++windows_since_probe_;
  // Only the team feels another process's load this way: one thread keeps its core.
  const bool load_changed = chosen_ == HostTeam::all_threads && chosen_cost_at_probe_ > 0 &&
                            seconds_per_step > timing_.load_change * chosen_cost_at_probe_;
  if (windows_since_probe_ >= wait_windows_ || load_changed) {
    probing_ = true;
    team_ = other(chosen_);
  }
}

}  // namespace millfire
