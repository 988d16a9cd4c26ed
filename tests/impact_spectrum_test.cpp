// The impact-energy spectrum (core/measure/impact_spectrum.hpp): five logarithmic bins a
// decade, the counted impacts only (from the window's start, at the threshold speed or
// faster, with an energy), those on the vial apart from those between balls.
#include "measure/impact_spectrum.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace millfire::test {
namespace {

ImpactEvent impact(double time_in, double speed, double energy, int other_ball = -1) {
  ImpactEvent e;
  e.time_in = time_in;
  e.normal_speed_in = speed;
  e.dissipated = energy;
  e.other_ball = other_ball;
  return e;
}

TEST(ImpactSpectrum, BinsTheCountedImpactsEnergiesFiveADecade) {
  const std::vector<ImpactEvent> events = {
      impact(0.6, 4.0, 0.042),         // counted, on the vial
      impact(0.7, 3.0, 0.05),          // counted, the same bin (0.0398 .. 0.0631 J)
      impact(0.8, 2.0, 2e-4),          // counted, lower
      impact(0.9, 3.0, 0.03, 1),       // between balls
      impact(0.3, 4.0, 0.042),         // before the window
      impact(0.8, 0.2, 0.042),         // a rest: too slow
      impact(0.8, 4.0, std::nan("")),  // not accounted
      impact(0.8, 4.0, 50.0),          // beyond the last bin: in it
  };
  const auto bins = impact_spectrum(events, 0.5, 0.5);
  ASSERT_EQ(bins.size(), 50u);  // 1e-9 .. 10 J
  long wall = 0, ball = 0;
  for (const auto& b : bins) {
    EXPECT_NEAR(b.high / b.low, std::pow(10.0, 0.2), 1e-12);
    wall += b.wall_impacts, ball += b.ball_impacts;
    if (b.low <= 0.042 && 0.042 < b.high) {
      EXPECT_EQ(b.wall_impacts, 2);
      EXPECT_DOUBLE_EQ(b.wall_energy, 0.092);
    }
    if (b.low <= 0.03 && 0.03 < b.high) {
      EXPECT_EQ(b.ball_impacts, 1);
    }
  }
  EXPECT_EQ(wall, 4);
  EXPECT_EQ(ball, 1);
  EXPECT_EQ(bins.back().wall_impacts, 1);
  const std::string csv = impact_spectrum_csv(bins);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "energy_low_J,energy_high_J,ball_wall_impacts,ball_wall_energy_J,ball_ball_impacts,ball_ball_energy_J");
}

}  // namespace
}  // namespace millfire::test
