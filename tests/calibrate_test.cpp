// `millfire calibrate`: the bracket-and-bisect search on figures whose answer is known, and
// the command on the small case (core/run/calibrate.hpp).
#include "run/calibrate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cli_support.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

CalibrationSpec spec_for(double target, double low, double high, double tolerance, int max_evaluations = 8) {
  CalibrationSpec s;
  s.parameter = "key";
  s.figure = "mean_impact_speed_m_per_s";
  s.target = target;
  s.low = low;
  s.high = high;
  s.tolerance = tolerance;
  s.max_evaluations = max_evaluations;
  return s;
}

// A figure that follows the key exactly: f(x).
template <class F>
std::function<CalibrationStep(double)> exactly(F f) {
  return [f](double x) {
    CalibrationStep s;
    s.value = x;
    s.mean = f(x);
    s.seeds = s.seeds_total = 5;
    return s;
  };
}

// A figure linear in the key is found on the first value after the bracket's ends.
TEST(Calibrate, FindsALinearFigureInOneStepAfterTheBracket) {
  const auto r = search_to_target(spec_for(4.9, 10, 60, 0.05), exactly([](double x) { return 0.1 * x + 1.0; }));
  ASSERT_TRUE(r.reached) << r.verdict;
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.steps[0].value, 10);
  EXPECT_EQ(r.steps[1].value, 60);
  EXPECT_NEAR(r.steps[2].value, 39.0, 1e-9);
  EXPECT_NEAR(r.value, 39.0, 1e-9);
}

TEST(Calibrate, FindsAFallingFigureToo) {
  const auto r = search_to_target(spec_for(0.5, 0.2, 0.9, 0.01), exactly([](double x) { return 1.0 - x; }));
  ASSERT_TRUE(r.reached) << r.verdict;
  EXPECT_NEAR(r.value, 0.5, 0.01);
}

// A curved figure (x^2 on [0, 2], target 1 at x = 1): plain regula falsi would creep from one
// side; the Illinois correction crosses over and reaches 1 % in 6 values (0, 2, 0.5, 0.8,
// 1.032, 0.9965).
TEST(Calibrate, ACurvedFigureConvergesFromBothSides) {
  const auto r = search_to_target(spec_for(1.0, 0, 2, 0.01, 12), exactly([](double x) { return x * x; }));
  ASSERT_TRUE(r.reached) << r.verdict;
  EXPECT_NEAR(r.value, 1.0, 0.005);
  EXPECT_EQ(r.steps.size(), 6u);
  bool below = false, above = false;
  for (const auto& s : r.steps) {
    below |= s.value > 0 && s.value < 1;
    above |= s.value > 1 && s.value < 2;
  }
  EXPECT_TRUE(below && above) << "values tried on both sides of the root";
}

TEST(Calibrate, ABracketOnOneSideOfTheTargetSaysToWidenIt) {
  const auto r = search_to_target(spec_for(4.9, 10, 20, 0.05), exactly([](double x) { return 0.1 * x; }));
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.steps.size(), 2u);
  EXPECT_NE(r.verdict.find("both below the target"), std::string::npos) << r.verdict;
  EXPECT_NE(r.verdict.find("widen --bracket"), std::string::npos) << r.verdict;
}

// A figure that jumps over the target (4.0 below 39.3, 5.8 above) cannot be reached: the
// search stops after its evaluations with a bracket that still holds the jump.
TEST(Calibrate, StopsAfterItsEvaluationsWithTheNarrowedBracket) {
  const auto r =
      search_to_target(spec_for(4.9, 10, 60, 0.05, 6), exactly([](double x) { return x < 39.3 ? 4.0 : 5.8; }));
  EXPECT_FALSE(r.reached);
  EXPECT_EQ(r.steps.size(), 6u);
  EXPECT_NE(r.verdict.find("not reached in 6 evaluations"), std::string::npos) << r.verdict;
  const auto bracket = r.verdict.substr(r.verdict.find("the bracket is now ["));
  double low = 0, high = 0;
  ASSERT_EQ(std::sscanf(bracket.c_str(), "the bracket is now [%lf, %lf]", &low, &high), 2) << r.verdict;
  EXPECT_LT(low, 39.3);
  EXPECT_GT(high, 39.3);
  EXPECT_LT(high - low, 50.0 / 4) << "the bracket shrank by more than two halvings";
}

TEST(Calibrate, UnknownFigureOrBadBracketIsAOneLineError) {
  ScratchDir scratch;
  const std::string config = quoted(source_file("configs/small_test.toml"));
  const CommandResult figure =
      run_cli("calibrate " + config + " --param run.seed --target speed=4 --bracket 1,2", scratch.path());
  EXPECT_EQ(figure.exit_code, 2);
  EXPECT_NE(figure.err.find("--target speed: unknown figure; use one of mean_impact_speed_m_per_s"), std::string::npos)
      << figure.err;
  const CommandResult bracket =
      run_cli("calibrate " + config + " --param run.seed --target mean_restitution=0.5 --bracket 1", scratch.path());
  EXPECT_EQ(bracket.exit_code, 2);
  EXPECT_NE(bracket.err.find("--bracket 1: give two different numbers LOW,HIGH"), std::string::npos) << bracket.err;
}

// The small case's ball restitutes at 0.390 with an input of 0.3 and 0.709 with 0.7 (seeds 1
// and 2, 0.15 s): the line through them meets 0.55 at 0.50098, which gives 0.546, within
// 2 % of 0.55.
TEST(Calibrate, FindsTheBallRestitutionInputOfTheSmallCase) {
  ScratchDir scratch;
  const auto out = scratch.path() / "calibration";
  const CommandResult r =
      run_cli("calibrate " + quoted(source_file("configs/small_test.toml")) +
                  " --param contact.ball_vial.restitution --target mean_restitution=0.55 --bracket 0.3,0.7 --seeds 1-2"
                  " --max-runs 3 --until 0.15 --set output.steady_state_start_s=0 --set reaction.enabled=false --out " +
                  quoted(out.string()),
              scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string md = read_text(out / "calibration.md");
  EXPECT_NE(md.find("**Reached**: reached at 0.500979"), std::string::npos) << md;
  EXPECT_NE(read_text(out / "calibration.csv").find("\n0.5009791062,0.546"), std::string::npos);
}

}  // namespace
}  // namespace millfire::test
