#include "run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "io/atomic_file.hpp"
#include "io/text_fields.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "run/interruption.hpp"

namespace millfire {
namespace {

struct Spread {
  int n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
};
Spread spread_of(const std::vector<double>& x) {
  Spread s;
  s.n = static_cast<int>(x.size());
  if (x.empty()) return s;
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  for (double v : x) s.mean += v / s.n;
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = s.n > 1 ? std::sqrt(s.sd / (s.n - 1)) : 0;
  return s;
}
std::string cell(const Spread& s, int total, const char* unit) {
  if (s.n == 0) return "not reached";
  return fmt::format("{:.4g} ± {:.2g} {} [{:.4g}, {:.4g}]{}", s.mean, s.sd, unit, s.min, s.max,
                     s.n < total ? fmt::format(" ({} of {} reached)", s.n, total) : "");
}

}  // namespace

std::vector<SweepRow> run_sweep(const std::string& text, const std::string& source, const SweepSpec& spec,
                                const RunOptions& options) {
  std::vector<std::string> values = spec.values;
  if (spec.parameter.empty()) values = {""};
  std::vector<SweepRow> rows;
  // Rows are appended as runs finish: a killed sweep leaves sweep_runs.csv.partial with them.
  std::unique_ptr<AtomicFile> csv;
  if (!options.out_dir.empty()) {
    std::filesystem::create_directories(options.out_dir);
    csv = std::make_unique<AtomicFile>(options.out_dir / "sweep_runs.csv");
    csv->write("parameter,value,seed,ignited,particles,first_ignition_s,time_to_50_s,time_to_95_s,cycles_to_95,"
               "mean_impact_speed_m_per_s,mean_restitution,time_to_steady_flow_s,ignition_peak_fraction,wall_seconds\n");
  }
  // The reaction does not act back on the grains' motion, so each seed's relaxation up to
  // the first ignition is simulated once and every value continues from it.
  for (auto seed : spec.seeds) {
    std::vector<std::string> common = spec.overrides;
    common.push_back(fmt::format("run.seed={}", seed));
    common.push_back("render.enabled=false");
    const RunConfig base = parse_config(apply_overrides(text, common), fmt::format("{} [seed={}]", source, seed));
    RunOptions relax = options;
    relax.out_dir.clear();
    relax.progress = false;
    relax.until = base.reaction.ignition_start_time;
    HostState relaxed;
    relax.state_out = &relaxed;
    RunSummary mechanics;
    const bool share = base.reaction.enabled && spec.parameter.rfind("reaction.", 0) == 0 &&
                       spec.parameter != "reaction.enabled" && base.reaction.ignition_start_time > 0;
    if (share) {
      fmt::print("millfire sweep: seed {}: relaxation to t = {:g} s ...", seed, relax.until);
      std::fflush(stdout);
      std::vector<std::string> no_fire = common;
      no_fire.push_back(fmt::format("reaction.ignition_start_time_s={}", 2 * base.run.end_time + 1));
      mechanics = run_case(parse_config(apply_overrides(text, no_fire), base.source), relax);
      fmt::print(" {:.0f} s wall\n", mechanics.wall_seconds + mechanics.settle_wall_seconds);
    }
    for (const auto& value : values) {
      std::vector<std::string> sets = common;
      if (!spec.parameter.empty()) sets.push_back(spec.parameter + "=" + value);
      const RunConfig config = parse_config(
          apply_overrides(text, sets),
          fmt::format("{} [{} seed={}]", source, spec.parameter.empty() ? "" : spec.parameter + "=" + value, seed));
      RunOptions run = options;
      run.out_dir.clear();
      run.progress = false;
      if (share) {
        run.start_state = &relaxed;
        run.start_step = static_cast<long>(std::llround(relax.until / config.run.time_step));
      }
      fmt::print("millfire sweep: {}{}seed {} ...", spec.parameter.empty() ? "" : spec.parameter + " = " + value,
                 spec.parameter.empty() ? "" : ", ", seed);
      std::fflush(stdout);
      SweepRow row{value, seed, run_case(config, run)};
      if (const int signal = interruption_signal()) {  // sweep_runs.csv stays .partial, with the runs done
        if (csv) csv->flush();
        throw Interrupted{signal};
      }
      if (share) {  // the ball's impacts belong to the whole run: take them from the relaxation
        row.summary.impacts = mechanics.impacts;
        row.summary.steady_flow_time = mechanics.steady_flow_time;
        row.summary.settling = mechanics.settling;
        row.summary.wall_seconds += mechanics.wall_seconds / values.size();
      }
      const auto& r = row.summary.reaction;
      fmt::print(" t95 = {}, cycles = {}, impact speed {:.2f} m/s ({:.0f} s wall)\n",
                 r.time_to_95 >= 0 ? fmt::format("{:.4f} s", r.time_to_95) : "not reached",
                 r.cycles_to_95 >= 0 ? fmt::format("{:.2f}", r.cycles_to_95) : "-", row.summary.impacts.mean_speed,
                 row.summary.wall_seconds + row.summary.settle_wall_seconds);
      if (csv) {
        const auto& f = row.summary;
        csv->write(fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1f}\n", spec.parameter, row.value, row.seed,
                               f.reaction.ignited, f.reaction.particles, csv_value(f.reaction.first_ignition, "{:.7f}"),
                               csv_value(f.reaction.time_to_50, "{:.7f}"), csv_value(f.reaction.time_to_95, "{:.7f}"),
                               csv_value(f.reaction.cycles_to_95, "{:.4f}"), csv_value(f.impacts.mean_speed, "{:.4f}"),
                               csv_value(f.impacts.mean_restitution, "{:.4f}"), csv_value(f.steady_flow_time, "{:.4f}"),
                               csv_value(f.ignition_peak_fraction, "{:.4g}"), f.wall_seconds + f.settle_wall_seconds));
        csv->flush();
      }
      rows.push_back(std::move(row));
    }
  }
  if (csv) {
    csv->commit();
    write_file_atomically(options.out_dir / "sweep.md", sweep_table_markdown(spec, rows));
  }
  return rows;
}

std::string sweep_table_markdown(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  std::string out = fmt::format("| {} | seeds | time to 95 % (mean ± sd [min, max]) | cycles to 95 % | time to 50 % | "
                                "mean ball impact speed |\n|---|---|---|---|---|---|\n",
                                spec.parameter.empty() ? "config" : spec.parameter);
  std::vector<std::string> values;
  for (const auto& r : rows)
    if (std::find(values.begin(), values.end(), r.value) == values.end()) values.push_back(r.value);
  for (const auto& v : values) {
    std::vector<double> t95, c95, t50, speed;
    int total = 0;
    for (const auto& r : rows) {
      if (r.value != v) continue;
      ++total;
      const auto& f = r.summary.reaction;
      if (f.time_to_95 >= 0) t95.push_back(f.time_to_95), c95.push_back(f.cycles_to_95);
      if (f.time_to_50 >= 0) t50.push_back(f.time_to_50);
      speed.push_back(r.summary.impacts.mean_speed);
    }
    out += fmt::format("| {} | {} | {} | {} | {} | {} |\n", v.empty() ? "as given" : v, total,
                       cell(spread_of(t95), total, "s"), cell(spread_of(c95), total, ""),
                       cell(spread_of(t50), total, "s"), cell(spread_of(speed), total, "m/s"));
  }
  return out;
}

}  // namespace millfire
