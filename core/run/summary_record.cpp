#include "run/summary_record.hpp"

namespace millfire {
namespace {
void put_distribution(ArchiveWriter& out, const DoseDistribution& d) {
  out.put(d.grains);
  out.put(std::vector<double>{d.mean, d.median, d.p90, d.p99, d.max, d.variation});
}
DoseDistribution get_distribution(ArchiveReader& in) {
  DoseDistribution d;
  in.get(d.grains);
  std::vector<double> v;
  in.get(v);
  if (v.size() != 6) throw ArchiveCorrupt("a run summary's distribution is damaged");
  d.mean = v[0], d.median = v[1], d.p90 = v[2], d.p99 = v[3], d.max = v[4], d.variation = v[5];
  return d;
}
}  // namespace

void put_summary(ArchiveWriter& out, const RunSummary& s) {
  out.put(s.backend), out.put(s.threads), out.put(s.particles), out.put(s.steps);
  out.put(s.end_time), out.put(s.wall_seconds), out.put(s.steps_per_second), out.put(s.settle_wall_seconds);
  out.put(s.settling.steps), out.put(s.settling.settling_time), out.put(s.settling.kinetic_energy_per_body);
  out.put(s.settling.converged);
  out.put(s.steady_flow_time), out.put(s.steady_flow_judged), out.put(s.impacts_from);
  const ImpactStatistics& i = s.impacts;
  out.put(i.impacts), out.put(i.mean_speed), out.put(i.mean_restitution), out.put(i.speed_spread);
  out.put(i.restitution_spread), out.put(i.side_impacts), out.put(i.base_impacts);
  out.put(s.impacts_lost);
  const ReactionFigures& r = s.reaction;
  out.put(r.particles), out.put(r.ignited), out.put(r.first_ignition), out.put(r.time_to_50);
  out.put(r.time_to_95), out.put(r.cycles_to_95);
  out.put(s.reversals), out.put(s.ignition_peak_fraction), out.put(s.complete), out.put(s.stopped);
  out.put(s.impacts.mean_dissipated), out.put(s.impacts.mean_powder_dissipated);
  out.put(s.dissipation_accounted);
  const DoseDistribution& doses = s.doses;
  out.put(doses.grains), out.put(s.predicted_first_ignition);
  out.put(std::vector<double>{doses.mean, doses.median, doses.p90, doses.p99, doses.max, doses.variation});
  for (const DissipationByType* d : {&s.dissipated, &s.steady_power}) {
    std::vector<double> v(dissipation_fields);
    for (int k = 0; k < dissipation_fields; ++k) v[k] = dissipation_field(*d, k);
    out.put(v);
  }
  out.put(s.balance_residual), out.put(s.dose_rates_from), out.put(s.steady_dose_rates.grains);
  {
    const DoseDistribution& r = s.steady_dose_rates;
    out.put(std::vector<double>{r.mean, r.median, r.p90, r.p99, r.max, r.variation});
  }
  out.put(i.ball_ball_impacts), out.put(i.ball_ball_mean_speed), out.put(i.mean_tangential_dissipated);
  out.put(i.mean_trapped_grains);
  for (const ImpactClassFigures& f : i.classes) {
    out.put(f.impacts);
    out.put(std::vector<double>{f.mean_speed, f.speed_spread, f.mean_restitution, f.restitution_spread,
                                f.mean_dissipated, f.mean_tangential_dissipated, f.mean_powder_dissipated,
                                f.mean_trapped_grains});
  }
  const StressFigures& k = s.stress;
  out.put(std::vector<double>{k.from, k.span, k.events, k.stressed_fraction, k.events_per_grain_per_second,
                              k.mean_stress_energy});
  put_distribution(out, k.stress_numbers);
  put_distribution(out, k.stress_energies);
}

RunSummary get_summary(ArchiveReader& in) {
  RunSummary s;
  in.get(s.backend), in.get(s.threads), in.get(s.particles), in.get(s.steps);
  in.get(s.end_time), in.get(s.wall_seconds), in.get(s.steps_per_second), in.get(s.settle_wall_seconds);
  in.get(s.settling.steps), in.get(s.settling.settling_time), in.get(s.settling.kinetic_energy_per_body);
  in.get(s.settling.converged);
  in.get(s.steady_flow_time), in.get(s.steady_flow_judged), in.get(s.impacts_from);
  ImpactStatistics& i = s.impacts;
  in.get(i.impacts), in.get(i.mean_speed), in.get(i.mean_restitution), in.get(i.speed_spread);
  in.get(i.restitution_spread), in.get(i.side_impacts), in.get(i.base_impacts);
  in.get(s.impacts_lost);
  ReactionFigures& r = s.reaction;
  in.get(r.particles), in.get(r.ignited), in.get(r.first_ignition), in.get(r.time_to_50);
  in.get(r.time_to_95), in.get(r.cycles_to_95);
  in.get(s.reversals), in.get(s.ignition_peak_fraction), in.get(s.complete), in.get(s.stopped);
  in.get(s.impacts.mean_dissipated), in.get(s.impacts.mean_powder_dissipated);
  in.get(s.dissipation_accounted);
  {
    in.get(s.doses.grains), in.get(s.predicted_first_ignition);
    std::vector<double> v;
    in.get(v);
    if (v.size() != 6) throw ArchiveCorrupt("a run summary's doses are damaged");
    s.doses.mean = v[0], s.doses.median = v[1], s.doses.p90 = v[2], s.doses.p99 = v[3], s.doses.max = v[4];
    s.doses.variation = v[5];
  }
  for (DissipationByType* d : {&s.dissipated, &s.steady_power}) {
    std::vector<double> v;
    in.get(v);
    if (v.size() != dissipation_fields) throw ArchiveCorrupt("a run summary's dissipation is damaged");
    for (int k = 0; k < dissipation_fields; ++k) dissipation_field(*d, k) = v[k];
  }
  in.get(s.balance_residual), in.get(s.dose_rates_from), in.get(s.steady_dose_rates.grains);
  {
    std::vector<double> v;
    in.get(v);
    if (v.size() != 6) throw ArchiveCorrupt("a run summary's dose rates are damaged");
    DoseDistribution& r = s.steady_dose_rates;
    r.mean = v[0], r.median = v[1], r.p90 = v[2], r.p99 = v[3], r.max = v[4], r.variation = v[5];
  }
  in.get(i.ball_ball_impacts), in.get(i.ball_ball_mean_speed), in.get(i.mean_tangential_dissipated);
  in.get(i.mean_trapped_grains);
  for (ImpactClassFigures& f : i.classes) {
    in.get(f.impacts);
    std::vector<double> v;
    in.get(v);
    if (v.size() != 8) throw ArchiveCorrupt("a run summary's impact classes are damaged");
    f.mean_speed = v[0], f.speed_spread = v[1], f.mean_restitution = v[2], f.restitution_spread = v[3];
    f.mean_dissipated = v[4], f.mean_tangential_dissipated = v[5], f.mean_powder_dissipated = v[6];
    f.mean_trapped_grains = v[7];
  }
  {
    StressFigures& k = s.stress;
    std::vector<double> v;
    in.get(v);
    if (v.size() != 6) throw ArchiveCorrupt("a run summary's stress events are damaged");
    k.from = v[0], k.span = v[1], k.events = v[2], k.stressed_fraction = v[3], k.events_per_grain_per_second = v[4];
    k.mean_stress_energy = v[5];
    k.stress_numbers = get_distribution(in);
    k.stress_energies = get_distribution(in);
  }
  return s;
}

}  // namespace millfire
