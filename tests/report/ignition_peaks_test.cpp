// "Ignition peaks after vial reversals": peaks found and timed against the reversals.
#include <gtest/gtest.h>

#include <cmath>

#include "report/ignition_peaks.hpp"

namespace millfire {
namespace {

// New ignitions per 50 us row: a Gaussian burst `lag` after every reversal.
void bursts(double lag, std::vector<double>& t, std::vector<double>& fresh, std::vector<double>& reversals,
            double T) {
  t.clear();
  fresh.clear();
  reversals.clear();
  for (int k = 1; k <= 6; ++k) reversals.push_back(0.2 + (k - 0.5) * T / 2);
  for (double x = 0.2; x < 0.2 + 3.5 * T; x += 5e-5) {
    double f = 0;
    for (double r : reversals) f += 40 * std::exp(-std::pow((x - r - lag) / 1.5e-3, 2));
    t.push_back(x);
    fresh.push_back(std::round(f));
  }
}

TEST(IgnitionPeaks, BurstsJustAfterReversalsCount) {
  const double T = 1 / 14.58;
  std::vector<double> t, fresh, rev;
  bursts(T / 8, t, fresh, rev, T);
  const auto a = ignition_peaks(t, fresh, rev, T);
  EXPECT_GE(a.peaks.size(), 5u);
  EXPECT_DOUBLE_EQ(a.fraction_after_reversal, 1.0);
  for (const auto& p : a.peaks) EXPECT_NEAR(p.time - p.reversal, T / 8, 2e-4);
}

TEST(IgnitionPeaks, BurstsBeforeReversalsDoNot) {
  const double T = 1 / 14.58;
  std::vector<double> t, fresh, rev;
  bursts(3 * T / 8, t, fresh, rev, T);  // 3/8 after one = 1/8 before the next
  const auto a = ignition_peaks(t, fresh, rev, T);
  EXPECT_GE(a.peaks.size(), 5u);
  EXPECT_DOUBLE_EQ(a.fraction_after_reversal, 0.0);
}

TEST(IgnitionPeaks, NoIgnitionNoPeak) {
  const auto a = ignition_peaks({0, 1e-3, 2e-3}, {0, 0, 0}, {1e-3}, 0.07);
  EXPECT_TRUE(a.peaks.empty());
  EXPECT_TRUE(std::isnan(a.fraction_after_reversal));
}

}  // namespace
}  // namespace millfire
