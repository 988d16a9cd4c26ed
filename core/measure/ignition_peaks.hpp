#pragma once
// "Ignition peaks timed with the vial reversals" (paper, Fig. 4): peaks of the new-ignition
// rate, smoothed over `smoothing` (a centred moving average), each checked against the
// reversal that precedes it. A peak is a sample that is the largest within
// +-period/8 (so two reversals, half a period apart, can each have their own peak) and at
// least `min_height` of the highest one. It "follows a reversal" when it lies within a
// quarter period after it. Peaks placed at random would follow a reversal half the time.
#include <vector>

namespace millfire {

struct IgnitionPeak {
  double time = 0, rate = 0;  // s, new ignitions per s (smoothed)
  double reversal = 0;        // the preceding reversal, s
  bool after_reversal() const { return time - reversal <= quarter_period; }
  double quarter_period = 0;
};

struct IgnitionPeakAnalysis {
  std::vector<double> smoothed_rate;  // per input row, 1/s
  std::vector<IgnitionPeak> peaks;
  double fraction_after_reversal = 0;  // NaN if no peak
};

// times (s, equally spaced) and new ignitions per row (reaction.csv); reversal times (s).
// Reversals before the first one listed are extrapolated back by its spacing.
IgnitionPeakAnalysis ignition_peaks(const std::vector<double>& times, const std::vector<double>& new_ignitions,
                                    const std::vector<double>& reversals, double period, double smoothing = 1e-3,
                                    double min_height = 0.2);

}  // namespace millfire
