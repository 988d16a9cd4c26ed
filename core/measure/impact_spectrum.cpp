#include "measure/impact_spectrum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace millfire {
namespace {
constexpr int bins_per_decade = 5;
constexpr double lowest = 1e-9, highest = 10;  // J
}  // namespace

std::vector<ImpactSpectrumBin> impact_spectrum(const std::vector<ImpactEvent>& events, double from_time,
                                               double speed_threshold) {
  const int count = static_cast<int>(std::lround(bins_per_decade * std::log10(highest / lowest)));
  std::vector<ImpactSpectrumBin> bins(count);
  for (int k = 0; k < count; ++k) {
    bins[k].low = lowest * std::pow(10.0, static_cast<double>(k) / bins_per_decade);
    bins[k].high = lowest * std::pow(10.0, static_cast<double>(k + 1) / bins_per_decade);
  }
  for (const ImpactEvent& e : events) {
    if (e.time_in < from_time || e.normal_speed_in < speed_threshold || !(e.dissipated > 0)) continue;
    const int k =
        std::clamp(static_cast<int>(std::floor(bins_per_decade * std::log10(e.dissipated / lowest))), 0, count - 1);
    if (e.between_balls()) {
      ++bins[k].ball_impacts;
      bins[k].ball_energy += e.dissipated;
    } else {
      ++bins[k].wall_impacts;
      bins[k].wall_energy += e.dissipated;
    }
  }
  return bins;
}

std::string impact_spectrum_csv(const std::vector<ImpactSpectrumBin>& bins) {
  std::string out =
      "energy_low_J,energy_high_J,ball_wall_impacts,ball_wall_energy_J,ball_ball_impacts,ball_ball_energy_J\n";
  for (const ImpactSpectrumBin& b : bins)
    out += fmt::format("{:.4g},{:.4g},{},{:.6g},{},{:.6g}\n", b.low, b.high, b.wall_impacts, b.wall_energy,
                       b.ball_impacts, b.ball_energy);
  return out;
}

}  // namespace millfire
