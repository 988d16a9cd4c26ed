#include "run/calibrate.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "io/atomic_file.hpp"
#include "io/run_marker.hpp"
#include "model/config.hpp"
#include "run/ensemble.hpp"

namespace millfire {
namespace {

struct Figure {
  const char* name;
  double (*of)(const RunSummary&);
};
double reached(double x) { return x >= 0 ? x : NAN; }
const Figure figures[] = {
    {"mean_impact_speed_m_per_s", [](const RunSummary& s) { return s.impacts.impacts ? s.impacts.mean_speed : NAN; }},
    {"mean_restitution", [](const RunSummary& s) { return s.impacts.impacts ? s.impacts.mean_restitution : NAN; }},
    {"time_to_95_s", [](const RunSummary& s) { return reached(s.reaction.time_to_95); }},
    {"cycles_to_95", [](const RunSummary& s) { return reached(s.reaction.cycles_to_95); }},
    {"steady_flow_s", [](const RunSummary& s) { return reached(s.steady_flow_time); }},
};

// The best step so far: the one closest to the target.
size_t closest(const std::vector<CalibrationStep>& steps, double target) {
  size_t best = 0;
  for (size_t k = 1; k < steps.size(); ++k)
    if (std::abs(steps[k].mean - target) < std::abs(steps[best].mean - target)) best = k;
  return best;
}

}  // namespace

double figure_of(const RunSummary& s, const std::string& figure) {
  for (const auto& f : figures)
    if (figure == f.name) return f.of(s);
  throw ConfigError("config error: --target " + figure + ": unknown figure; use one of " + calibration_figures());
}

std::string calibration_figures() {
  std::string list;
  for (const auto& f : figures) list += (list.empty() ? "" : ", ") + std::string(f.name);
  return list;
}

CalibrationResult search_to_target(const CalibrationSpec& spec,
                                   const std::function<CalibrationStep(double)>& evaluate) {
  CalibrationResult r;
  auto step = [&](double value) {
    r.steps.push_back(evaluate(value));
    return r.steps.back();
  };
  auto done = [&](const CalibrationStep& s) { return s.seeds > 0 && std::abs(s.mean - spec.target) <= spec.tolerance; };
  auto finish = [&](std::string verdict) {
    const size_t best = closest(r.steps, spec.target);
    r.value = r.steps[best].value;
    r.reached = done(r.steps[best]);
    r.verdict = std::move(verdict);
    return r;
  };
  CalibrationStep a = step(spec.low);
  if (done(a)) return finish(fmt::format("reached at the bracket's low end, {:g}", a.value));
  CalibrationStep b = step(spec.high);
  if (done(b)) return finish(fmt::format("reached at the bracket's high end, {:g}", b.value));
  if (a.seeds == 0 || b.seeds == 0)
    return finish(
        fmt::format("no seed reached the figure at {:g}: choose another --bracket", a.seeds == 0 ? a.value : b.value));
  if ((a.mean - spec.target) * (b.mean - spec.target) > 0)
    return finish(
        fmt::format("the bracket [{:g}, {:g}] gives {:.4g} and {:.4g}, both {} the target {:g}: widen --bracket",
                    a.value, b.value, a.mean, b.mean, a.mean > spec.target ? "above" : "below", spec.target));
  // Regula falsi with the Illinois correction: the next value is where the straight line
  // through the bracket's ends meets the target (one step for a figure linear in the key);
  // an end kept twice in a row has its distance to the target halved, so a curved figure
  // cannot pin the search to one side, and the bracket always shrinks.
  double fa = a.mean - spec.target, fb = b.mean - spec.target;
  int kept = 0;  // +1: a kept in a row, -1: b kept in a row
  while (static_cast<int>(r.steps.size()) < spec.max_evaluations) {
    double x = b.value - fb * (b.value - a.value) / (fb - fa);
    if (!(std::isfinite(x) && (x - a.value) * (x - b.value) < 0)) x = 0.5 * (a.value + b.value);
    const CalibrationStep m = step(x);
    if (done(m))
      return finish(
          fmt::format("reached at {:g} ({:.4g}, target {:g} ± {:g})", m.value, m.mean, spec.target, spec.tolerance));
    if (m.seeds == 0) return finish(fmt::format("no seed reached the figure at {:g}", m.value));
    const double fm = m.mean - spec.target;
    if (fm * fa > 0) {  // m replaces a; b is kept
      a = m;
      fa = fm;
      kept = kept < 0 ? kept - 1 : -1;
      if (kept <= -2) fb *= 0.5;
    } else {  // m replaces b; a is kept
      b = m;
      fb = fm;
      kept = kept > 0 ? kept + 1 : 1;
      if (kept >= 2) fa *= 0.5;
    }
  }
  const CalibrationStep& best = r.steps[closest(r.steps, spec.target)];
  return finish(
      fmt::format("not reached in {} evaluations: closest {:.4g} at {:g} (target {:g} ± {:g}); the "
                  "bracket is now [{:g}, {:g}]",
                  r.steps.size(), best.mean, best.value, spec.target, spec.tolerance, std::min(a.value, b.value),
                  std::max(a.value, b.value)));
}

CalibrationResult run_calibration(const std::string& config_text, const std::string& source,
                                  const CalibrationSpec& spec, const RunOptions& options) {
  figure_of(RunSummary{}, spec.figure);  // an unknown figure fails before any run
  RunOptions quiet = options;
  quiet.out_dir.clear();  // the sweep's own tables are not wanted for each value
  const auto evaluate = [&](double value) {
    SweepSpec sweep{spec.parameter, {fmt::format("{:.10g}", value)}, spec.seeds, spec.overrides};
    fmt::print("millfire calibrate: {} = {:g}\n", spec.parameter, value);
    const auto rows = run_sweep(config_text, source, sweep, quiet);
    CalibrationStep s;
    s.value = value;
    s.seeds_total = static_cast<int>(rows.size());
    std::vector<double> v;
    for (const auto& row : rows)
      if (const double x = figure_of(row.summary, spec.figure); std::isfinite(x)) v.push_back(x);
    s.seeds = static_cast<int>(v.size());
    s.mean = s.sd = NAN;
    if (!v.empty()) {
      s.mean = 0;
      for (double x : v) s.mean += x / v.size();
      double squares = 0;
      for (double x : v) squares += (x - s.mean) * (x - s.mean);
      s.sd = v.size() > 1 ? std::sqrt(squares / (v.size() - 1)) : 0.0;
    }
    fmt::print("millfire calibrate: {} = {:g}: {} = {:.4g} (sd {:.2g}, {} of {} seeds)\n", spec.parameter, value,
               spec.figure, s.mean, s.sd, s.seeds, s.seeds_total);
    return s;
  };
  const CalibrationResult result = search_to_target(spec, evaluate);
  if (!options.out_dir.empty() && (!options.ensemble || options.ensemble->index == 0)) {  // one writer
    std::filesystem::create_directories(options.out_dir);
    std::string csv = fmt::format("{},{}_mean,{}_sd,seeds,seeds_total\n", spec.parameter, spec.figure, spec.figure);
    for (const auto& s : result.steps)
      csv += fmt::format("{:.10g},{:.6g},{:.6g},{},{}\n", s.value, s.mean, s.sd, s.seeds, s.seeds_total);
    write_file_atomically(options.out_dir / "calibration.csv", csv);
    write_file_atomically(options.out_dir / "calibration.md", calibration_markdown(spec, result));
    for (const char* table : {"calibration.csv", "calibration.md"}) record_in_enclosing_run(options.out_dir / table);
  }
  return result;
}

std::string calibration_markdown(const CalibrationSpec& spec, const CalibrationResult& result) {
  std::string seeds;
  for (auto s : spec.seeds) seeds += (seeds.empty() ? "" : ",") + std::to_string(s);
  std::string out = fmt::format(
      "# Calibration of {} for {} = {:g} ± {:g}\n\nSeeds {}; bracket [{:g}, {:g}].\n\n"
      "| step | {} | {} (mean ± sd) | seeds |\n|---|---|---|---|\n",
      spec.parameter, spec.figure, spec.target, spec.tolerance, seeds, spec.low, spec.high, spec.parameter,
      spec.figure);
  for (size_t k = 0; k < result.steps.size(); ++k) {
    const auto& s = result.steps[k];
    const std::string figure = s.seeds ? fmt::format("{:.4g} ± {:.2g}", s.mean, s.sd) : std::string("-");
    out += fmt::format("| {} | {:g} | {} | {} of {} |\n", k + 1, s.value, figure, s.seeds, s.seeds_total);
  }
  out += fmt::format("\n**{}**: {}\n", result.reached ? "Reached" : "Not reached", result.verdict);
  return out;
}

}  // namespace millfire
