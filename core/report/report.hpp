#pragma once
// `millfire report RUN_DIR`: the paper's figures (1, 3, 4), the ball's impact statistics,
// camera frames, and the calibration table of docs/model.md section 9, as report.html
// (self-contained) and report.md in the run directory; the table also on stdout.
#include <filesystem>
#include <string>

namespace millfire {

struct ReportOptions {
  std::filesystem::path seeds_dir;   // a `millfire sweep --out` directory: its sweep_runs.csv adds seeds
  std::string sweep_value;           // the value of the sweep's --param to take (needed if it has several)
  std::filesystem::path notes_file;  // "target_id: what was tried" lines; default RUN_DIR/report_notes.txt
  std::string gnuplot = "gnuplot";   // program (on the PATH or a path)
  bool print_table = true;           // the calibration table to stdout
};

// 0: page and every figure written; 1: page written but gnuplot missing or failing (one
// line on stderr says which); 2: not a run directory or unusable input (one line on stderr).
int run_report(const std::filesystem::path& run_dir, const ReportOptions& options);

}  // namespace millfire
