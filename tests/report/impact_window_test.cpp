// The impact means are taken over the steady flow's window: impacts that open at or after its
// start, at or above the speed threshold (core/measure/measurements.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "measure/measurements.hpp"

namespace millfire {
namespace {

ImpactEvent event(double time_in, double speed_in, double speed_out, Wall wall) {
  ImpactEvent e;
  e.time_in = time_in;
  e.time_out = time_in + 5e-5;
  e.normal_speed_in = speed_in;
  e.normal_speed_out = speed_out;
  e.wall = static_cast<int>(wall);
  return e;
}

TEST(ImpactStatistics, CountsTheImpactsOfTheWindowAboveTheThreshold) {
  const std::vector<ImpactEvent> events{event(0.2, 5.0, 2.5, Wall::base_minus_x), event(0.6, 4.0, 2.0, Wall::side),
                                        event(0.7, 0.1, 0.05, Wall::base_plus_x),
                                        event(0.9, 6.0, 3.6, Wall::base_plus_x)};
  const ImpactStatistics s = impact_statistics(events, 0.55, 0.5);
  EXPECT_EQ(s.impacts, 2);
  EXPECT_EQ(s.side_impacts, 1);
  EXPECT_EQ(s.base_impacts, 1);
  EXPECT_DOUBLE_EQ(s.mean_speed, 5.0);
  EXPECT_DOUBLE_EQ(s.mean_restitution, 0.55);
  EXPECT_DOUBLE_EQ(s.speed_spread, 1.0);
  EXPECT_EQ(impact_statistics(events, 0.0, 0.5).impacts, 3);
  EXPECT_EQ(impact_statistics(events, 1.0, 0.5).impacts, 0);
}

// An impact between two balls is no impact on the vial: counted apart, with its own mean
// (relative) speed, and out of the vial's means.
TEST(ImpactStatistics, ImpactsBetweenBallsAreCountedApartFromTheVials) {
  std::vector<ImpactEvent> events{event(0.6, 4.0, 2.0, Wall::side), event(0.7, 3.0, 0.3, Wall::side),
                                  event(0.8, 1.0, 0.5, Wall::side), event(0.1, 8.0, 4.0, Wall::side)};
  for (size_t k = 1; k < events.size(); ++k) events[k].wall = -1, events[k].other_ball = 1;
  const ImpactStatistics s = impact_statistics(events, 0.55, 0.5);
  EXPECT_EQ(s.impacts, 1);
  EXPECT_EQ(s.side_impacts, 1);
  EXPECT_DOUBLE_EQ(s.mean_speed, 4.0);
  EXPECT_DOUBLE_EQ(s.mean_restitution, 0.5);
  EXPECT_EQ(s.ball_ball_impacts, 2);  // the one before the window is left out
  EXPECT_DOUBLE_EQ(s.ball_ball_mean_speed, 2.0);
}

// The window's edges count: an impact opening exactly at the steady flow's start, and one
// exactly at the threshold speed. The impacts before the start (faster, more elastic) move
// the means when counted, so the means over the window differ from those over all.
TEST(ImpactStatistics, ImpactsAtTheWindowsEdgesCountAndThoseBeforeItDoNot) {
  const double start = 0.7031, threshold = 0.5;
  const std::vector<ImpactEvent> events{
      event(0.1, 6.0, 5.4, Wall::base_minus_x),                              // before the start: e 0.9
      event(std::nextafter(start, 0.0), 7.0, 6.3, Wall::side),               // a hair before it
      event(start, 3.0, 1.5, Wall::base_plus_x),                             // at the start: e 0.5
      event(0.8, 4.0, 1.6, Wall::side),                                      // e 0.4
      event(0.9, threshold, 0.4, Wall::base_minus_x),                        // at the threshold: e 0.8
      event(0.95, std::nextafter(threshold, 0.0), 0.49, Wall::base_plus_x),  // a hair below it
      event(1.1, 5.0, 3.0, Wall::base_plus_x),                               // e 0.6
  };
  const ImpactStatistics s = impact_statistics(events, start, threshold);
  EXPECT_EQ(s.impacts, 4);
  EXPECT_EQ(s.side_impacts, 1);
  EXPECT_EQ(s.base_impacts, 3);
  // Speeds 3, 4, 0.5, 5: mean 3.125, sd sqrt(12.5625 - 3.125^2) = 1.672386.
  EXPECT_DOUBLE_EQ(s.mean_speed, 3.125);
  EXPECT_NEAR(s.speed_spread, std::sqrt(12.5625 - 3.125 * 3.125), 1e-12);
  // Restitutions 0.5, 0.4, 0.8, 0.6: mean 0.575, sd sqrt(0.3525 - 0.575^2) = 0.147902.
  EXPECT_NEAR(s.mean_restitution, 0.575, 1e-15);
  EXPECT_NEAR(s.restitution_spread, std::sqrt(0.3525 - 0.575 * 0.575), 1e-12);
  // Over every impact at or above the threshold, the two early ones included: 6 impacts,
  // mean speed 25.5 / 6 = 4.25, mean restitution 4.1 / 6.
  const ImpactStatistics all = impact_statistics(events, 0.0, threshold);
  EXPECT_EQ(all.impacts, 6);
  EXPECT_DOUBLE_EQ(all.mean_speed, 4.25);
  EXPECT_NEAR(all.mean_restitution, 4.1 / 6, 1e-15);
  // One impact spreads by nothing, three alike by the rounding of their mean (an ulp), for
  // any speeds (the mean of the squares less the square of the mean would leave up to 1e-8
  // of the mean).
  for (int k = 1; k <= 20; ++k) {
    const double in = 0.5 + 0.37 * k, out = in * (0.3 + 0.031 * k);
    const ImpactStatistics one = impact_statistics({event(0.8, in, out, Wall::side)}, start, threshold);
    EXPECT_EQ(one.impacts, 1);
    EXPECT_EQ(one.speed_spread, 0) << in;
    EXPECT_EQ(one.restitution_spread, 0) << out / in;
    const std::vector<ImpactEvent> three(3, event(0.8, in, out, Wall::side));
    const ImpactStatistics alike = impact_statistics(three, start, threshold);
    EXPECT_LE(alike.speed_spread, 1e-15 * in) << in;
    EXPECT_LE(alike.restitution_spread, 1e-15) << out / in;
  }
  EXPECT_EQ(impact_statistics({}, 0.0, threshold).impacts, 0);
  EXPECT_EQ(impact_statistics({}, 0.0, threshold).mean_speed, 0);
}

}  // namespace
}  // namespace millfire
