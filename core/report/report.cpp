#include "report/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "io/run_marker.hpp"
#include "measure/ignition_peaks.hpp"
#include "measure/pyrometers.hpp"
#include "model/config.hpp"
#include "model/default_config.hpp"
#include "model/vial_motion.hpp"
#include "report/calibration.hpp"
#include "report/figures.hpp"
#include "report/impact_table.hpp"
#include "report/page.hpp"
#include "report/run_directory.hpp"

namespace millfire {
namespace fs = std::filesystem;
namespace {

double finite_or_nan(double x, bool valid = true) { return valid && std::isfinite(x) ? x : NAN; }
double reached(double x) { return x >= 0 ? x : NAN; }  // the run's -1 = not reached

double period_of(const RunConfig& c) {
  try {
    return make_vial_motion(c.motion)->period();
  } catch (const std::exception&) {
    return 1 / c.motion.frequency;
  }
}

SeedFigures run_figures(const RunDirectory& run, const IgnitionPeakAnalysis& peaks) {
  const std::string& s = run.summary_json;
  const bool impacts = json_number(s, "impacts_counted") > 0;
  SeedFigures f;
  f.label = fmt::format("run (seed {})", run.config.run.seed);
  f.time_to_steady_flow = reached(finite_or_nan(json_number(run.steady_flow_json, "time_to_steady_flow_s")));
  f.restitution = finite_or_nan(json_number(s, "mean_restitution"), impacts);
  f.impact_speed = finite_or_nan(json_number(s, "mean_impact_speed_m_per_s"), impacts);
  f.time_to_95 = reached(finite_or_nan(json_number(s, "time_to_95_s")));
  f.cycles_to_95 = reached(finite_or_nan(json_number(s, "cycles_to_95")));
  f.ignition_peak_fraction = peaks.fraction_after_reversal;
  return f;
}

// sweep_runs.csv rows of one value; the run's own seed is not counted twice.
std::vector<SeedFigures> sweep_figures(const fs::path& dir, const std::string& value, unsigned long long run_seed,
                                       std::vector<std::string>& notes) {
  const CsvTable t = read_csv(dir / "sweep_runs.csv");
  if (t.header.empty()) throw std::runtime_error(fmt::format("--seeds-dir {}: no sweep_runs.csv there", dir.string()));
  const auto values = t.text("value"), params = t.text("parameter");
  std::vector<std::string> distinct;
  for (const auto& v : values)
    if (std::find(distinct.begin(), distinct.end(), v) == distinct.end()) distinct.push_back(v);
  if (distinct.size() > 1 && value.empty())
    throw std::runtime_error(
        fmt::format("--seeds-dir {}: the sweep varies {} over {} values: choose one with "
                    "--sweep-value",
                    dir.string(), params.empty() ? "?" : params[0], distinct.size()));
  auto column = [&](const char* name) {
    auto x = t.numbers(name);
    x.resize(t.rows.size(), NAN);
    return x;
  };
  const auto seed = column("seed"), t95 = column("time_to_95_s"), c95 = column("cycles_to_95"),
             speed = column("mean_impact_speed_m_per_s"), e = column("mean_restitution"),
             steady = column("time_to_steady_flow_s"), peaks = column("ignition_peak_fraction");
  std::vector<SeedFigures> out;
  for (size_t i = 0; i < t.rows.size(); ++i) {
    if (!value.empty() && values[i] != value) continue;
    if (seed[i] == static_cast<double>(run_seed)) {
      notes.push_back(fmt::format("sweep seed {} is the run's own seed: counted once (the run's values)", run_seed));
      continue;
    }
    SeedFigures f;
    f.label = fmt::format("sweep seed {:.0f}", seed[i]);
    f.time_to_steady_flow = reached(steady[i]);
    f.restitution = e[i] > 0 ? e[i] : NAN;  // the sweep writes 0 without counted impacts
    f.impact_speed = speed[i] > 0 ? speed[i] : NAN;
    f.time_to_95 = reached(t95[i]);
    f.cycles_to_95 = reached(c95[i]);
    f.ignition_peak_fraction = peaks[i];
    out.push_back(f);
  }
  return out;
}

// The model's grains never cool, so the brightness rises to a plateau: proxies from the
// mean temperature of reaction.csv (95 % and 99 % of its final rise).
double mean_temperature_reaches(const RunDirectory& run, double fraction) {
  const auto t = run.reaction.numbers("time_s"), T = run.reaction.numbers("mean_temperature_K");
  if (T.empty()) return NAN;
  const double T0 = run.config.reaction.initial_temperature, rise = T.back() - T0;
  for (size_t i = 0; i < T.size(); ++i)
    if (rise > 0 && T[i] - T0 >= fraction * rise) return t[i];
  return NAN;
}

// With the heat the grains cool after burning: the time of the grains' mean temperature's
// peak after `ignition` (thermal.csv; reaction.csv's mean is the reaction's map alone), NaN
// where the peak is the last row: still rising.
double mean_temperature_peak(const RunDirectory& run, double ignition) {
  const auto t = run.thermal.numbers("time_s"), T = run.thermal.numbers("grain_mean_K");
  size_t best = T.size();
  for (size_t i = 0; i < T.size() && i < t.size(); ++i)
    if (t[i] >= ignition && (best == T.size() || T[i] > T[best])) best = i;
  return best + 1 < T.size() ? t[best] : NAN;
}

// The hotter pyrometer's peak and its last reading, with the heat.
std::string pyrometer_fall(const RunDirectory& run) {
  const PyrometerSpec hotter =
      PyrometerParams{}.instruments.back();  // 1273-2873 K (a copy: the params are a temporary)
  const std::string column = hotter.name + "_temperature_K";
  if (!run.pyrometers.has(column)) return "no reading";
  const auto t = run.pyrometers.numbers("time_s"), T = run.pyrometers.numbers(column);
  size_t peak = T.size(), last = T.size();
  for (size_t i = 0; i < T.size(); ++i)
    if (std::isfinite(T[i])) {
      if (peak == T.size() || T[i] > T[peak]) peak = i;
      last = i;
    }
  if (peak == T.size()) return "no reading";
  return fmt::format("{:.0f} K at {:.4f} s, {:.0f} K at {:.4f} s ({})", T[peak], t[peak], T[last], t[last],
                     hotter.name);
}

// With the heat: the most grains at or above 873 K in a thermal.csv row before `ignition`.
std::string glowing_before(const RunDirectory& run, double ignition) {
  const auto t = run.thermal.numbers("time_s"), n = run.thermal.numbers("grains_above_873K");
  if (t.empty() || n.size() != t.size()) return "no thermal.csv";
  double most = 0;
  for (size_t i = 0; i < t.size(); ++i)
    if (!(t[i] >= ignition)) most = std::max(most, n[i]);
  return fmt::format("{:.0f} at most (thermal.csv, every {:g} ms)", most, 1e3 * run.config.output.thermal_interval);
}

const CameraFrame* nearest(const CameraFrames& c, double t) {
  const CameraFrame* best = nullptr;
  for (const auto& f : c.frames)
    if (!best || std::abs(f.time - t) < std::abs(best->time - t)) best = &f;
  return best;
}

void add_frames(const RunDirectory& run, double ignition, double bright, double complete, ReportPage& page) {
  if (run.cameras.empty()) {
    page.frames_note =
        "No frames: the run has no frames/<camera>/ folders (the renderer was off, or not built: "
        "render.enabled = true and a build with MILLFIRE_ENABLE_RENDER give them).";
    return;
  }
  bool measured = false;
  for (const auto& c : run.cameras) {
    if (c.frames.empty()) continue;
    double t_bright = bright;
    const auto top = std::max_element(c.frames.begin(), c.frames.end(),
                                      [](const auto& a, const auto& b) { return a.brightness < b.brightness; });
    if (top->brightness >= 0) t_bright = top->time, measured = true;
    const std::pair<const char*, double> moments[] = {
        {"ignition", ignition}, {"maximum brightness", t_bright}, {"completion", complete}};
    for (const auto& [moment, t] : moments)
      if (std::isfinite(t))
        if (const CameraFrame* f = nearest(c, t)) page.frames.push_back({c.camera, moment, f->time, f->file});
  }
  page.frames_note =
      page.frames.empty()
          ? "Frame folders exist but hold no frame listed in a times.csv (or no ignition to show)."
          : fmt::format(
                "Frames nearest to the first ignition, the maximum brightness ({}) and the "
                "completion (mean temperature at 99 % of its final rise).",
                measured ? "brightest frame, from times.csv" : "proxy: mean temperature at 95 % of its final rise");
}

// "section.key = value" lines of a resolved config.
std::map<std::string, std::string> resolved_keys(const RunConfig& c) {
  std::map<std::string, std::string> keys;
  std::stringstream text(resolved_config_toml(c));
  std::string section;
  for (std::string line; std::getline(text, line);) {
    line.erase(0, line.find_first_not_of(" \t"));
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[')
      section = line;
    else if (const auto eq = line.find(" = "); eq != std::string::npos)
      keys[section + " " + line.substr(0, eq)] = line.substr(eq + 3);
  }
  return keys;
}

// Where the run's config departs from the paper's case (the embedded default config).
std::string differences_from_paper_case(const RunConfig& c) {
  std::string out;
  try {
    const auto paper = resolved_keys(parse_config(embedded_paper_case, "paper")), run = resolved_keys(c);
    for (const auto& [key, value] : run) {
      const auto p = paper.find(key);
      if (p == paper.end() || p->second != value)
        out += fmt::format("{}{} = {} (paper case: {})", out.empty() ? "" : "; ", key, value,
                           p == paper.end() ? "absent" : p->second);
    }
  } catch (const std::exception& e) {
    return std::string("could not compare: ") + e.what();
  }
  return out.empty() ? "none: this is the paper's case" : out;
}

std::string seconds(double t) { return std::isfinite(t) ? fmt::format("{:.4f} s", t) : std::string("not reached"); }

}  // namespace

int run_report(const fs::path& run_dir, const ReportOptions& options) {
  RunDirectory run;
  std::vector<SeedFigures> seeds;
  std::vector<std::string> seed_notes;
  try {
    // A link in the run would have the report read or write a file outside it.
    if (const auto links = links_within(run_dir); !links.empty())
      throw std::runtime_error(fmt::format("{}: {} is a symbolic link, and millfire makes none; remove it",
                                           run_dir.string(), links.front()));
    run = read_run_directory(run_dir);
  } catch (const std::exception& e) {
    fmt::print(stderr, "millfire report: {}\n", e.what());
    return 2;
  }
  const double period = period_of(run.config);
  const IgnitionPeakAnalysis peaks =
      ignition_peaks(run.reaction.numbers("time_s"), run.reaction.numbers("new_ignitions"),
                     run.reversals.numbers("reversal_time_s"), period);
  seeds.push_back(run_figures(run, peaks));
  if (!options.seeds_dir.empty()) {
    try {
      const auto more = sweep_figures(options.seeds_dir, options.sweep_value, run.config.run.seed, seed_notes);
      seeds.insert(seeds.end(), more.begin(), more.end());
    } catch (const std::exception& e) {
      fmt::print(stderr, "millfire report: {}\n", e.what());
      return 2;
    }
  }
  fs::path notes_file = options.notes_file.empty() ? run_dir / "report_notes.txt" : options.notes_file;
  if (!options.notes_file.empty() && !fs::exists(notes_file)) {
    fmt::print(stderr, "millfire report: --notes {}: file not found\n", notes_file.string());
    return 2;
  }
  ReportPage page;
  page.calibration = calibration_table(seeds, parse_notes(read_text(notes_file)));
  if (options.print_table)
    fmt::print("millfire report: {} ({} seed{})\n{}", run_dir.string(), seeds.size(), seeds.size() > 1 ? "s" : "",
               calibration_text(page.calibration));

  std::string gnuplot_error;
  page.figures = make_figures(run, peaks, options.gnuplot, gnuplot_error);

  const auto& s = run.summary_json;
  const double first = json_number(s, "first_ignition_s");
  const double ignition = first >= 0 ? first : NAN;
  const bool heat = run.config.thermal.enabled;
  const double bright = heat ? mean_temperature_peak(run, ignition) : mean_temperature_reaches(run, 0.95);
  const double complete = mean_temperature_reaches(run, 0.99);
  const std::string source = json_text(s, "config");
  page.title = "millfire report: " + (source.empty() ? run_dir.string() : source);
  std::string seed_list;
  for (const auto& f : seeds) seed_list += (seed_list.empty() ? "" : ", ") + f.label;
  page.facts = {
      {"run directory", run_dir.string()},
      {"config", source.empty() ? run.config.source : source},
      {"departures from the paper's case", differences_from_paper_case(run.config)},
      {"case", fmt::format("{} grains, {} ball(s), vial {:g} x {:g} mm, motion {} at {:g} Hz, stroke {:g} mm",
                           run.config.powder.count, run.config.balls.size(), 1e3 * run.config.vial.length,
                           1e3 * run.config.vial.diameter, run.config.motion.model, run.config.motion.frequency,
                           1e3 * run.config.motion.stroke_amplitude)},
      {"simulated", fmt::format("{:.4g} s (first ignition at {})", json_number(s, "end_time_s"), seconds(ignition))},
      {"seeds in the table", seed_list},
  };
  for (const auto& n : seed_notes) page.facts.emplace_back("note", n);
  page.problems = run.problems;
  double hottest = NAN;
  for (const auto& h : run.pyrometers.header)
    if (h.size() > 14 && h.compare(h.size() - 14, 14, "_temperature_K") == 0)
      for (double T : run.pyrometers.numbers(h))
        if (std::isfinite(T) && !(T <= hottest)) hottest = T;
  page.comparisons = {
      {heat ? "brightness peak after ignition (experiment: maximum brightness about 355 ms after ignition)"
            : "brightness plateau after ignition (experiment: maximum brightness about 355 ms after ignition)",
       std::isfinite(bright - ignition) ? fmt::format("{:.1f} ms ({})", 1e3 * (bright - ignition),
                                                      heat ? "the grains' mean temperature's peak, thermal.csv"
                                                           : "mean temperature at 95 % of its final rise")
       : heat                           ? "not reached: the mean temperature still rises at the run's end"
                                        : "not reached"},
      {"combustion complete after ignition (experiment: about 400 ms)",
       std::isfinite(complete - ignition)
           ? fmt::format("{:.1f} ms (mean temperature at 99 % of its final rise)", 1e3 * (complete - ignition))
           : "not reached"},
      {"hottest pyrometer reading (experiment: about 2183 K; adiabatic: 1991 K)",
       std::isfinite(hottest) ? fmt::format("{:.0f} K", hottest) : "no reading"},
  };
  if (heat) {
    page.comparisons.push_back(
        {"the hotter pyrometer's peak and its last reading (with the heat)", pyrometer_fall(run)});
    page.comparisons.push_back(
        {"grains at or above 873 K before the first ignition (experiment: small, isolated light spots)",
         glowing_before(run, ignition)});
  }
  if (!run.impacts.empty()) page.tables.push_back(impact_class_table(run));
  add_frames(run, ignition, bright, complete, page);
  write_report_page(run_dir, page);
  // The run's marker lists the report's files too: a run that replaces this one removes them.
  std::vector<std::string> written = {"report.html", "report.md"};
  for (const std::string& f : files_within(run_dir / "report")) written.push_back("report/" + f);
  record_in_run(run_dir, written);
  fmt::print("millfire report: {} and {}\n", (run_dir / "report.html").string(), (run_dir / "report.md").string());
  if (!run.problems.empty()) {
    fmt::print(stderr, "millfire report: {} is not a complete run: {}{}\n", run_dir.string(), run.problems.front(),
               run.problems.size() > 1 ? fmt::format(" (and {} more on the page)", run.problems.size() - 1) : "");
    return 1;
  }
  if (!gnuplot_error.empty()) {
    fmt::print(stderr, "millfire report: {}\n", gnuplot_error);
    return 1;
  }
  return 0;
}

}  // namespace millfire
