#include "run/run_summary.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>
#include <vector>

#include "io/text_fields.hpp"

namespace millfire {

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
  if (st.steps_on_one_thread > 0)
    out += fmt::format(
        "  threads            one for {:.0f} % of the steps, where it measured faster than {} (few grains, or "
        "other work on the cores; --fixed-threads keeps them all)\n",
        100.0 * st.steps_on_one_thread / std::max(1L, st.governed_steps), s.threads);
  if (st.fenced)
    out += fmt::format(
        "  where the time went  integration {:.1f} s, neighbours {:.1f} s, forces {:.1f} s, reaction "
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
                     s.impacts.base_impacts, s.impacts.side_impacts,
                     s.impacts_lost ? fmt::format(" ({} lost)", s.impacts_lost) : "");
  if (c.balls.size() > 1)
    out += fmt::format("  between balls      {} counted, mean relative speed {:.3f} m/s\n", s.impacts.ball_ball_impacts,
                       s.impacts.ball_ball_mean_speed);
  if (s.impacts.impacts) {
    out += fmt::format("  mean impact speed  {:.3f} m/s (sd {:.3f})   [paper: about 4.9 m/s]\n", s.impacts.mean_speed,
                       s.impacts.speed_spread);
    out += fmt::format("  mean restitution   {:.3f} (sd {:.3f})       [paper: about 0.5]\n", s.impacts.mean_restitution,
                       s.impacts.restitution_spread);
    if (s.dissipation_accounted)
      out += fmt::format(
          "  mean impact energy {:.4g} J dissipated ({:.4g} J of it by friction); the ball's contacts with "
          "grains meanwhile {:.4g} J, with {:.3g} grains trapped\n",
          s.impacts.mean_dissipated, s.impacts.mean_tangential_dissipated, s.impacts.mean_powder_dissipated,
          s.impacts.mean_trapped_grains);
    out += "  by class           (docs/report.md, \"Impact classes\")\n";
    for (int k = 0; k < impact_class_count; ++k) {
      const ImpactClassFigures& f = s.impacts.classes[k];
      if (k == static_cast<int>(ImpactClass::between_balls) && c.balls.size() < 2) continue;
      out += fmt::format(
          "    {:<14} {:>4} counted{}\n", impact_class_name(static_cast<ImpactClass>(k)), f.impacts,
          f.impacts ? fmt::format(", mean speed {:.3f} m/s (sd {:.3f}), restitution {:.3f}{}", f.mean_speed,
                                  f.speed_spread, f.mean_restitution,
                                  s.dissipation_accounted ? fmt::format(", {:.4g} J dissipated, {:.3g} grains trapped",
                                                                        f.mean_dissipated, f.mean_trapped_grains)
                                                          : "")
                    : "");
    }
  } else {
    out += "  mean impact speed  none: no impacts counted   [paper: about 4.9 m/s]\n";
    out += "  mean restitution   none: no impacts counted   [paper: about 0.5]\n";
  }
  if (s.dissipation_accounted) {
    const DissipationByType& d = s.dissipated;
    const double total = d.total(), share = total > 0 ? 100 / total : 0;
    out += fmt::format(
        "  dissipated         {:.4g} J: grain-grain {:.1f} %, grain-vial {:.1f} %, ball-grain {:.1f} %, ball-vial "
        "{:.1f} %, ball-ball {:.1f} %; the powder's share {:.4g} J\n",
        total, d.particle_particle * share, d.particle_vial * share, d.ball_particle * share, d.ball_vial * share,
        d.ball_ball * share, d.powder);
    const double frictional = d.particle_particle_frictional + d.particle_vial_frictional + d.ball_particle_frictional +
                              d.ball_vial_frictional + d.ball_ball_frictional;
    if (frictional > 0) {
      const auto percent = [](double part, double whole) { return whole > 0 ? 100 * part / whole : 0.0; };
      out += fmt::format(
          "  by friction        {:.4g} J ({:.1f} %): of the grain-grain pairs' {:.1f} %, grain-vial {:.1f} %, "
          "ball-grain {:.1f} %, ball-vial {:.1f} %, ball-ball {:.1f} %\n",
          frictional, frictional * share, percent(d.particle_particle_frictional, d.particle_particle),
          percent(d.particle_vial_frictional, d.particle_vial), percent(d.ball_particle_frictional, d.ball_particle),
          percent(d.ball_vial_frictional, d.ball_vial), percent(d.ball_ball_frictional, d.ball_ball));
    }
    const DoseDistribution& g = s.doses;
    out += fmt::format(
        "  grain doses        mean {:.4g} J (sd/mean {:.2f}), median {:.4g}, 90th percentile {:.4g}, 99th {:.4g}, "
        "max {:.4g} J; mean dose rate {:.4g} W per grain\n",
        g.mean, g.variation, g.median, g.p90, g.p99, g.max, s.end_time > 0 ? g.mean / s.end_time : 0.0);
    const DoseDistribution& r = s.steady_dose_rates;
    if (s.dose_rates_from >= 0)
      out += fmt::format(
          "  steady dose rates  from {:.3f} s: mean {:.4g} W (sd/mean {:.2f}), median {:.4g}, 90th percentile {:.4g}, "
          "99th {:.4g}, max {:.4g} W per grain\n",
          s.dose_rates_from, r.mean, r.variation, r.median, r.p90, r.p99, r.max);
    else
      out += fmt::format("  steady dose rates  none: the run ends before {:.3f} s (output.steady_state_start_s)\n",
                         c.output.steady_state_start);
    const StressFigures& k = s.stress;
    if (k.from >= 0)
      out += fmt::format(
          "  stress events      from {:.3f} s: {:.0f} ({:.4g} per grain per s; {:.1f} % of the grains stressed), mean "
          "stress energy {:.4g} J; stress number median {:.0f}, 99th percentile {:.0f}, max {:.0f}\n",
          k.from, k.events, k.events_per_grain_per_second, 100 * k.stressed_fraction, k.mean_stress_energy,
          k.stress_numbers.median, k.stress_numbers.p99, k.stress_numbers.max);
    if (s.end_time > s.impacts_from) {
      out += fmt::format("  dissipated power   {:.4g} W after {:.3f} s (the powder's share {:.4g} W)\n",
                         s.steady_power.total(), s.impacts_from, s.steady_power.powder);
      out += fmt::format("  vial's power       {:.4g} W put in after {:.3f} s; {:.4g} J of work over the run\n",
                         s.steady_power.frame_work, s.impacts_from, d.frame_work);
    } else {
      out += fmt::format("  dissipated power   none: the run ends before {:.3f} s\n", s.impacts_from);
      out += fmt::format("  vial's power       {:.4g} J of work over the run\n", d.frame_work);
    }
    out += fmt::format(
        "  energy balance     kinetic + elastic change - (work - dissipated) = {:.4g} J, {:.2g} % of the "
        "dissipated: the integrator's error at this dt (docs/model.md, \"The vial's work\")\n",
        s.balance_residual, total > 0 ? 100 * s.balance_residual / total : 0.0);
  }
  if (c.reaction.enabled) {
    const auto& r = s.reaction;
    if (r.first_ignition >= 0)
      out += fmt::format("  ignited            {} of {} grains; first at {:.4f} s{}\n", r.ignited, r.particles,
                         r.first_ignition,
                         c.reaction.start == IgnitionStart::dose
                             ? fmt::format(" (the first grain to reach {:.4g} J)", c.reaction.critical_dose)
                             : "");
    else if (s.predicted_first_ignition > 0)
      out += fmt::format(
          "  ignited            none: no grain reached {:.4g} J (the most dosed has {:.4g} J); {} it "
          "would reach it at about {:.4g} s\n",
          c.reaction.critical_dose, s.doses.max,
          s.dose_rates_from >= 0 ? "at its steady dose rate" : "at its mean rate over the run",
          s.predicted_first_ignition);
    else
      out += fmt::format("  ignited            none of {} grains\n", r.particles);
    auto t = [](double x) { return x >= 0 ? fmt::format("{:.4f} s", x) : std::string("not reached"); };
    out += fmt::format("  time to 50 %       {}\n", t(r.time_to_50));
    out += fmt::format("  time to 95 %       {}   [paper: 0.083 s]\n", t(r.time_to_95));
    out += fmt::format("  cycles to 95 %     {}   [paper: one or two]\n",
                       r.cycles_to_95 >= 0 ? fmt::format("{:.2f}", r.cycles_to_95) : "not reached");
  }
  return out;
}

namespace {
std::string dissipation_json(const DissipationByType& d) {
  return fmt::format(
      "{{\"particle_particle\": {}, \"particle_vial\": {}, \"ball_particle\": {}, \"ball_vial\": {}, "
      "\"ball_ball\": {}, \"total\": {}, \"powder_share\": {}, \"balls_share\": {}, \"vial_share\": {}, "
      "\"particle_particle_frictional\": {}, \"particle_vial_frictional\": {}, \"ball_particle_frictional\": {}, "
      "\"ball_vial_frictional\": {}, \"ball_ball_frictional\": {}}}",
      json_value(d.particle_particle, "{:.6g}"), json_value(d.particle_vial, "{:.6g}"),
      json_value(d.ball_particle, "{:.6g}"), json_value(d.ball_vial, "{:.6g}"), json_value(d.ball_ball, "{:.6g}"),
      json_value(d.total(), "{:.6g}"), json_value(d.powder, "{:.6g}"), json_value(d.balls, "{:.6g}"),
      json_value(d.vial, "{:.6g}"), json_value(d.particle_particle_frictional, "{:.6g}"),
      json_value(d.particle_vial_frictional, "{:.6g}"), json_value(d.ball_particle_frictional, "{:.6g}"),
      json_value(d.ball_vial_frictional, "{:.6g}"), json_value(d.ball_ball_frictional, "{:.6g}"));
}
std::string dose_json(const DoseDistribution& d) {
  return fmt::format(
      "{{\"grains\": {}, \"mean\": {}, \"median\": {}, \"p90\": {}, \"p99\": {}, \"max\": {}, "
      "\"sd_over_mean\": {}}}",
      d.grains, json_value(d.mean, "{:.6g}"), json_value(d.median, "{:.6g}"), json_value(d.p90, "{:.6g}"),
      json_value(d.p99, "{:.6g}"), json_value(d.max, "{:.6g}"), json_value(d.variation, "{:.4g}"));
}
// {"events": n, ...}: the stress events' figures, with keys unlike the top level's.
std::string stress_json(const StressFigures& k) {
  return fmt::format(
      "{{\"events\": {:.0f}, \"events_per_grain_per_s\": {}, \"stressed_fraction\": {}, "
      "\"mean_stress_energy_J\": {}, \"stress_number\": {}, \"stress_energy_per_grain_J\": {}}}",
      k.events, json_value(k.events_per_grain_per_second, "{:.6g}"), json_value(k.stressed_fraction, "{:.4g}"),
      json_value(k.mean_stress_energy, "{:.6g}"), dose_json(k.stress_numbers), dose_json(k.stress_energies));
}
// {"crossing": {"counted": n, "mean_speed_m_per_s": ..., ...}, ...}, with keys unlike the top
// level's, so that a flat lookup of a top-level key never meets them.
std::string impact_classes_json(const ImpactClassTable& table) {
  std::string out = "{";
  for (int c = 0; c < impact_class_count; ++c) {
    const ImpactClassFigures& f = table[c];
    out += fmt::format(
        "{}\"{}\": {{\"counted\": {}, \"mean_speed_m_per_s\": {}, \"speed_sd_m_per_s\": {}, "
        "\"restitution\": {}, \"mean_dissipated_J\": {}, \"mean_trapped_grains\": {}}}",
        c ? ", " : "", impact_class_name(static_cast<ImpactClass>(c)), f.impacts, json_value(f.mean_speed, "{:.6g}"),
        json_value(f.speed_spread, "{:.6g}"), json_value(f.mean_restitution, "{:.6g}"),
        json_value(f.mean_dissipated, "{:.6g}"), json_value(f.mean_trapped_grains, "{:.4g}"));
  }
  return out + "}";
}
}  // namespace

std::string summary_json(const RunConfig& c, const RunSummary& s) {
  const auto& r = s.reaction;
  const auto& st = s.stages;
  std::string reversals;
  for (double t : s.reversals) reversals += (reversals.empty() ? "" : ", ") + json_value(t, "{:.6f}");
  const std::string stages = fmt::format(
      "{{\"integration\": {}, \"neighbors\": {}, \"forces\": {}, \"reaction\": {}, \"measurement\": {}, "
      "\"render\": {}, \"step_stages_fenced\": {}}}",
      json_value(st.integration, "{:.6g}"), json_value(st.neighbors, "{:.6g}"), json_value(st.forces, "{:.6g}"),
      json_value(st.reaction, "{:.6g}"), json_value(st.measurement, "{:.6g}"), json_value(st.render, "{:.6g}"),
      st.fenced);
  const std::string one_thread = json_value(
      st.governed_steps > 0 ? static_cast<double>(st.steps_on_one_thread) / st.governed_steps : NAN, "{:.4g}");
  // Key and JSON text, in order; "complete" last.
  const std::vector<std::pair<const char*, std::string>> fields = {
      {"config", json_string(c.source)},
      {"backend", json_string(s.backend)},
      {"threads", std::to_string(s.threads)},
      {"fraction_of_steps_on_one_thread", one_thread},
      {"particles", std::to_string(s.particles)},
      {"end_time_s", json_value(s.end_time, "{:.6g}")},
      {"steps", std::to_string(s.steps)},
      {"wall_seconds", json_value(s.wall_seconds, "{:.6g}")},
      {"steps_per_second", json_value(s.steps_per_second, "{:.6g}")},
      {"settling_time_s", json_value(s.settling.settling_time, "{:.6g}")},
      {"settled", s.settling.converged ? "true" : "false"},
      {"steady_flow_s", json_value(s.steady_flow_time)},
      {"impacts_from_s", json_value(s.impacts_from)},
      {"impacts_counted", std::to_string(s.impacts.impacts)},
      {"impacts_lost", std::to_string(s.impacts_lost)},
      {"mean_impact_speed_m_per_s", json_value(s.impacts.impacts ? s.impacts.mean_speed : NAN, "{:.6g}")},
      {"impact_speed_sd_m_per_s", json_value(s.impacts.impacts ? s.impacts.speed_spread : NAN, "{:.6g}")},
      {"mean_restitution", json_value(s.impacts.impacts ? s.impacts.mean_restitution : NAN, "{:.6g}")},
      {"restitution_sd", json_value(s.impacts.impacts ? s.impacts.restitution_spread : NAN, "{:.6g}")},
      {"mean_impact_dissipated_J", json_value(s.impacts.impacts ? s.impacts.mean_dissipated : NAN, "{:.6g}")},
      {"mean_impact_tangential_dissipated_J",
       json_value(s.impacts.impacts ? s.impacts.mean_tangential_dissipated : NAN, "{:.6g}")},
      {"mean_impact_powder_dissipated_J",
       json_value(s.impacts.impacts ? s.impacts.mean_powder_dissipated : NAN, "{:.6g}")},
      {"mean_impact_trapped_grains", json_value(s.impacts.impacts ? s.impacts.mean_trapped_grains : NAN, "{:.4g}")},
      {"impacts_by_class", impact_classes_json(s.impacts.classes)},
      {"ball_ball_impacts_counted", std::to_string(s.impacts.ball_ball_impacts)},
      {"mean_ball_ball_impact_speed_m_per_s",
       json_value(s.impacts.ball_ball_impacts ? s.impacts.ball_ball_mean_speed : NAN, "{:.6g}")},
      {"ignited", std::to_string(r.ignited)},
      {"first_ignition_s", json_value(r.first_ignition, "{:.9g}")},
      {"predicted_first_ignition_s",
       json_value(s.predicted_first_ignition > 0 ? s.predicted_first_ignition : NAN, "{:.6g}")},
      {"time_to_50_s", json_value(r.time_to_50, "{:.9g}")},
      {"time_to_95_s", json_value(r.time_to_95, "{:.9g}")},
      {"cycles_to_95", json_value(r.cycles_to_95, "{:.6g}")},
      {"vial_reversals_s", "[" + reversals + "]"},
      {"ignition_peak_fraction", json_value(s.ignition_peak_fraction, "{:.4g}")},
      {"dissipated_J", s.dissipation_accounted ? dissipation_json(s.dissipated) : "null"},
      {"grain_doses_J", s.dissipation_accounted ? dose_json(s.doses) : "null"},
      {"steady_dose_rates_W",
       s.dissipation_accounted && s.dose_rates_from >= 0 ? dose_json(s.steady_dose_rates) : "null"},
      {"steady_dose_rates_from_s",
       s.dissipation_accounted && s.dose_rates_from >= 0 ? json_value(s.dose_rates_from, "{:.9g}") : "null"},
      {"stress_events", s.dissipation_accounted && s.stress.from >= 0 ? stress_json(s.stress) : "null"},
      {"stress_events_from_s",
       s.dissipation_accounted && s.stress.from >= 0 ? json_value(s.stress.from, "{:.9g}") : "null"},
      {"dissipated_power_after_impacts_from_W",
       s.dissipation_accounted && s.end_time > s.impacts_from ? dissipation_json(s.steady_power) : "null"},
      {"frame_work_J", s.dissipation_accounted ? json_value(s.dissipated.frame_work, "{:.6g}") : "null"},
      {"energy_balance_residual_J", s.dissipation_accounted ? json_value(s.balance_residual, "{:.6g}") : "null"},
      {"input_power_after_impacts_from_W", s.dissipation_accounted && s.end_time > s.impacts_from
                                               ? json_value(s.steady_power.frame_work, "{:.6g}")
                                               : "null"},
      {"stage_seconds", stages},
      {"neighbor_builds", std::to_string(st.neighbor_builds)},
  };
  std::string out = "{\n";
  for (const auto& [key, value] : fields) out += fmt::format("  \"{}\": {},\n", key, value);
  if (!s.complete) out += fmt::format("  \"stopped\": {},\n", json_string(s.stopped));
  return out + fmt::format("  \"complete\": {}\n}}\n", s.complete);
}

}  // namespace millfire
