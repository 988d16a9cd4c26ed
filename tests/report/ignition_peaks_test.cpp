// "Ignition peaks after vial reversals": peaks found and timed against the reversals.
#include "measure/ignition_peaks.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace millfire {
namespace {

// New ignitions per 50 us row: a Gaussian burst `lag` after every reversal.
void bursts(double lag, std::vector<double>& t, std::vector<double>& fresh, std::vector<double>& reversals, double T) {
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

// The quarter period closes the window: peaks 1 us inside it follow their reversals, peaks
// 1 us beyond it do not. Each burst is centred on a row, so that the smoothed rate peaks
// on that row.
TEST(IgnitionPeaks, AQuarterPeriodAfterTheReversalIsTheEdge) {
  const double T = 1 / 14.58, h = 5e-5;
  for (const double offset : {-1e-6, 1e-6}) {
    std::vector<long> centre;
    std::vector<double> t, fresh, rev;
    for (int k = 0; k < 6; ++k) centre.push_back(std::lround((0.2 + T / 4 + k * T / 2) / h));
    for (long c : centre) rev.push_back(c * h - T / 4 - offset);
    for (long i = std::lround(0.2 / h); i * h < 0.2 + 3.5 * T; ++i) {
      double f = 0;
      for (long c : centre) f += 40 * std::exp(-std::pow((i - c) * h / 1.5e-3, 2));
      t.push_back(i * h);
      fresh.push_back(f);
    }
    const auto a = ignition_peaks(t, fresh, rev, T);
    ASSERT_EQ(a.peaks.size(), 6u) << offset;
    for (size_t k = 0; k < a.peaks.size(); ++k) {
      EXPECT_EQ(a.peaks[k].time, centre[k] * h) << offset;
      EXPECT_NEAR(a.peaks[k].time - a.peaks[k].reversal, T / 4 + offset, 1e-12) << offset;
    }
    EXPECT_EQ(a.fraction_after_reversal, offset < 0 ? 1.0 : 0.0) << offset;
  }
  IgnitionPeak exactly;  // at the quarter period itself (exact in binary): it follows
  exactly.time = 0.5;
  exactly.reversal = 0.25;
  exactly.quarter_period = 0.25;
  EXPECT_TRUE(exactly.after_reversal());
}

TEST(IgnitionPeaks, NoIgnitionNoPeak) {
  const auto a = ignition_peaks({0, 1e-3, 2e-3}, {0, 0, 0}, {1e-3}, 0.07);
  EXPECT_TRUE(a.peaks.empty());
  EXPECT_TRUE(std::isnan(a.fraction_after_reversal));
}

}  // namespace
}  // namespace millfire
