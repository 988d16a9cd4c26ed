#include "measure/steady_flow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/atomic_file.hpp"
#include "io/text_fields.hpp"
#include "measure/phase_histograms.hpp"

namespace millfire {
namespace {

std::vector<double> mean_of(const std::vector<std::vector<double>>& h, size_t begin, size_t end) {
  std::vector<double> m(h.empty() ? 0 : h[0].size(), 0.0);
  for (size_t k = begin; k < end; ++k)
    for (size_t b = 0; b < m.size(); ++b) m[b] += h[k][b] / (end - begin);
  return m;
}

}  // namespace

double l1_distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) d += std::abs(a[i] - b[i]);
  return d;
}

double sampling_noise_l1(const std::vector<double>& p, long n) {
  if (n <= 0) return 0;
  double s = 0;
  for (double pb : p) s += std::sqrt(std::max(0.0, 2 * pb * (1 - pb) / n));
  return s * std::sqrt(2 / M_PI);
}

// The chi-square distribution's point exceeded with probability 1e-5, for `dof` degrees of
// freedom (Wilson-Hilferty; within 4 % of the exact point from 1 to 11 degrees of freedom).
double chi_square_point(int dof) {
  const double z = 4.2649, k = std::max(1, dof), c = 2.0 / (9.0 * k);
  return k * std::pow(1 - c + z * std::sqrt(c), 3);
}

SteadyFlowAnalysis steady_flow_analysis(const std::vector<double>& times, const std::vector<std::vector<double>>& h,
                                        const SteadyFlowParams& p) {
  SteadyFlowAnalysis a;
  const size_t K = std::min(times.size(), h.size()), W = static_cast<size_t>(std::max(1, p.window));
  a.change.assign(K, NAN);
  a.distance.assign(K, NAN);
  a.drift.assign(K, NAN);
  for (size_t k = 1; k < K; ++k) a.change[k] = l1_distance(h[k], h[k - 1]);
  if (K < std::max(static_cast<size_t>(p.min_cycles), 2 * W + 1)) return a;
  a.judged = true;
  const size_t bins = h[0].size();
  std::vector<double> scatter(bins, 0.0);  // s_b^2
  for (size_t k = 1; k < K; ++k)
    for (size_t b = 0; b < bins; ++b) scatter[b] += (h[k][b] - h[k - 1][b]) * (h[k][b] - h[k - 1][b]) / (2.0 * (K - 1));
  int used = 0;
  for (double s2 : scatter) used += s2 > 0;
  const double limit = chi_square_point(used - 1);
  // The slopes over the last 2W cycles.
  const size_t tail = K - 2 * W;
  double t_mean = 0, stt = 0;
  for (size_t k = tail; k < K; ++k) t_mean += times[k] / (2 * W);
  for (size_t k = tail; k < K; ++k) stt += (times[k] - t_mean) * (times[k] - t_mean);
  const auto tail_mean = mean_of(h, tail, K);
  double q_end = 0;
  for (size_t b = 0; b < bins; ++b) {
    if (!(scatter[b] > 0) || !(stt > 0)) continue;
    double sth = 0;
    for (size_t k = tail; k < K; ++k) sth += (times[k] - t_mean) * (h[k][b] - tail_mean[b]);
    const double slope = sth / stt;
    q_end += slope * slope * stt / scatter[b];
  }
  a.end_drift = q_end / limit;
  // Each window against the last one.
  const auto end = mean_of(h, K - W, K);
  std::vector<bool> agrees(K, false);
  for (size_t k = 0; k + 2 * W <= K; ++k) {
    const auto window = mean_of(h, k, k + W);
    double q = 0;
    for (size_t b = 0; b < bins; ++b)
      if (scatter[b] > 0) q += (window[b] - end[b]) * (window[b] - end[b]) / (2 * scatter[b] / W);
    a.distance[k] = l1_distance(window, end);
    a.drift[k] = q / limit;
    agrees[k] = a.drift[k] <= 1 || a.distance[k] <= p.threshold;
  }
  if (a.end_drift > 1 || !agrees[tail]) return a;  // still drifting at the end
  size_t first = tail;
  while (first > 0 && agrees[first - 1]) --first;
  a.reached = true;
  a.first_steady_cycle = static_cast<int>(first);
  a.time = times[first];
  return a;
}

SteadyFlow::SteadyFlow(const SteadyFlowParams& params, double vial_length, double period)
    : params_(params), half_length_(0.5 * vial_length), period_(period) {}

void SteadyFlow::observe(const HostState& state, const RigidKinematics&) {
  const long n = static_cast<long>(state.powder_position.size() / 3);
  const auto counts = axial_histogram(state.powder_position, half_length_, params_.bins);
  std::vector<double> h(counts.size(), 0.0);
  for (size_t b = 0; b < counts.size(); ++b) h[b] = n ? static_cast<double>(counts[b]) / n : 0.0;
  times_.push_back(state.time);
  histograms_.push_back(h);
  cycle_ = static_cast<long>(std::floor(state.time / period_ - params_.phase + 1e-6)) + 1;
}

void SteadyFlow::finish(const std::filesystem::path& run_dir) {
  const SteadyFlowAnalysis a = analysis();
  AtomicFile f(run_dir / "steady_flow.csv");
  std::string header = "cycle,time_s,change_from_previous,distance_to_end,drift,limit,steady";
  for (int b = 0; b < params_.bins; ++b) header += fmt::format(",bin{}", b);
  f.write(header + "\n");
  for (size_t k = 0; k < times_.size(); ++k) {
    std::string row =
        fmt::format("{},{:.7f},{},{},{},{},{}", k, times_[k], csv_value(a.change[k], "{:.6g}"),
                    csv_value(a.distance[k], "{:.6g}"), csv_value(a.drift[k], "{:.6g}"), csv_value(a.limit, "{:.6g}"),
                    a.first_steady_cycle >= 0 && static_cast<int>(k) >= a.first_steady_cycle ? 1 : 0);
    for (double x : histograms_[k]) row += "," + csv_value(x, "{:.5g}");
    f.write(row + "\n");
  }
  f.commit();
  write_file_atomically(
      run_dir / "steady_flow.json",
      fmt::format(
          "{{\n  \"time_to_steady_flow_s\": {},\n  \"determined\": {},\n  \"reached\": {},\n"
          "  \"end_drift\": {},\n  \"criterion\": \"no drift over the last {} cycles, and {}-cycle averages of the "
          "axial histogram at phase {:g} ({} bins) agree with the "
          "last {} cycles from then on: within the chi-square point (probability 1e-5) of the run's "
          "cycle-to-cycle scatter, or within {:g} in L1\",\n  \"cycles_sampled\": {},\n  \"min_cycles\": {}\n}}\n",
          json_value(a.time), a.judged, a.reached, json_value(a.end_drift, "{:.4g}"), 2 * params_.window,
          params_.window, params_.phase, params_.bins, params_.window, params_.threshold, times_.size(),
          params_.min_cycles));
}

}  // namespace millfire
