// The grains' dose distribution of the summary (core/measure/measurements.hpp): each
// grain's three shares summed, the mean, the spread, and the nearest-rank percentiles.
#include <gtest/gtest.h>

#include <vector>

#include "measure/measurements.hpp"

namespace millfire::test {
namespace {

TEST(DoseDistribution, SumsEachGrainsSharesAndTakesNearestRankPercentiles) {
  // 100 grains of doses 1, 2, ..., 100 J, split over the three partners.
  std::vector<double> shares;
  for (int k = 1; k <= 100; ++k) shares.insert(shares.end(), {0.5 * k, 0.25 * k, 0.25 * k});
  const DoseDistribution d = dose_distribution(shares);
  EXPECT_EQ(d.grains, 100);
  EXPECT_DOUBLE_EQ(d.mean, 50.5);
  EXPECT_DOUBLE_EQ(d.median, 50);
  EXPECT_DOUBLE_EQ(d.p90, 90);
  EXPECT_DOUBLE_EQ(d.p99, 99);
  EXPECT_DOUBLE_EQ(d.max, 100);
  EXPECT_NEAR(d.variation, 28.866070 / 50.5, 1e-6);  // the population sd of 1..100
}

TEST(DoseDistribution, AnEvenlyMilledPowderHasNoSpreadAndNoPowderNoneAtAll) {
  const DoseDistribution even = dose_distribution({1, 1, 1, 1, 1, 1});
  EXPECT_EQ(even.grains, 2);
  EXPECT_DOUBLE_EQ(even.mean, 3);
  EXPECT_EQ(even.variation, 0);
  const DoseDistribution none = dose_distribution({});
  EXPECT_EQ(none.grains, 0);
  EXPECT_EQ(none.mean, 0);
  EXPECT_EQ(dose_distribution({0, 0, 0}).variation, 0);
}

}  // namespace
}  // namespace millfire::test
