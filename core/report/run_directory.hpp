#pragma once
// A run directory as the report reads it back: the resolved config, summary.json, the
// CSV streams of the run and of its observers, and the camera frames if any.
#include <filesystem>
#include <string>
#include <vector>

#include "model/parameters.hpp"
#include "report/csv_table.hpp"

namespace millfire {

struct CameraFrame {
  double time = 0;             // s
  double brightness = -1;      // times.csv's (mean) brightness column if it has one, else -1
  double brightness_p99 = -1;  // its 99th-percentile column, else -1
  std::string file;            // relative to the run directory
};

struct CameraFrames {
  std::string camera;
  std::vector<CameraFrame> frames;  // in time order
};

struct RunDirectory {
  std::filesystem::path dir;
  RunConfig config;
  std::string summary_json;
  CsvTable reaction, reversals, impacts, histograms, pyrometers, steady_flow;
  // dissipation.csv, impact_spectrum.csv, stress_spectrum.csv: while the dissipation is accounted
  CsvTable dissipation, spectrum, stress_spectrum;
  CsvTable thermal;  // thermal.csv, with the heat on (else empty)
  std::string steady_flow_json;
  std::vector<CameraFrames> cameras;  // frames/<camera>/frame_NNNNNN.png + times.csv
  std::vector<std::string> problems;  // missing files, said on the page
};

// Throws std::runtime_error if `dir` holds no config.resolved.toml (not a run directory).
RunDirectory read_run_directory(const std::filesystem::path& dir);

}  // namespace millfire
