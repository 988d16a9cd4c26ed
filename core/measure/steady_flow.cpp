#include "steady_flow.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "../atomic_file.hpp"
#include "phase_histograms.hpp"

namespace millfire {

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

double steady_flow_time(const std::vector<SteadyFlowSample>& samples, int consecutive) {
  int run = 0;
  for (size_t k = 0; k < samples.size(); ++k) {
    run = samples[k].small() ? run + 1 : 0;
    // k - consecutive is the first sample of the run: the flow repeats itself from there.
    if (run >= consecutive) return samples[k - consecutive].time;
  }
  return -1;
}

SteadyFlow::SteadyFlow(const SteadyFlowParams& params, double vial_length, double period)
    : params_(params), half_length_(0.5 * vial_length), period_(period) {}

void SteadyFlow::observe(const HostState& state, const RigidKinematics&) {
  const long n = static_cast<long>(state.powder_position.size() / 3);
  const auto counts = axial_histogram(state.powder_position, half_length_, params_.bins);
  std::vector<double> h(counts.size(), 0.0);
  for (size_t b = 0; b < counts.size(); ++b) h[b] = n ? static_cast<double>(counts[b]) / n : 0.0;
  SteadyFlowSample s;
  s.time = state.time;
  if (!previous_.empty()) {
    s.change = l1_distance(h, previous_);
    s.limit = std::max(params_.threshold, params_.noise_factor * sampling_noise_l1(h, n));
  }
  samples_.push_back(s);
  previous_ = h;
  cycle_ = static_cast<long>(std::floor(state.time / period_ - params_.phase + 1e-6)) + 1;
}

void SteadyFlow::finish(const std::filesystem::path& run_dir) {
  AtomicFile f(run_dir / "steady_flow.csv");
  f.write("cycle,time_s,l1_change,limit,small\n");
  for (size_t k = 0; k < samples_.size(); ++k) {
    const auto& s = samples_[k];
    f.write(fmt::format("{},{:.7f},{:.6g},{:.6g},{}\n", k, s.time, s.change, s.limit, s.small() ? 1 : 0));
  }
  f.commit();
  const double t = time_to_steady_flow();
  write_file_atomically(run_dir / "steady_flow.json",
                        fmt::format("{{\n  \"time_to_steady_flow_s\": {:.7g},\n  \"criterion\": \"L1 change of the "
                                    "axial histogram at phase {:g}, {} bins, below max({:g}, {:g} x sampling noise) "
                                    "for {} consecutive cycles\",\n  \"cycles_sampled\": {}\n}}\n",
                                    t, params_.phase, params_.bins, params_.threshold, params_.noise_factor,
                                    params_.consecutive, samples_.size()));
}

}  // namespace millfire
