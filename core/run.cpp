#include "run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <random>

#include "atomic_file.hpp"
#include "config.hpp"
#include "run_outputs.hpp"

namespace millfire {
namespace {

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

// First ignited particle at t_ign0 (docs/model.md section 6).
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

RunSummary run_case(const RunConfig& config, const RunOptions& options) {
  const double end_time = options.until >= 0 ? options.until : config.run.end_time;
  auto sim = make_simulation(config, options.backend);
  RunSummary s;
  s.backend = sim->backend();
  s.threads = sim->concurrency();
  s.particles = config.powder.count;
  s.end_time = end_time;

  RunOutputs outputs(config, options, *sim);
  const auto settle_start = clock_type::now();
  if (options.start_state) {
    sim->restore(*options.start_state, options.start_step);
    s.settling.converged = true;
  } else {
    s.settling = sim->settle();
  }
  s.settle_wall_seconds = seconds_since(settle_start);
  if (options.progress)
    fmt::print("millfire: settled in {:.3f} s of simulated time ({} steps, {:.1f} s wall), mean KE {:.2e} J{}\n",
               s.settling.settling_time, s.settling.steps, s.settle_wall_seconds, s.settling.kinetic_energy_per_body,
               s.settling.converged ? "" : " (NOT converged: raise settling.max_time_s)");
  std::fflush(stdout);

  const double dt = config.run.time_step;
  const long total_steps = static_cast<long>(std::llround(end_time / dt));
  const bool combustion = config.reaction.enabled && config.powder.count > 0;
  const long ignition_step = static_cast<long>(std::llround(config.reaction.ignition_start_time / dt));
  const long tracking_step =
      ignition_step - static_cast<long>(std::llround(sim->motion().period() / dt));  // hardest_hit: last cycle
  // Where the time goes (summary.json's stage_seconds): each stage fenced on the host
  // backends, where a fence costs next to nothing; not on a GPU, where it would cost a wait.
  sim->set_stage_timing(s.backend != "Cuda");
  const auto start = clock_type::now();
  const long first_step = sim->step_index();
  auto last_progress = start;
  std::vector<ImpactEvent> impacts;
  outputs.begin(*sim);
  while (sim->step_index() < total_steps) {
    const long k = sim->step_index();
    if (combustion && config.reaction.start == IgnitionStart::hardest_hit && k == std::max(0L, tracking_step))
      sim->track_ball_hits(true);
    if (combustion && k == ignition_step) {
      sim->track_ball_hits(false);
      sim->ignite(first_particle(config, *sim));
    }
    // Run up to the next output or event, so output costs nothing between them.
    long stride = std::min(total_steps - k, outputs.steps_until_due(*sim));
    if (combustion && k < ignition_step) stride = std::min(stride, ignition_step - k);
    if (combustion && k < tracking_step) stride = std::min(stride, tracking_step - k);
    stride = std::max(1L, std::min(stride, 2000L));
    sim->steps(stride);
    outputs.after_steps(*sim, impacts);
    if (options.progress && seconds_since(last_progress) >= config.output.progress_interval) {
      last_progress = clock_type::now();
      const double wall = seconds_since(start), rate = (sim->step_index() - first_step) / wall;
      fmt::print("millfire: t = {:.4f} / {:.4f} s | {:.0f} steps/s | {:.2e} particle-steps/s | ETA {:.0f} s\n",
                 sim->time(), end_time, rate, rate * std::max(1, config.powder.count),
                 (total_steps - sim->step_index()) / std::max(rate, 1e-9));
      std::fflush(stdout);
    }
  }
  s.wall_seconds = seconds_since(start);
  s.steps = sim->step_index();
  s.steps_per_second = (s.steps - first_step) / std::max(s.wall_seconds, 1e-9);
  long lost = 0;
  auto last = sim->drain_impacts(lost);
  impacts.insert(impacts.end(), last.begin(), last.end());
  s.impacts_lost = lost + outputs.impacts_lost();
  // The impact means over the steady flow the criterion found, else from
  // output.steady_state_start_s.
  const SteadyFlowAnalysis flow = outputs.steady_flow();
  s.steady_flow_time = flow.time;
  s.steady_flow_judged = flow.judged;
  s.impacts_from = s.steady_flow_time >= 0 ? s.steady_flow_time : config.output.steady_state_start;
  s.impacts = impact_statistics(impacts, s.impacts_from, config.output.impact_speed_threshold);
  const HostState final_state = sim->host_state(options.state_out != nullptr);
  if (options.state_out) *options.state_out = final_state;
  s.reaction = reaction_figures(final_state.ignition_time, config.motion.frequency);
  if (s.reaction.first_ignition >= 0) {
    s.reversals = vial_reversals(sim->motion(), s.reaction.first_ignition, end_time, 1e-4);
    s.ignition_peak_fraction = ignition_peak_fraction(config, final_state.ignition_time, s.reversals, end_time);
  }
  s.stages = sim->stage_times();
  outputs.finish(*sim, final_state, s);
  return s;
}

}  // namespace millfire
