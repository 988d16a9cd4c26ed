// The steady-flow criterion: L1 distance, the sampling-noise floor, and the time it picks.
#include "measure/steady_flow.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "report/csv_table.hpp"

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

// Synthetic runs at the paper's 14.58 Hz, sampled once a cycle at phase 0.25: each cycle's
// histogram is that of 500 grains drawn from p(t) = (1 - f(t)) from + f(t) to, so that the
// scatter is about three times the sampling noise of the paper's 5000 grains, as the
// collective motion makes it.
struct Synthetic {
  std::vector<double> times;
  std::vector<std::vector<double>> h;
};
const std::vector<double> loose{0.30, 0.20, 0.10, 0.10, 0.10, 0.20}, settled{0.10, 0.15, 0.25, 0.25, 0.15, 0.10};
template <class Mix>
Synthetic synthetic_run(double duration, const Mix& f, unsigned seed, const std::vector<double>& from = loose,
                        const std::vector<double>& to = settled) {
  const double period = 1 / 14.58;
  std::mt19937_64 rng(seed);
  Synthetic s;
  for (double t = 0.25 * period; t < duration; t += period) {
    std::vector<double> p(from.size());
    for (size_t b = 0; b < p.size(); ++b) p[b] = (1 - f(t)) * from[b] + f(t) * to[b];
    std::discrete_distribution<int> pick(p.begin(), p.end());
    std::vector<double> h(p.size(), 0.0);
    for (int i = 0; i < 500; ++i) h[pick(rng)] += 1.0 / 500;
    s.times.push_back(t);
    s.h.push_back(h);
  }
  return s;
}

// A transient that relaxes slowly, then ends at 0.8 s: steady from the first cycle after.
TEST(SteadyFlow, AFlowSettlingAt08sOfA12sRunIsFoundThere) {
  const auto relaxing = [](double t) { return t < 0.8 ? 0.5 * t / 0.8 : 1.0; };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Synthetic s = synthetic_run(1.2, relaxing, seed);
    const SteadyFlowAnalysis a = steady_flow_analysis(s.times, s.h, SteadyFlowParams{});
    EXPECT_TRUE(a.judged);
    ASSERT_TRUE(a.reached) << "seed " << seed;
    EXPECT_NEAR(a.time, 0.8, 0.1) << "seed " << seed << ": within a cycle or so";
  }
}

// The powder migrates from one end of the vial to the other through the whole run: never
// steady. (A drift smaller than the scatter over the last six cycles cannot be told from
// none in a run this short.)
TEST(SteadyFlow, AFlowThatNeverSettlesIsNotReached) {
  const std::vector<double> at_one_end{0.5, 0.3, 0.1, 0.05, 0.03, 0.02}, at_the_other{0.02, 0.03, 0.05, 0.1, 0.3, 0.5};
  const auto migrating = [](double t) { return t / 1.2; };
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Synthetic s = synthetic_run(1.2, migrating, seed, at_one_end, at_the_other);
    const SteadyFlowAnalysis a = steady_flow_analysis(s.times, s.h, SteadyFlowParams{});
    EXPECT_TRUE(a.judged);
    EXPECT_FALSE(a.reached) << "seed " << seed << ": steady from " << a.time << " s";
    EXPECT_EQ(a.time, -1);
    EXPECT_GT(a.end_drift, 1) << "seed " << seed;
  }
}

TEST(SteadyFlow, AFlowSteadyFromTheStartIsSteadyAtTheFirstCycles) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Synthetic s = synthetic_run(
        1.2, [](double) { return 1.0; }, seed);
    const SteadyFlowAnalysis a = steady_flow_analysis(s.times, s.h, SteadyFlowParams{});
    ASSERT_TRUE(a.reached) << "seed " << seed;
    EXPECT_LT(a.time, 0.25) << "seed " << seed;
  }
}

TEST(SteadyFlow, TooFewCyclesGiveNoVerdict) {
  Synthetic s = synthetic_run(
      1.2, [](double) { return 1.0; }, 1);
  s.times.resize(7);
  s.h.resize(7);
  const SteadyFlowAnalysis a = steady_flow_analysis(s.times, s.h, SteadyFlowParams{});
  EXPECT_FALSE(a.judged);
  EXPECT_FALSE(a.reached);
  EXPECT_EQ(a.time, -1);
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

// Through the observer: 12 grains all in the first of the 12 bins for 4 cycles, then one
// in each bin for 16 more. The only change is at cycle 4, so every bin's scatter is
// (A_b - B_b)^2 / (2 * 19); the window from cycle k < 4 holds (4 - k) / 3 of the first
// state, and its Q is ((4 - k) / 3)^2 W 19 per bin: 76 in all for k = 3, above the
// chi-square point (43.9 for 11 degrees of freedom). Steady from cycle 4, its time in
// steady_flow.json.
TEST(SteadyFlow, AChangeAtOneCycleIsSteadyFromThatCycle) {
  const double T = 0.1, L = 20e-3;
  SteadyFlow flow(SteadyFlowParams{}, L, T);
  HostState s;
  for (int k = 0; k < 20; ++k) {
    s.powder_position.clear();
    for (int b = 0; b < 12; ++b)
      s.powder_position.insert(s.powder_position.end(), {k < 4 ? -0.475 * L : -0.5 * L + (b + 0.5) * L / 12, 0, 0});
    s.time = flow.next_time();
    flow.observe(s, RigidKinematics{});
  }
  const SteadyFlowAnalysis a = flow.analysis();
  ASSERT_TRUE(a.judged);
  ASSERT_TRUE(a.reached);
  EXPECT_EQ(a.first_steady_cycle, 4);
  EXPECT_DOUBLE_EQ(a.time, 4.25 * T);
  EXPECT_LT(a.end_drift, 1e-20);             // zero but for rounding: the last six cycles are identical
  EXPECT_DOUBLE_EQ(a.change[4], 22.0 / 12);  // L1 of all in one bin against one in each
  EXPECT_NEAR(a.distance[3], 22.0 / 36, 1e-12);
  EXPECT_NEAR(a.drift[2] / a.drift[3], 4, 1e-12);  // ((2/3) / (1/3))^2
  EXPECT_NEAR(a.drift[3] * 43.9, 76, 0.04 * 76);   // the chi-square point to Wilson-Hilferty's 4 %
  EXPECT_GT(a.drift[3], 1);
  for (int k = 4; k + 6 <= 20; ++k) EXPECT_LT(a.drift[k], 1e-20) << k;
  const auto dir = std::filesystem::temp_directory_path() / ("millfire_steady_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  flow.finish(dir);
  const std::string json = read_text(dir / "steady_flow.json");
  EXPECT_NEAR(json_number(json, "time_to_steady_flow_s"), 0.425, 1e-12) << json;
  EXPECT_NE(json.find("\"reached\": true"), std::string::npos) << json;
  EXPECT_EQ(json_number(json, "cycles_sampled"), 20);
  const CsvTable csv = read_csv(dir / "steady_flow.csv");
  EXPECT_EQ(csv.rows.size(), 20u);
  EXPECT_EQ(csv.header.size(), 7u + 12u);
  const auto steady = csv.numbers("steady");
  for (size_t k = 0; k < steady.size(); ++k) EXPECT_EQ(steady[k], k >= 4 ? 1 : 0) << k;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace millfire
