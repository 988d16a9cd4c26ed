// The steady-flow criterion: L1 distance, the sampling-noise floor, and the time it picks.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "measure/steady_flow.hpp"

namespace millfire {
namespace {

TEST(SteadyFlow, L1DistanceOfNormalisedHistograms) {
  EXPECT_DOUBLE_EQ(l1_distance({0.5, 0.5, 0}, {0.5, 0.5, 0}), 0);
  EXPECT_DOUBLE_EQ(l1_distance({1, 0}, {0, 1}), 2);
  EXPECT_DOUBLE_EQ(l1_distance({0.5, 0.25, 0.25}, {0.25, 0.25, 0.5}), 0.5);
}

TEST(SteadyFlow, SamplingNoiseMatchesMonteCarlo) {
  const std::vector<double> p{0.1, 0.2, 0.3, 0.4};
  const long n = 1000;
  std::mt19937_64 rng(3);
  std::discrete_distribution<int> pick(p.begin(), p.end());
  double mean = 0;
  const int trials = 400;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> a(4, 0), b(4, 0);
    for (long i = 0; i < n; ++i) a[pick(rng)] += 1.0 / n, b[pick(rng)] += 1.0 / n;
    mean += l1_distance(a, b) / trials;
  }
  EXPECT_NEAR(sampling_noise_l1(p, n), mean, 0.05 * mean);
}

// Three transient cycles (all grains spread evenly), then a steady state that fluctuates
// between two distributions: steady from the first window of 4 cycles past the transient.
TEST(SteadyFlow, TimeIsTheFirstCycleFromWhichWindowsStayInTheFinalBand) {
  std::vector<double> times;
  std::vector<std::vector<double>> h;
  for (int k = 0; k < 20; ++k) {
    times.push_back(0.1 * k + 0.02);
    if (k < 3) h.push_back({0.25, 0.25, 0.25, 0.25});
    else h.push_back(k % 2 ? std::vector<double>{0.45, 0.05, 0.05, 0.45} : std::vector<double>{0.40, 0.05, 0.05, 0.50});
  }
  const SteadyFlowAnalysis a = steady_flow_analysis(times, h, SteadyFlowParams{});
  EXPECT_EQ(a.first_steady_cycle, 3);
  EXPECT_DOUBLE_EQ(a.time, 0.32);
  EXPECT_DOUBLE_EQ(a.limit, 0.05);  // the steady windows differ by less than the threshold
  EXPECT_NEAR(a.change[1], 0, 1e-15);
  EXPECT_NEAR(a.change[4], 0.1, 1e-12);
  // Too short a run has no verdict.
  times.resize(10);
  h.resize(10);
  EXPECT_EQ(steady_flow_analysis(times, h, SteadyFlowParams{}).time, -1);
}

TEST(SteadyFlow, ObserverSamplesOncePerCycleAtItsPhase) {
  const double T = 0.1;
  SteadyFlow flow(SteadyFlowParams{}, 20e-3, T);
  HostState s;
  s.powder_position = {-9e-3, 0, 0, 9e-3, 0, 0};
  for (int k = 0; k < 16; ++k) {
    EXPECT_NEAR(flow.next_time(), (k + 0.25) * T, 1e-12);
    s.time = flow.next_time() + 2e-6;
    flow.observe(s, RigidKinematics{});
  }
  ASSERT_EQ(flow.cycles(), 16u);
  const auto a = flow.analysis();
  EXPECT_TRUE(std::isnan(a.change[0]));
  EXPECT_DOUBLE_EQ(a.change[1], 0);
  EXPECT_NEAR(a.time, 0.25 * T + 2e-6, 1e-12);  // identical every cycle: steady at once
}

}  // namespace
}  // namespace millfire
