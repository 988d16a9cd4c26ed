#include "report/run_directory.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include "model/config.hpp"

namespace millfire {
namespace fs = std::filesystem;
namespace {

// times.csv: a column whose name has "time" (s), optionally "frame"/"file" (index or file
// name), "bright" (mean brightness) and "p99" (its 99th percentile); without a frame
// column row k is frame_k.
CameraFrames read_camera(const fs::path& run_dir, const fs::path& folder) {
  CameraFrames c;
  c.camera = folder.filename().string();
  const CsvTable t = read_csv(folder / "times.csv");
  std::string time_col, frame_col, bright_col, p99_col;
  for (const auto& h : t.header) {
    if (time_col.empty() && h.find("time") != std::string::npos) time_col = h;
    if (frame_col.empty() && (h.find("frame") != std::string::npos || h.find("file") != std::string::npos))
      frame_col = h;
    if (h.find("p99") != std::string::npos) {
      if (p99_col.empty()) p99_col = h;
    } else if (bright_col.empty() && h.find("bright") != std::string::npos) {
      bright_col = h;
    }
  }
  if (time_col.empty()) return c;
  const auto times = t.numbers(time_col);
  const auto names = t.text(frame_col);
  const auto bright = t.numbers(bright_col), p99 = t.numbers(p99_col);
  for (size_t k = 0; k < times.size(); ++k) {
    std::string name = fmt::format("frame_{:06d}.png", k);
    if (!names.empty() && !names[k].empty()) {
      char* end = nullptr;
      const long index = std::strtol(names[k].c_str(), &end, 10);
      name = *end == '\0' ? fmt::format("frame_{:06d}.png", index) : fs::path(names[k]).filename().string();
    }
    const fs::path file = folder / name;
    if (!std::isfinite(times[k]) || !fs::exists(file)) continue;
    c.frames.push_back({times[k], bright.empty() || !std::isfinite(bright[k]) ? -1 : bright[k],
                        p99.empty() || !std::isfinite(p99[k]) ? -1 : p99[k],
                        fs::relative(file, run_dir).generic_string()});
  }
  std::sort(c.frames.begin(), c.frames.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
  return c;
}

// What makes a table other than one millfire wrote whole: a header that is not a list of
// column names, a row of another width, a file that does not end its last line.
std::string damage_of(const fs::path& file, const CsvTable& t) {
  for (const std::string& name : t.header)
    if (name.empty() ||
        name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_") != std::string::npos)
      return "its first line is not a header of column names";
  for (size_t k = 0; k < t.rows.size(); ++k)
    if (t.rows[k].size() != t.header.size())
      return fmt::format("row {} has {} cells where the header has {}", k + 1, t.rows[k].size(), t.header.size());
  std::ifstream in(file, std::ios::binary | std::ios::ate);
  char last = '\n';
  if (in && in.tellg() > 0) {
    in.seekg(-1, std::ios::end);
    in.get(last);
  }
  return last == '\n' ? "" : "its last line is cut short";
}

}  // namespace

RunDirectory read_run_directory(const fs::path& dir) {
  RunDirectory r;
  r.dir = dir;
  const fs::path config = dir / "config.resolved.toml";
  if (!fs::exists(config))
    throw std::runtime_error(fmt::format("{} is not a run directory (no config.resolved.toml)", dir.string()));
  r.config = load_config_file(config.string());
  r.summary_json = read_text(dir / "summary.json");
  if (r.summary_json.empty())
    r.problems.push_back("summary.json is missing: the run did not complete");
  else if (r.summary_json.find("\"complete\": false") != std::string::npos)
    r.problems.push_back("the run stopped before its end: " + json_text(r.summary_json, "stopped"));
  else if (r.summary_json.find("\"complete\": true") == std::string::npos)
    r.problems.push_back("summary.json is damaged: it does not end with \"complete\": true");
  // reaction.csv and reversals.csv come with an ignition; a run without one has neither.
  const bool ignited = json_number(r.summary_json, "first_ignition_s") >= 0;
  auto csv = [&](const char* name, CsvTable& t, bool expected = true) {
    t = read_csv(dir / name);
    if (t.header.empty() && expected) r.problems.push_back(fmt::format("{} is missing", name));
    if (const std::string damage = damage_of(dir / name, t); !t.header.empty() && !damage.empty()) {
      r.problems.push_back(fmt::format("{} is damaged: {}", name, damage));
      t = CsvTable{};  // nothing of it is drawn
    }
  };
  csv("reaction.csv", r.reaction, ignited);
  csv("reversals.csv", r.reversals, ignited);
  csv("impacts.csv", r.impacts);
  csv("axial_histograms.csv", r.histograms);
  csv("pyrometers.csv", r.pyrometers);
  csv("thermal.csv", r.thermal, r.config.thermal.enabled);
  csv("steady_flow.csv", r.steady_flow);
  const bool accounted = r.config.output.dissipation_interval > 0;
  csv("dissipation.csv", r.dissipation, accounted);
  csv("impact_spectrum.csv", r.spectrum, accounted);
  csv("stress_spectrum.csv", r.stress_spectrum, accounted);
  CsvTable trajectory;  // not drawn, but part of the run: a report of a damaged one says so
  csv("trajectory.csv", trajectory, false);
  r.steady_flow_json = read_text(dir / "steady_flow.json");
  if (fs::is_directory(dir / "frames"))
    for (const auto& entry : fs::directory_iterator(dir / "frames"))
      if (entry.is_directory()) r.cameras.push_back(read_camera(dir, entry.path()));
  std::sort(r.cameras.begin(), r.cameras.end(), [](const auto& a, const auto& b) { return a.camera < b.camera; });
  return r;
}

}  // namespace millfire
