#include "steady_flow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../atomic_file.hpp"
#include "phase_histograms.hpp"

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

SteadyFlowAnalysis steady_flow_analysis(const std::vector<double>& times,
                                        const std::vector<std::vector<double>>& h, const SteadyFlowParams& p) {
  SteadyFlowAnalysis a;
  const size_t K = std::min(times.size(), h.size()), W = static_cast<size_t>(std::max(1, p.window));
  a.change.assign(K, NAN);
  a.distance.assign(K, NAN);
  for (size_t k = 1; k < K; ++k) a.change[k] = l1_distance(h[k], h[k - 1]);
  if (K < static_cast<size_t>(std::max(p.min_cycles, 2 * p.window))) return a;
  const size_t half = K / 2;
  const auto final_state = mean_of(h, half, K);
  for (size_t k = 0; k + W <= K; ++k) a.distance[k] = l1_distance(mean_of(h, k, k + W), final_state);
  a.limit = p.threshold;
  for (size_t k = half; k + W <= K; ++k) a.limit = std::max(a.limit, a.distance[k]);
  a.first_steady_cycle = static_cast<int>(K - W);
  for (size_t k = K - W + 1; k-- > 0;) {
    if (a.distance[k] > a.limit) break;
    a.first_steady_cycle = static_cast<int>(k);
  }
  a.time = times[a.first_steady_cycle];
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
  std::string header = "cycle,time_s,change_from_previous,distance_to_final,limit,steady";
  for (int b = 0; b < params_.bins; ++b) header += fmt::format(",bin{}", b);
  f.write(header + "\n");
  for (size_t k = 0; k < times_.size(); ++k) {
    std::string row = fmt::format("{},{:.7f},{:.6g},{:.6g},{:.6g},{}", k, times_[k], a.change[k], a.distance[k],
                                  a.limit, a.first_steady_cycle >= 0 && static_cast<int>(k) >= a.first_steady_cycle ? 1 : 0);
    for (double x : histograms_[k]) row += fmt::format(",{:.5g}", x);
    f.write(row + "\n");
  }
  f.commit();
  write_file_atomically(
      run_dir / "steady_flow.json",
      fmt::format("{{\n  \"time_to_steady_flow_s\": {:.7g},\n  \"determined\": {},\n  \"criterion\": \"{}-cycle "
                  "averages of the axial histogram at phase {:g} ({} bins) within the final state's band (L1 <= "
                  "{:.4g}) from then on; the final state is the mean over the second half of the run\",\n"
                  "  \"cycles_sampled\": {},\n  \"min_cycles\": {}\n}}\n",
                  a.time, a.time >= 0, params_.window, params_.phase, params_.bins, a.limit, times_.size(),
                  params_.min_cycles));
}

}  // namespace millfire
