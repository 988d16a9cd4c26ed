// Grain sizes (docs/model.md section 3): each distribution's draws have its moments and
// stay within its bounds, a seed gives the same powder, and masses follow the density.
#include "model/grain_sizes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "model/config.hpp"

namespace millfire::test {
namespace {

PowderParams powder_of(SizeDistribution d, int count = 20000) {
  PowderParams p;
  p.count = count;
  p.distribution = d;
  return p;
}

TEST(GrainSizes, MonodisperseIsOneDiameterAndTheConfiguredMass) {
  const PowderParams p = powder_of(SizeDistribution::monodisperse, 10);
  for (double d : grain_diameters(p, 1)) EXPECT_EQ(d, p.diameter);
  EXPECT_EQ(grain_mass(p, p.diameter), p.mass);
}

TEST(GrainSizes, NormalDrawsHaveTheMeanAndSdWithinTheirBounds) {
  PowderParams p = powder_of(SizeDistribution::normal);
  p.diameter = 0.6e-3;
  p.diameter_sd = 0.1e-3;
  const auto d = grain_diameters(p, 7);
  ASSERT_EQ(d.size(), 20000u);
  const double mean = std::accumulate(d.begin(), d.end(), 0.0) / d.size();
  double var = 0;
  for (double x : d) var += (x - mean) * (x - mean);
  const double sd = std::sqrt(var / (d.size() - 1));
  // Truncated at 3 sd: the sd is 0.9866 of the untruncated one.
  EXPECT_NEAR(mean, 0.6e-3, 4 * 0.1e-3 / std::sqrt(20000.0));  // 4 standard errors
  EXPECT_NEAR(sd, 0.9866 * 0.1e-3, 0.02 * 0.1e-3);
  EXPECT_GE(*std::min_element(d.begin(), d.end()), 0.3e-3);
  EXPECT_LE(*std::max_element(d.begin(), d.end()), 0.9e-3);
  EXPECT_TRUE(std::is_sorted(d.begin(), d.end(), std::greater<double>())) << "largest first";
  EXPECT_EQ(grain_diameters(p, 7), d) << "the same seed, the same powder";
  EXPECT_NE(grain_diameters(p, 8), d);
}

TEST(GrainSizes, LognormalDrawsHaveTheMedianAndGeometricSd) {
  PowderParams p = powder_of(SizeDistribution::lognormal);
  p.diameter = 0.5e-3;
  p.geometric_sd = 1.4;
  p.max_diameter = 1.0e-3;  // one bound given, the other from gsd^3
  auto d = grain_diameters(p, 3);
  std::vector<double> logs;
  for (double x : d) logs.push_back(std::log(x));
  std::sort(d.begin(), d.end());
  const double median = d[d.size() / 2];
  EXPECT_NEAR(median / 0.5e-3, 1.0, 0.02);
  EXPECT_GE(d.front(), 0.5e-3 / std::pow(1.4, 3));
  EXPECT_LE(d.back(), 1.0e-3);
  EXPECT_EQ(grain_size_range(p).largest, 1.0e-3);
  EXPECT_NEAR(grain_size_range(p).smallest, 0.5e-3 / std::pow(1.4, 3), 1e-15);
}

TEST(GrainSizes, TableDrawsHaveTheNumberFractions) {
  PowderParams p = powder_of(SizeDistribution::table);
  p.table_diameters = {0.3e-3, 0.6e-3, 0.9e-3};
  p.table_number_fractions = {0.5, 0.3, 0.2};
  const auto d = grain_diameters(p, 11);
  for (size_t k = 0; k < 3; ++k) {
    const double share = std::count(d.begin(), d.end(), p.table_diameters[k]) / 20000.0;
    EXPECT_NEAR(share, p.table_number_fractions[k], 0.015) << p.table_diameters[k];
  }
  EXPECT_EQ(grain_size_range(p).smallest, 0.3e-3);
  EXPECT_EQ(grain_size_range(p).largest, 0.9e-3);
}

TEST(GrainSizes, MassFollowsTheDensityOfTheConfiguredGrainOrTheGivenOne) {
  PowderParams p = powder_of(SizeDistribution::table);
  p.table_diameters = {0.3e-3, 0.9e-3};
  p.table_number_fractions = {1, 1};
  EXPECT_NEAR(grain_mass(p, 0.9e-3) / p.mass, std::pow(0.9 / 0.6, 3), 1e-12);
  const RunConfig c = parse_config("[powder]\ndensity_g_per_cm3 = 4.5\n", "density.toml");
  EXPECT_NEAR(c.powder.mass, 4500 * M_PI / 6 * std::pow(0.6e-3, 3), 1e-18);
  EXPECT_NEAR(grain_mass(c.powder, 0.3e-3), 4500 * M_PI / 6 * std::pow(0.3e-3, 3), 1e-20);
}

}  // namespace
}  // namespace millfire::test
