#include "run/run_summary.hpp"

#include <fmt/format.h>

#include <cmath>

namespace millfire {

std::string json_string(const std::string& text) {
  std::string out = "\"";
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\')
      out += {'\\', ch};
    else if (c < 0x20)
      out += fmt::format("\\u{:04x}", c);
    else
      out += ch;
  }
  return out + "\"";
}

std::string summary_text(const RunConfig& c, const RunSummary& s) {
  std::string out;
  out += fmt::format("millfire summary: {}\n", c.source);
  if (!s.complete) out += fmt::format("  RUN STOPPED        {}\n", s.stopped);
  out += fmt::format("  backend            {} ({} threads), {} grains, {} ball(s)\n", s.backend, s.threads, s.particles,
                     c.balls.size());
  out += fmt::format("  simulated          {:.4f} s in {} steps of {:g} s, after {:.3f} s of settling\n", s.end_time,
                     s.steps, c.run.time_step, s.settling.settling_time);
  out += fmt::format("  wall time          {:.1f} s ({:.0f} steps/s, {:.3g} particle-steps/s); settling {:.1f} s\n",
                     s.wall_seconds, s.steps_per_second, s.steps_per_second * std::max(1, s.particles),
                     s.settle_wall_seconds);
  const auto& st = s.stages;
  if (st.fenced)
    out += fmt::format("  where the time went  integration {:.1f} s, neighbours {:.1f} s, forces {:.1f} s, reaction "
                       "{:.1f} s, outputs {:.1f} s, footage {:.1f} s\n",
                       st.integration, st.neighbors, st.forces, st.reaction, st.measurement, st.render);
  out += fmt::format("  steady flow        {}\n", s.steady_flow_time >= 0
                                                      ? fmt::format("from {:.3f} s", s.steady_flow_time)
                                                      : std::string(s.steady_flow_judged ? "not reached"
                                                                                         : "not judged (a run of fewer "
                                                                                           "than 8 cycles)"));
  out += fmt::format("  ball impacts       {} counted (>= {:g} m/s, after {:.3f} s{}): {} base, {} side{}\n",
                     s.impacts.impacts, c.output.impact_speed_threshold, s.impacts_from,
                     s.steady_flow_time >= 0 ? ", the steady flow" : ", output.steady_state_start_s",
                     s.impacts.base_impacts,
                     s.impacts.side_impacts, s.impacts_lost ? fmt::format(" ({} lost)", s.impacts_lost) : "");
  out += fmt::format("  mean impact speed  {:.3f} m/s (sd {:.3f})   [paper: about 4.9 m/s]\n", s.impacts.mean_speed,
                     s.impacts.speed_spread);
  out += fmt::format("  mean restitution   {:.3f} (sd {:.3f})       [paper: about 0.5]\n", s.impacts.mean_restitution,
                     s.impacts.restitution_spread);
  if (c.reaction.enabled) {
    const auto& r = s.reaction;
    out += fmt::format("  ignited            {} of {} grains; first at {:.4f} s\n", r.ignited, r.particles,
                       r.first_ignition);
    auto t = [](double x) { return x >= 0 ? fmt::format("{:.4f} s", x) : std::string("not reached"); };
    out += fmt::format("  time to 50 %       {}\n", t(r.time_to_50));
    out += fmt::format("  time to 95 %       {}   [paper: 0.083 s]\n", t(r.time_to_95));
    out += fmt::format("  cycles to 95 %     {}   [paper: one or two]\n",
                       r.cycles_to_95 >= 0 ? fmt::format("{:.2f}", r.cycles_to_95) : "not reached");
  }
  return out;
}

std::string summary_json(const RunConfig& c, const RunSummary& s) {
  const auto& r = s.reaction;
  std::string rev;
  for (double t : s.reversals) rev += (rev.empty() ? "" : ", ") + fmt::format("{:.6f}", t);
  return fmt::format(
      "{{\n  \"config\": {},\n  \"backend\": {},\n  \"threads\": {},\n  \"particles\": {},\n"
      "  \"end_time_s\": {:.6g},\n  \"steps\": {},\n  \"wall_seconds\": {:.6g},\n  \"steps_per_second\": {:.6g},\n"
      "  \"settling_time_s\": {:.6g},\n  \"settled\": {},\n"
      "  \"steady_flow_s\": {:.7g},\n  \"impacts_from_s\": {:.7g},\n  \"impacts_counted\": {},\n  \"impacts_lost\": {},\n  \"mean_impact_speed_m_per_s\": {:.6g},\n"
      "  \"impact_speed_sd_m_per_s\": {:.6g},\n  \"mean_restitution\": {:.6g},\n  \"restitution_sd\": {:.6g},\n"
      "  \"ignited\": {},\n  \"first_ignition_s\": {:.9g},\n  \"time_to_50_s\": {:.9g},\n  \"time_to_95_s\": {:.9g},\n"
      "  \"cycles_to_95\": {:.6g},\n  \"vial_reversals_s\": [{}],\n  \"ignition_peak_fraction\": {},\n"
      "  \"stage_seconds\": {{\"integration\": {:.6g}, \"neighbors\": {:.6g}, \"forces\": {:.6g}, \"reaction\": {:.6g}, "
      "\"measurement\": {:.6g}, \"render\": {:.6g}, \"step_stages_fenced\": {}}},\n  \"neighbor_builds\": {},\n{}"
      "  \"complete\": {}\n}}\n",
      json_string(c.source), json_string(s.backend), s.threads, s.particles, s.end_time, s.steps, s.wall_seconds, s.steps_per_second,
      s.settling.settling_time, s.settling.converged, s.steady_flow_time, s.impacts_from, s.impacts.impacts, s.impacts_lost, s.impacts.mean_speed,
      s.impacts.speed_spread, s.impacts.mean_restitution, s.impacts.restitution_spread, r.ignited, r.first_ignition,
      r.time_to_50, r.time_to_95, r.cycles_to_95, rev,
      std::isfinite(s.ignition_peak_fraction) ? fmt::format("{:.4g}", s.ignition_peak_fraction) : "null",
      s.stages.integration, s.stages.neighbors, s.stages.forces,
      s.stages.reaction, s.stages.measurement, s.stages.render, s.stages.fenced, s.stages.neighbor_builds,
      s.complete ? "" : fmt::format("  \"stopped\": {},\n", json_string(s.stopped)), s.complete);
}

}  // namespace millfire
