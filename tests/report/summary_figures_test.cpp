// The run summary's figures (core/measure/measurements.hpp, core/run/run.hpp) on inputs whose answers
// are known: the times to 50 % and 95 % ignited and the cycles to 95 % from the grains'
// ignition times, the reacting count per row of reaction.csv, the vial's reversals, and
// summary.json carrying each figure as the report reads it back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "measure/measurements.hpp"
#include "model/config.hpp"
#include "report/csv_table.hpp"
#include "run/run.hpp"
#include "test_paths.hpp"

namespace millfire {
namespace {

// n grains, listed out of time order; the k-th to ignite (k = 1..n) does so at
// 0.3 + 0.001 (k - 1)^2 / 2 s, so that no two gaps between ignitions are equal.
double kth(int k) { return 0.3 + 0.001 * (k - 1) * (k - 1) / 2.0; }
std::vector<double> grains(int n) {
  std::vector<double> t;
  for (int k = 1; k <= n; ++k) t.push_back(kth(k));
  std::reverse(t.begin(), t.end());
  std::swap(t[3], t[11]);
  return t;
}

TEST(ReactionFigures, TimesAreThoseOfTheGrainThatReachesTheFraction) {
  // 50 % of 20 = the 10th grain, 95 % = the 19th; from the first ignition (0.3 s).
  const ReactionFigures f = reaction_figures(grains(20), 14.58);
  EXPECT_EQ(f.particles, 20);
  EXPECT_EQ(f.ignited, 20);
  EXPECT_DOUBLE_EQ(f.first_ignition, 0.3);
  EXPECT_DOUBLE_EQ(f.time_to_50, kth(10) - 0.3);  // 0.0405 s
  EXPECT_DOUBLE_EQ(f.time_to_95, kth(19) - 0.3);  // 0.162 s
  EXPECT_NEAR(f.time_to_50, 0.0405, 1e-15);
  EXPECT_NEAR(f.time_to_95, 0.162, 1e-15);
  EXPECT_DOUBLE_EQ(f.cycles_to_95, (kth(19) - 0.3) * 14.58);
}

TEST(ReactionFigures, AFractionBetweenGrainsRoundsUpToTheNextGrain) {
  // 21 grains: 50 % is 10.5 grains, reached with the 11th; 95 % is 19.95, reached with the
  // 20th. No interpolation between ignitions: the count is a step function of time and
  // reaches the fraction exactly at an ignition.
  const std::vector<double> t = grains(21);
  const ReactionFigures f = reaction_figures(t, 10.0);
  EXPECT_EQ(f.particles, 21);
  EXPECT_DOUBLE_EQ(f.time_to_50, kth(11) - 0.3);
  EXPECT_DOUBLE_EQ(f.time_to_95, kth(20) - 0.3);
  EXPECT_DOUBLE_EQ(f.cycles_to_95, 10.0 * (kth(20) - 0.3));
  // The count the run's reaction.csv gives at those times agrees: below the fraction a
  // moment before, at or above it from then on.
  const auto n = ignited_by(t, {kth(11) - 1e-9, kth(11), kth(20) - 1e-9, kth(20)});
  EXPECT_EQ(n, (std::vector<int>{10, 11, 19, 20}));
  EXPECT_LT(n[0], 0.5 * 21);
  EXPECT_GE(n[1], 0.5 * 21);
  EXPECT_LT(n[2], 0.95 * 21);
  EXPECT_GE(n[3], 0.95 * 21);
  // 31 grains: 95 % is 29.45 grains, reached with the 30th (rounding to the nearest grain
  // would take the 29th, below 95 %).
  EXPECT_DOUBLE_EQ(reaction_figures(grains(31), 10.0).time_to_95, kth(30) - 0.3);
}

TEST(ReactionFigures, GrainsThatNeverIgniteCountInTheFractionButNotInTheTimes) {
  // 20 grains, two never ignite (-1): 95 % (19 grains) is never reached, 50 % is (the 10th).
  std::vector<double> t = grains(20);
  auto last = std::max_element(t.begin(), t.end());
  *last = -1;
  *std::max_element(t.begin(), t.end()) = -1;
  const ReactionFigures f = reaction_figures(t, 14.58);
  EXPECT_EQ(f.particles, 20);
  EXPECT_EQ(f.ignited, 18);
  EXPECT_DOUBLE_EQ(f.time_to_50, kth(10) - 0.3);
  EXPECT_EQ(f.time_to_95, -1);
  EXPECT_EQ(f.cycles_to_95, -1);
  // None ignited: nothing is reached, not even the first ignition.
  const ReactionFigures none = reaction_figures(std::vector<double>(5, -1.0), 14.58);
  EXPECT_EQ(none.ignited, 0);
  EXPECT_EQ(none.first_ignition, -1);
  EXPECT_EQ(none.time_to_50, -1);
  EXPECT_EQ(none.time_to_95, -1);
}

TEST(IgnitedBy, CountsTheGrainsIgnitedAtOrBeforeEachTime) {
  const std::vector<double> t{0.02, -1, 0.01, 0.03, 0.01, -1};
  EXPECT_EQ(ignited_by(t, {0.0, 0.01, 0.015, 0.02, 0.0299999, 0.03, 1.0}), (std::vector<int>{0, 2, 2, 3, 3, 4, 4}));
}

// Reversals: where the axial velocity changes sign. Harmonic and spex8000 strokes go as
// sin(w t), so they reverse at T/4 + k T/2.
void expect_reversals_at_quarter_periods(const VialMotion& motion, double begin, double end) {
  const double T = motion.period();
  std::vector<double> want;
  for (int k = 0; T / 4 + k * T / 2 <= end; ++k)
    if (T / 4 + k * T / 2 >= begin) want.push_back(T / 4 + k * T / 2);
  ASSERT_GE(want.size(), 3u);
  const auto got = vial_reversals(motion, begin, end, 1e-4);
  ASSERT_EQ(got.size(), want.size()) << motion.name();
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << motion.name() << " reversal " << i;
}

TEST(VialReversals, HarmonicAndSpex8000ReverseAtTheQuarterPeriods) {
  MotionParams harmonic;
  harmonic.model = "harmonic";
  harmonic.frequency = 14.58;
  harmonic.stroke_amplitude = 10e-3;
  expect_reversals_at_quarter_periods(*make_vial_motion(harmonic), 0.0123, 0.2);
  const RunConfig paper = load_config_file(test::source_file("configs/paper_case.toml"));
  ASSERT_EQ(paper.motion.model, "spex8000");
  expect_reversals_at_quarter_periods(*make_vial_motion(paper.motion), 0.3, 0.55);
}

// An axial velocity cos(w t) + 1/2 changes sign where cos(w t) = -1/2: at T/3 (+ to -) and
// 2T/3 (- to +) of each period, not symmetric about the half period.
class LopsidedMotion final : public VialMotion {
 public:
  RigidKinematics at(double t) const override {
    RigidKinematics k;
    k.velocity.x() = std::cos(2 * M_PI * t / period()) + 0.5;
    return k;
  }
  double period() const override { return 0.05; }
  std::string name() const override { return "lopsided"; }
};

TEST(VialReversals, ReversalsAnywhereInThePeriodAreFound) {
  const LopsidedMotion motion;
  const double T = motion.period();
  const auto got = vial_reversals(motion, 0.01, 0.1, 1e-4);
  const std::vector<double> want{T / 3, 2 * T / 3, T + T / 3, T + 2 * T / 3};
  ASSERT_EQ(got.size(), want.size());
  for (size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-12) << "reversal " << i;
  // Only those within [begin, end]: [0.02, 0.06] holds 2T/3 = 0.0333 alone.
  const auto inside = vial_reversals(motion, 0.02, 0.06, 1e-4);
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_NEAR(inside[0], 2 * T / 3, 1e-12);
}

// summary.json carries every figure of the run summary under the key the report reads,
// to the digits the report needs.
TEST(SummaryJson, CarriesEachFigureToTheReport) {
  const RunConfig config = load_config_file(test::source_file("configs/small_test.toml"));
  RunSummary s;
  s.particles = 21;
  s.end_time = 0.5;
  s.steady_flow_time = 0.2503;
  s.impacts_from = s.steady_flow_time;
  std::vector<ImpactEvent> events(3);
  events[0].time_in = 0.1, events[0].normal_speed_in = 8, events[0].normal_speed_out = 7;  // before the window
  events[1].time_in = 0.3, events[1].normal_speed_in = 4.5, events[1].normal_speed_out = 2.25;
  events[2].time_in = 0.4, events[2].normal_speed_in = 5.5, events[2].normal_speed_out = 3.3;
  s.impacts = impact_statistics(events, s.impacts_from, 0.5);
  const std::vector<double> t = grains(21);
  s.reaction = reaction_figures(t, config.motion.frequency);
  s.reversals = {0.31, 0.345};
  const std::string json = summary_json(config, s);
  EXPECT_EQ(json_number(json, "particles"), 21);
  EXPECT_EQ(json_number(json, "steady_flow_s"), 0.2503);
  EXPECT_EQ(json_number(json, "impacts_from_s"), 0.2503);
  EXPECT_EQ(json_number(json, "impacts_counted"), 2);
  EXPECT_EQ(json_number(json, "mean_impact_speed_m_per_s"), 5.0);
  EXPECT_NEAR(json_number(json, "mean_restitution"), 0.55, 1e-15);  // (0.5 + 0.6) / 2
  EXPECT_NEAR(json_number(json, "restitution_sd"), 0.05, 1e-6);
  EXPECT_EQ(json_number(json, "ignited"), 21);
  EXPECT_EQ(json_number(json, "first_ignition_s"), 0.3);
  EXPECT_NEAR(json_number(json, "time_to_50_s"), kth(11) - 0.3, 1e-12);
  EXPECT_NEAR(json_number(json, "time_to_95_s"), kth(20) - 0.3, 1e-12);
  EXPECT_NEAR(json_number(json, "cycles_to_95"), (kth(20) - 0.3) * 14.58, 1e-5);
  EXPECT_NE(json.find("\"vial_reversals_s\": [0.310000, 0.345000]"), std::string::npos) << json;
  // What the run did not reach is -1.
  RunSummary none;
  none.reaction = reaction_figures({-1.0, -1.0}, 14.58);
  const std::string empty = summary_json(config, none);
  EXPECT_EQ(json_number(empty, "steady_flow_s"), -1);
  EXPECT_EQ(json_number(empty, "time_to_95_s"), -1);
  EXPECT_EQ(json_number(empty, "cycles_to_95"), -1);
  EXPECT_EQ(json_number(empty, "impacts_counted"), 0);
}

}  // namespace
}  // namespace millfire
