#pragma once
// The calibration and validation table of docs/model.md section 9: each target, the paper's
// value, the band the default config must hit, and what millfire gives over the seeds
// the report has (mean and range). A target passes when the mean over the seeds lies in
// the band (and, for the ignition peaks, the fraction of peaks after a reversal is at
// least `band_low`: chance gives 0.5).
#include <map>
#include <string>
#include <vector>

namespace millfire {

// One run's figures; NaN where the run does not have it.
struct SeedFigures {
  std::string label;  // "run (seed 1)", "sweep seed 3", ...
  double time_to_steady_flow = 0, restitution = 0, impact_speed = 0, time_to_95 = 0, cycles_to_95 = 0,
         ignition_peak_fraction = 0;
};

struct CalibrationRow {
  std::string id;  // steady_flow, restitution, impact_speed, time_to_95, cycles_to_95, ignition_peaks
  std::string target, paper, unit;
  double band_low = 0, band_high = 0;
  int seeds = 0, seeds_total = 0;             // with a value / all
  double mean = 0, sd = 0, min = 0, max = 0;  // NaN without any value (sd: over the seeds, n - 1)
  bool pass = false;
  std::string note;  // what was tried, for a miss
};

// notes: id -> text (from the notes file); a miss without one gets a generic line.
std::vector<CalibrationRow> calibration_table(const std::vector<SeedFigures>& seeds,
                                              const std::map<std::string, std::string>& notes);

// "id: text" lines ('#' comments and blank lines skipped).
std::map<std::string, std::string> parse_notes(const std::string& text);

std::string calibration_markdown(const std::vector<CalibrationRow>& rows);
std::string calibration_html(const std::vector<CalibrationRow>& rows);
std::string calibration_text(const std::vector<CalibrationRow>& rows);  // for stdout
std::string value_cell(const CalibrationRow& row);

}  // namespace millfire
