#include "measure/measurements.hpp"

#include <algorithm>
#include <cmath>

#include "measure/ignition_peaks.hpp"

namespace millfire {

ImpactStatistics impact_statistics(const std::vector<ImpactEvent>& events, double from_time, double speed_threshold) {
  ImpactStatistics s;
  s.classes = impact_class_figures(events, from_time, speed_threshold);
  auto fast_enough = [&](const ImpactEvent& e) {
    return e.time_in >= from_time && e.normal_speed_in >= speed_threshold;
  };
  double sum_between = 0;
  std::vector<const ImpactEvent*> counted;
  for (const auto& e : events) {
    if (!fast_enough(e)) continue;
    if (e.between_balls()) {
      ++s.ball_ball_impacts, sum_between += e.normal_speed_in;
      continue;
    }
    counted.push_back(&e);
    (e.wall == static_cast<int>(Wall::side) ? s.side_impacts : s.base_impacts)++;
  }
  if (s.ball_ball_impacts > 0) s.ball_ball_mean_speed = sum_between / static_cast<double>(s.ball_ball_impacts);
  s.impacts = static_cast<long>(counted.size());
  if (s.impacts == 0) return s;
  const ImpactClassFigures f = impact_figures(counted);
  s.mean_speed = f.mean_speed, s.speed_spread = f.speed_spread;
  s.mean_restitution = f.mean_restitution, s.restitution_spread = f.restitution_spread;
  s.mean_dissipated = f.mean_dissipated, s.mean_powder_dissipated = f.mean_powder_dissipated;
  s.mean_tangential_dissipated = f.mean_tangential_dissipated, s.mean_trapped_grains = f.mean_trapped_grains;
  return s;
}

std::vector<double> grain_doses(const std::vector<double>& shares) {
  std::vector<double> dose(shares.size() / 3);
  for (size_t i = 0; i < dose.size(); ++i) dose[i] = shares[3 * i] + shares[3 * i + 1] + shares[3 * i + 2];
  return dose;
}

DoseDistribution dose_distribution(const std::vector<double>& shares) { return distribution_of(grain_doses(shares)); }

double predicted_dose_ignition(const std::vector<double>& doses, const std::vector<double>& rates, double end_time,
                               double critical_dose, double max_dose) {
  if (!rates.empty() && rates.size() == doses.size()) {
    const size_t most = static_cast<size_t>(std::max_element(doses.begin(), doses.end()) - doses.begin());
    if (rates[most] > 0) return end_time + std::max(0.0, critical_dose - doses[most]) / rates[most];
    return -1;
  }
  return max_dose > 0 ? end_time * critical_dose / max_dose : -1;
}

DoseDistribution distribution_of(std::vector<double> dose) {
  DoseDistribution d;
  d.grains = static_cast<int>(dose.size());
  if (dose.empty()) return d;
  double sum = 0;
  for (double x : dose) sum += x;
  d.mean = sum / dose.size();
  double squares = 0;
  for (double x : dose) squares += (x - d.mean) * (x - d.mean);
  d.variation = d.mean > 0 ? std::sqrt(squares / dose.size()) / d.mean : 0;
  std::sort(dose.begin(), dose.end());
  // The value below which a fraction q of the grains lie (the nearest rank).
  auto quantile = [&](double q) {
    const size_t rank = static_cast<size_t>(std::ceil(q * dose.size()));
    return dose[std::min(dose.size() - 1, rank > 0 ? rank - 1 : 0)];
  };
  d.median = quantile(0.5);
  d.p90 = quantile(0.9);
  d.p99 = quantile(0.99);
  d.max = dose.back();
  return d;
}

std::vector<double> vial_reversals(const VialMotion& motion, double begin, double end, double resolution) {
  std::vector<double> out;
  double t0 = begin, v0 = motion.at(begin).axial_velocity();
  for (double t1 = begin + resolution; t0 < end; t1 += resolution) {
    t1 = std::min(t1, end);
    const double v1 = motion.at(t1).axial_velocity();
    if ((v0 < 0) != (v1 < 0)) {  // bisect the sign change
      double a = t0, b = t1, va = v0;
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (a + b), vm = motion.at(m).axial_velocity();
        if ((vm < 0) == (va < 0))
          a = m, va = vm;
        else
          b = m;
      }
      out.push_back(0.5 * (a + b));
    }
    t0 = t1;
    v0 = v1;
    if (t1 >= end) break;
  }
  return out;
}

ReactionFigures reaction_figures(const std::vector<double>& ignition_time, double frequency) {
  ReactionFigures f;
  f.particles = static_cast<int>(ignition_time.size());
  std::vector<double> times;
  for (double t : ignition_time)
    if (t >= 0) times.push_back(t);
  std::sort(times.begin(), times.end());
  f.ignited = static_cast<int>(times.size());
  if (times.empty()) return f;
  f.first_ignition = times.front();
  auto reach = [&](double fraction) {
    const auto needed = static_cast<size_t>(std::ceil(fraction * f.particles));
    return needed >= 1 && needed <= times.size() ? times[needed - 1] - f.first_ignition : -1.0;
  };
  f.time_to_50 = reach(0.5);
  f.time_to_95 = reach(0.95);
  if (f.time_to_95 >= 0) f.cycles_to_95 = f.time_to_95 * frequency;
  return f;
}

std::vector<int> ignited_by(const std::vector<double>& ignition_time, const std::vector<double>& times) {
  std::vector<double> sorted;
  for (double t : ignition_time)
    if (t >= 0) sorted.push_back(t);
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> out;
  out.reserve(times.size());
  for (double t : times)
    out.push_back(static_cast<int>(std::upper_bound(sorted.begin(), sorted.end(), t + 1e-12) - sorted.begin()));
  return out;
}

std::vector<double> reaction_sample_times(const RunConfig& config, double end_time) {
  const double dt = config.run.time_step;
  const long every = std::max(1L, static_cast<long>(std::llround(config.output.reaction_interval / dt)));
  const long last = static_cast<long>(std::llround(end_time / dt));
  const long first = std::max(0L, static_cast<long>(std::llround(config.reaction.ignition_start_time / dt)) - every);
  std::vector<double> times;
  for (long k = first; k <= last; k += every) times.push_back(k * dt);
  return times;
}

double ignition_peak_fraction(const RunConfig& config, const std::vector<double>& ignition_time,
                              const std::vector<double>& reversals, double end_time) {
  const std::vector<double> times = reaction_sample_times(config, end_time);
  const std::vector<int> reacting = ignited_by(ignition_time, times);
  std::vector<double> fresh(times.size());
  for (size_t k = 0; k < times.size(); ++k) fresh[k] = reacting[k] - (k ? reacting[k - 1] : 0);
  return ignition_peaks(times, fresh, reversals, 1.0 / config.motion.frequency).fraction_after_reversal;
}

}  // namespace millfire
