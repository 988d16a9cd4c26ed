#pragma once
// The report's figures, drawn by gnuplot from a generated script (run_dir/report/figures.gp,
// data inline, so it can be rerun by hand): Fig. 1 (pyrometers), Fig. 3 (axial
// histograms), Fig. 4 (reaction and reversals), the ball's impact speeds and restitution,
// and the steady-flow criterion.
#include <string>
#include <vector>

#include "measure/ignition_peaks.hpp"
#include "report/run_directory.hpp"

namespace millfire {

struct Figure {
  std::string id, title, caption;
  std::string file;  // relative to the run directory
  std::string note;  // why it is missing; empty when made
  bool made = false;
};

// The impacts counted by the run's own statistics: time_in >= the summary's impacts_from_s
// and normal speed in >= output.impact_speed_threshold.
struct CountedImpacts {
  std::vector<double> speed, restitution;
};
CountedImpacts counted_impacts(const RunDirectory& run);

// Full path of `program` on the PATH (or as given, if it has a '/'); empty if absent.
std::string find_program(const std::string& program);

// Writes the script and the PNGs into run.dir/report/. gnuplot_error: one line, empty on success.
std::vector<Figure> make_figures(const RunDirectory& run, const IgnitionPeakAnalysis& peaks, const std::string& gnuplot,
                                 std::string& gnuplot_error);

}  // namespace millfire
