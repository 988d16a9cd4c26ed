#include "measure/phase_histograms.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/atomic_file.hpp"
#include "io/text_fields.hpp"

namespace millfire {

std::vector<long> axial_histogram(const std::vector<double>& xyz, double half_length, int bins) {
  std::vector<long> counts(std::max(1, bins), 0);
  const double width = 2 * half_length / counts.size();
  for (size_t i = 0; i + 2 < xyz.size(); i += 3) {
    const long b = static_cast<long>(std::floor((xyz[i] + half_length) / width));
    ++counts[std::clamp<long>(b, 0, static_cast<long>(counts.size()) - 1)];
  }
  return counts;
}

int phase_index(double t, double period, const std::vector<double>& phases, double tolerance) {
  const double cycle = t / period, fraction = cycle - std::floor(cycle);
  for (size_t j = 0; j < phases.size(); ++j) {
    double d = fraction - phases[j];
    d -= std::round(d);  // around the cycle: 0.999 is 0.001 from phase 0
    if (std::abs(d) <= tolerance) return static_cast<int>(j);
  }
  return -1;
}

double next_phase_time(double t, double period, const std::vector<double>& phases) {
  const double cycle = std::floor(t / period);
  double best = INFINITY;
  for (int k = 0; k <= 1; ++k)
    for (double p : phases) {
      const double candidate = (cycle + k + p) * period;
      if (candidate >= t - 1e-12 * period && candidate < best) best = candidate;
    }
  return best;
}

PhaseHistograms::PhaseHistograms(const PhaseHistogramParams& params, double vial_length, double period,
                                 StrokeAxis stroke)
    : params_(params), half_length_(0.5 * vial_length), period_(period), stroke_(stroke),
      bins_(std::max(1, static_cast<int>(std::lround(vial_length / params.bin_width)))),
      next_(next_phase_time(std::max(0.0, params.start_time), period, params.phases)),
      counts_(params.phases.size(), std::vector<long>(bins_, 0)), samples_(params.phases.size(), 0),
      grains_(params.phases.size(), 0), stroke_sum_(params.phases.size(), 0.0) {}

void PhaseHistograms::observe(const HostState& state, const RigidKinematics& vial) {
  // The run lands on the first step at or after next_time(): at most one dt late.
  const int j = phase_index(state.time, period_, params_.phases, params_.phase_tolerance);
  if (j >= 0) {
    const auto h = axial_histogram(state.powder_position, half_length_, bins_);
    for (int b = 0; b < bins_; ++b) counts_[j][b] += h[b];
    ++samples_[j];
    grains_[j] += static_cast<long>(state.powder_position.size() / 3);
    stroke_sum_[j] += stroke_.stroke_position(vial);
  }
  next_ = next_phase_time(std::max(state.time, next_) + 1e-9 * period_, period_, params_.phases);
}

std::vector<double> PhaseHistograms::fractions(int phase) const {
  std::vector<double> f(bins_, 0.0);
  if (grains_[phase] == 0) return f;
  for (int b = 0; b < bins_; ++b) f[b] = static_cast<double>(counts_[phase][b]) / grains_[phase];
  return f;
}

double PhaseHistograms::mean_stroke_position(int phase) const {
  return samples_[phase] ? stroke_sum_[phase] / samples_[phase] : NAN;
}

void PhaseHistograms::finish(const std::filesystem::path& run_dir) {
  AtomicFile f(run_dir / "axial_histograms.csv");
  f.write("phase,phase_time_s,cycles,vial_stroke_position_m,bin_low_m,bin_high_m,fraction\n");
  const double width = 2 * half_length_ / bins_;
  for (size_t j = 0; j < params_.phases.size(); ++j) {
    const auto frac = fractions(static_cast<int>(j));
    for (int b = 0; b < bins_; ++b)
      f.write(fmt::format("{:.4f},{:.7f},{},{},{:.7g},{:.7g},{}\n", params_.phases[j], params_.phases[j] * period_,
                          samples_[j], csv_value(mean_stroke_position(static_cast<int>(j))), -half_length_ + b * width,
                          -half_length_ + (b + 1) * width, csv_value(frac[b])));
  }
  f.commit();
}

}  // namespace millfire
