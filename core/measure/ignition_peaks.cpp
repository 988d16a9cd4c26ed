#include "measure/ignition_peaks.hpp"

#include <algorithm>
#include <cmath>

namespace millfire {

IgnitionPeakAnalysis ignition_peaks(const std::vector<double>& t, const std::vector<double>& fresh,
                                    const std::vector<double>& reversals, double period, double smoothing,
                                    double min_height) {
  IgnitionPeakAnalysis a;
  a.fraction_after_reversal = NAN;
  const size_t n = std::min(t.size(), fresh.size());
  if (n < 2) return a;
  const double dt = (t[n - 1] - t[0]) / (n - 1);
  const long half = std::max(0L, std::lround(0.5 * smoothing / dt));
  a.smoothed_rate.assign(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    double sum = 0;
    long count = 0;
    for (long j = static_cast<long>(i) - half; j <= static_cast<long>(i) + half; ++j)
      if (j >= 0 && j < static_cast<long>(n)) sum += std::isfinite(fresh[j]) ? fresh[j] : 0, ++count;
    a.smoothed_rate[i] = sum / (count * dt);
  }
  const double top = *std::max_element(a.smoothed_rate.begin(), a.smoothed_rate.end());
  if (!(top > 0)) return a;
  const long window = std::max(1L, std::lround(period / 8 / dt));
  std::vector<double> rev = reversals;
  std::sort(rev.begin(), rev.end());
  const double spacing = rev.size() >= 2 ? rev[1] - rev[0] : period / 2;
  int after = 0;
  for (size_t i = 0; i < n; ++i) {
    const double r = a.smoothed_rate[i];
    if (r < min_height * top) continue;
    bool is_peak = true;  // ties: the first sample of a plateau is the peak
    for (long j = static_cast<long>(i) - window; j <= static_cast<long>(i) + window && is_peak; ++j) {
      if (j < 0 || j >= static_cast<long>(n) || j == static_cast<long>(i)) continue;
      is_peak = j < static_cast<long>(i) ? a.smoothed_rate[j] < r : a.smoothed_rate[j] <= r;
    }
    if (!is_peak) continue;
    IgnitionPeak p;
    p.time = t[i];
    p.rate = r;
    p.quarter_period = period / 4;
    if (rev.empty()) continue;
    double before = rev.front();
    while (before > p.time) before -= spacing;  // reversals before the listed ones
    for (double x : rev)
      if (x <= p.time) before = x;
    p.reversal = before;
    after += p.after_reversal() ? 1 : 0;
    a.peaks.push_back(p);
  }
  if (!a.peaks.empty()) a.fraction_after_reversal = static_cast<double>(after) / a.peaks.size();
  return a;
}

}  // namespace millfire
