// The impact means are taken over the steady flow's window: impacts that open at or after its
// start, at or above the speed threshold (core/measurements.hpp).
#include <gtest/gtest.h>

#include "measurements.hpp"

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

}  // namespace
}  // namespace millfire
