#pragma once
// `millfire calibrate`: the value of one config key that brings a run's figure (its mean
// over seeds) to a target, by bracketing and regula falsi over runs of the sweep's machinery.
// The figure must change monotonically with the key across the bracket; the noise of a
// five-seed mean sets how close the target can be reached (the tolerance).
#include <functional>
#include <string>
#include <vector>

#include "run/run.hpp"
#include "run/sweep.hpp"

namespace millfire {

// The figures a calibration can aim at, by the names summary.json gives them.
// Returns NaN for a run where the figure was not reached.
double figure_of(const RunSummary& s, const std::string& figure);
// The names figure_of knows, comma-separated (for messages).
std::string calibration_figures();

struct CalibrationSpec {
  std::string parameter;  // dotted key, e.g. motion.stroke_amplitude_mm
  std::string figure;     // e.g. mean_impact_speed_m_per_s
  double target = 0;
  double low = 0, high = 0;  // the bracket of the key's values
  double tolerance = 0;      // |figure - target| counted as reached
  int max_evaluations = 8;   // the bracket's two ends included
  std::vector<unsigned long long> seeds;
  std::vector<std::string> overrides;
};

struct CalibrationStep {
  double value = 0;         // the key's value
  double mean = 0, sd = 0;  // the figure over the seeds that reached it
  int seeds = 0, seeds_total = 0;
};

struct CalibrationResult {
  std::vector<CalibrationStep> steps;  // in the order evaluated
  bool reached = false;                // a step within the tolerance
  double value = 0;                    // the best step's value (closest to the target)
  std::string verdict;                 // one line: reached, or why not
};

// The search alone: evaluate(value) runs the seeds at that value.
CalibrationResult search_to_target(const CalibrationSpec& spec, const std::function<CalibrationStep(double)>& evaluate);

// The search over real runs (the sweep's runs, one value at a time); writes
// OUT/calibration.md and OUT/calibration.csv when options.out_dir is set.
CalibrationResult run_calibration(const std::string& config_text, const std::string& source,
                                  const CalibrationSpec& spec, const RunOptions& options);

std::string calibration_markdown(const CalibrationSpec& spec, const CalibrationResult& result);

}  // namespace millfire
