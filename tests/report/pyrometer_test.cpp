// Fig. 1's instruments: a grain at a known temperature in the spot is read back; nothing
// is read below an instrument's range, outside the spot, or where the vial moved the grain away.
#include <gtest/gtest.h>

#include <cmath>

#include "measure/pyrometers.hpp"

namespace millfire {
namespace {

HostState one_grain(double x, double temperature, double y = 0.5e-3) {
  HostState s;
  s.powder_position = {x, y, -10e-3};  // on the vial's floor, seen from above
  s.powder_radius = {0.3e-3};
  s.temperature = {temperature};
  return s;
}

PyrometerSpec low_range() { return PyrometerParams{}.instruments[0]; }   // 873-1873 K
PyrometerSpec high_range() { return PyrometerParams{}.instruments[1]; }  // 1273-2873 K

TEST(Planck, InversionsAreExact) {
  for (double T : {900.0, 1500.0, 2183.0, 2800.0}) {
    EXPECT_NEAR(brightness_temperature(planck_radiance(1e-6, T), 1e-6), T, 1e-6 * T);
    EXPECT_NEAR(ratio_temperature(planck_radiance(0.9e-6, T) / planck_radiance(1.05e-6, T), 0.9e-6, 1.05e-6), T,
                1e-6 * T);
  }
}

TEST(Pyrometer, OneGrainInTheSpotReadsItsTemperature) {
  const StrokeAxis at_rest;  // mean pose = lab frame
  const RigidKinematics vial;
  const Pyrometer low(low_range(), at_rest), high(high_range(), at_rest);
  // Ratio model: exact for one temperature (the fill of the spot and e cancel); the
  // documented error is the inversion's, 1e-6 T.
  EXPECT_NEAR(low.read(one_grain(0, 1500), vial).temperature, 1500, 0.01);
  EXPECT_NEAR(high.read(one_grain(0, 1500), vial).temperature, 1500, 0.01);
  EXPECT_NEAR(high.read(one_grain(0, 2183), vial).temperature, 2183, 0.01);
  EXPECT_EQ(low.read(one_grain(0, 1500), vial).hot_grains, 1);
  EXPECT_NEAR(low.read(one_grain(0, 1500), vial).fill, 0.3 * 0.3 / (5 * 5), 1e-12);
}

TEST(Pyrometer, ReadsNothingBelowOrAboveItsRange) {
  const StrokeAxis at_rest;
  const RigidKinematics vial;
  const Pyrometer low(low_range(), at_rest), high(high_range(), at_rest);
  EXPECT_TRUE(std::isnan(low.read(one_grain(0, 850), vial).temperature));
  EXPECT_TRUE(std::isnan(low.read(one_grain(0, 298), vial).temperature));
  EXPECT_TRUE(std::isnan(high.read(one_grain(0, 1200), vial).temperature));
  EXPECT_NEAR(low.read(one_grain(0, 1200), vial).temperature, 1200, 0.01);
  EXPECT_TRUE(std::isnan(low.read(one_grain(0, 2183), vial).temperature));  // above 1873 K
}

TEST(Pyrometer, TheVialMovesUnderAFixedSpot) {
  const StrokeAxis at_rest;
  const Pyrometer low(low_range(), at_rest);
  RigidKinematics moved;
  moved.position = Eigen::Vector3d(20e-3, 0, 0);                                  // vial shifted 20 mm along its axis
  EXPECT_TRUE(std::isnan(low.read(one_grain(0, 1500), moved).temperature));       // now 20 mm off the spot
  EXPECT_NEAR(low.read(one_grain(-20e-3, 1500), moved).temperature, 1500, 0.01);  // brought under it
  EXPECT_TRUE(std::isnan(low.read(one_grain(6e-3, 1500), RigidKinematics{}).temperature));  // beyond r = 5 mm
}

TEST(Pyrometer, TooLittleSignalIsNoReading) {
  PyrometerSpec spec = low_range();
  spec.spot_radius = 20e-3;  // one 0.6 mm grain fills 0.02 % of it
  const Pyrometer wide(spec, StrokeAxis{});
  // At 900 K its signal is below min_fill = 1 % of a spot filled at T_min = 873 K ...
  EXPECT_TRUE(std::isnan(wide.read(one_grain(0, 900), RigidKinematics{}).temperature));
  // ... at 1500 K it is 700 times brighter at 1.05 um, and read.
  EXPECT_NEAR(wide.read(one_grain(0, 1500), RigidKinematics{}).temperature, 1500, 0.01);
}

TEST(Pyrometer, SingleColourReadsTheGrainWhenItFillsTheSpot) {
  PyrometerSpec spec = low_range();
  spec.model = PyrometerModel::single;
  spec.spot_radius = 0.3e-3;  // the grain, centred, fills it
  EXPECT_NEAR(Pyrometer(spec, StrokeAxis{}).read(one_grain(0, 1500, 0), RigidKinematics{}).temperature, 1500, 0.01);
  spec.spot_radius = 3e-3;  // 1 % filled: a one-colour instrument reads the brightness temperature of 1 %
  const double low = brightness_temperature(0.01 * planck_radiance(spec.wavelength_1, 1500), spec.wavelength_1);
  EXPECT_NEAR(low, 1047, 2);
  EXPECT_NEAR(Pyrometer(spec, StrokeAxis{}).read(one_grain(0, 1500, 0), RigidKinematics{}).temperature, low, 0.01);
}

}  // namespace
}  // namespace millfire
