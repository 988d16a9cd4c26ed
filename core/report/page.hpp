#pragma once
// report.html (self-contained: figures embedded as base64 data URIs) and its Markdown
// twin report.md (figures by relative path), written into the run directory.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "report/calibration.hpp"
#include "report/figures.hpp"

namespace millfire {

struct FrameShot {
  std::string camera, moment;  // moment: "ignition", "maximum brightness", "completion"
  double time = 0;             // s, of the frame
  std::string file;            // relative to the run directory
};

// A table of text cells under a title, with a note on what it counts.
struct PageTable {
  std::string title, note;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportPage {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // the run: label, value
  std::vector<std::string> problems;                       // missing inputs
  std::vector<CalibrationRow> calibration;
  std::vector<std::pair<std::string, std::string>> comparisons;  // with the experiment, not graded
  std::vector<PageTable> tables;                                 // after the comparisons
  std::vector<Figure> figures;
  std::vector<FrameShot> frames;
  std::string frames_note;  // why there are none, or how they were chosen
};

std::string base64(const std::string& bytes);

// Every file the page shows must exist: figures not made and frames absent appear as notes.
void write_report_page(const std::filesystem::path& run_dir, const ReportPage& page);

}  // namespace millfire
