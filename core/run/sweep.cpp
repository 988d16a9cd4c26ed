#include "run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/exclusive_file.hpp"
#include "io/run_marker.hpp"
#include "io/sealed_record.hpp"
#include "io/text_fields.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "run/checkpoint.hpp"
#include "run/ensemble.hpp"
#include "run/interruption.hpp"
#include "run/summary_record.hpp"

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

namespace {

namespace fs = std::filesystem;

// Runs that share one relaxation: a seed's values of a reaction parameter, else one run.
struct WorkItem {
  unsigned long long seed = 0;
  std::vector<size_t> values;  // indices into the sweep's values
};

std::string csv_row(const SweepSpec& spec, const SweepRow& row) {
  const auto& f = row.summary;
  const bool accounted = f.dissipation_accounted;
  const ImpactClassFigures& crossing = f.impacts.classes[static_cast<int>(ImpactClass::crossing)];
  return fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.1f}\n", spec.parameter, row.value,
                     row.seed, f.reaction.ignited, f.reaction.particles, csv_value(f.reaction.first_ignition, "{:.7f}"),
                     csv_value(f.reaction.time_to_50, "{:.7f}"), csv_value(f.reaction.time_to_95, "{:.7f}"),
                     csv_value(f.reaction.cycles_to_95, "{:.4f}"),
                     csv_value(f.impacts.impacts ? f.impacts.mean_speed : NAN, "{:.4f}"),  // no mean over no impacts
                     csv_value(f.impacts.impacts ? f.impacts.mean_restitution : NAN, "{:.4f}"),
                     csv_value(f.steady_flow_time, "{:.4f}"), csv_value(f.ignition_peak_fraction, "{:.4g}"),
                     csv_value(accounted && f.end_time > f.impacts_from ? f.steady_power.total() : NAN, "{:.6g}"),
                     csv_value(accounted ? f.doses.max : NAN, "{:.6g}"),
                     csv_value(accounted && f.end_time > 0 ? f.doses.mean / f.end_time : NAN, "{:.6g}"),
                     csv_value(f.predicted_first_ignition > 0 ? f.predicted_first_ignition : NAN, "{:.6g}"),
                     crossing.impacts, csv_value(crossing.mean_speed, "{:.4f}"),
                     f.wall_seconds + f.settle_wall_seconds);
}

// OUT/runs/<name>.run: one finished run, with the fingerprint of its config and end time.
fs::path record_path(const fs::path& out, const SweepSpec& spec, const std::string& value, unsigned long long seed) {
  std::string name = spec.parameter.empty() ? "" : spec.parameter + "=" + value + "_";
  name += fmt::format("seed-{}", seed);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '=' && c != '_') c = '_';
  return out / "runs" / (name + ".run");
}

constexpr const char* record_kind =
    "millfire sweep run 8";  // 2: sealed (io/sealed_record.hpp); 3: dissipation; 4, 5: impact classes; 6: frame work;
                             // 7: the frictional parts, the stress events; 8: the impacts' trapped grains
constexpr std::uintmax_t largest_record = 1u << 20;

std::uint64_t run_fingerprint(const RunConfig& config, const RunOptions& options) {
  return config_fingerprint(config) ^ (std::hash<double>{}(options.until) * 0x9e3779b97f4a7c15ull);
}

void put_row(ArchiveWriter& out, size_t order, const SweepRow& row) {
  out.put(static_cast<std::uint64_t>(order));
  out.put(row.value);
  out.put(row.seed);
  put_summary(out, row.summary);
}
std::pair<size_t, SweepRow> get_row(ArchiveReader& in) {
  const auto order = static_cast<size_t>(in.get<std::uint64_t>());
  SweepRow row;
  in.get(row.value);
  in.get(row.seed);
  row.summary = get_summary(in);
  return {order, std::move(row)};
}

// A run finished before (by this process, another task, or a sweep stopped and started
// again) with the same config and end time, or nothing.
std::optional<SweepRow> finished_run(const fs::path& file, std::uint64_t fingerprint) {
  if (!fs::exists(fs::symlink_status(file))) return std::nullopt;
  try {
    // The seal is checked before any byte is used: a damaged record is run again.
    ArchiveReader in(unsealed(read_regular_file(file, largest_record)));
    if (in.get<std::string>() != record_kind || in.get<std::uint64_t>() != fingerprint) return std::nullopt;
    SweepRow row = get_row(in).second;
    return in.at_end() ? std::optional<SweepRow>(std::move(row)) : std::nullopt;
  } catch (const std::exception& e) {
    fmt::print(stderr, "millfire: {}: damaged ({}); the run is done again\n", file.string(), e.what());
    return std::nullopt;
  }
}

void write_record(const fs::path& file, std::uint64_t fingerprint, size_t order, const SweepRow& row) {
  ArchiveWriter out;
  out.put(std::string(record_kind));
  out.put(fingerprint);
  put_row(out, order, row);
  write_file_atomically(file, sealed(out.bytes()));
  record_in_enclosing_run(file);  // a sweep inside a run directory: its files are millfire's there too
}

}  // namespace

std::vector<SweepRow> run_sweep(const std::string& text, const std::string& source, const SweepSpec& spec,
                                const RunOptions& options) {
  const EnsembleShare alone;
  const EnsembleShare& share = options.ensemble ? *options.ensemble : alone;
  const std::string who = share.name.empty() ? "" : " [" + share.name + "]";
  std::vector<std::string> values = spec.values;
  if (spec.parameter.empty()) values = {""};
  const bool keeps_records = !options.out_dir.empty();
  if (keeps_records) fs::create_directories(options.out_dir / "runs");

  // The reaction does not act back on the grains' motion, so each seed's relaxation up to
  // the first ignition can be simulated once and every value continue from it, where every
  // value has one t_ign0 and one reaction.start (a value's earlier t_ign0 would fall inside
  // the relaxation and never come). The seed's own config is run up to t_ign0 and handed
  // on as the whole engine (EngineCheckpoint: the spins, the contacts' springs, the ball's
  // hits tracked over the cycle before t_ign0) with its impacts: each value's run is then
  // the run it would have been alone, step for step.
  auto config_of = [&](unsigned long long seed, const std::string* value) {
    std::vector<std::string> sets = spec.overrides;
    sets.push_back(fmt::format("run.seed={}", seed));
    sets.push_back("render.enabled=false");
    if (value && !spec.parameter.empty()) sets.push_back(spec.parameter + "=" + *value);
    const std::string name = value ? fmt::format("{} [{} seed={}]", source,
                                                 spec.parameter.empty() ? "" : spec.parameter + "=" + *value, seed)
                                   : fmt::format("{} [seed={}]", source, seed);
    return parse_config(apply_overrides(text, sets), name);
  };
  std::vector<WorkItem> items;
  for (auto seed : spec.seeds) {
    const RunConfig base = config_of(seed, nullptr);
    // (Not with the dose start: its first ignition may come before t_ign0. Not with the heat:
    // the bodies' temperatures before t_ign0 follow reaction.initial_temperature_K.)
    bool share_relaxation = base.reaction.enabled && !base.thermal.enabled &&
                            spec.parameter.rfind("reaction.", 0) == 0 && spec.parameter != "reaction.enabled" &&
                            base.reaction.ignition_start_time > 0 && base.reaction.start != IgnitionStart::dose;
    for (size_t v = 0; share_relaxation && v < values.size(); ++v) {
      const RunConfig c = config_of(seed, &values[v]);
      share_relaxation = c.reaction.start == base.reaction.start &&
                         c.reaction.ignition_start_time == base.reaction.ignition_start_time;
    }
    if (share_relaxation) {
      WorkItem item{seed, {}};
      for (size_t v = 0; v < values.size(); ++v) item.values.push_back(v);
      items.push_back(item);
    } else {
      for (size_t v = 0; v < values.size(); ++v) items.push_back({seed, {v}});
    }
  }
  auto order_of = [&](size_t seed_index, size_t value) { return seed_index * values.size() + value; };

  std::vector<std::pair<size_t, SweepRow>> mine;
  for (size_t k = 0, seed_index = 0; k < items.size(); ++k) {
    const WorkItem& item = items[k];
    while (spec.seeds[seed_index] != item.seed) ++seed_index;
    if (!share.takes(k)) continue;
    // The runs of this item not finished before.
    std::vector<size_t> to_run;
    for (size_t v : item.values) {
      const RunConfig config = config_of(item.seed, &values[v]);
      const auto done = keeps_records ? finished_run(record_path(options.out_dir, spec, values[v], item.seed),
                                                     run_fingerprint(config, options))
                                      : std::nullopt;
      if (done) {
        fmt::print(
            "millfire sweep{}: {}{}seed {}: finished before ({})\n", who,
            spec.parameter.empty() ? "" : spec.parameter + " = " + values[v], spec.parameter.empty() ? "" : ", ",
            item.seed,
            record_path(options.out_dir, spec, values[v], item.seed).lexically_relative(options.out_dir).string());
        mine.emplace_back(order_of(seed_index, v), *done);
      } else {
        to_run.push_back(v);
      }
    }
    if (to_run.empty()) continue;
    const RunConfig base = config_of(item.seed, nullptr);
    // One run left (the others finished before) is run alone: the same run without a hand-over.
    const bool relaxed_once = to_run.size() > 1;
    RunOptions relax = options;
    relax.out_dir.clear();
    relax.progress = false;
    // Up to t_ign0, or to --until where that comes first (no value ignites then).
    relax.until = options.until >= 0 ? std::min(options.until, base.reaction.ignition_start_time)
                                     : base.reaction.ignition_start_time;
    // Handed on as the whole engine (spins, springs, the balls' open contacts, the ball's
    // tracked hits) with the impacts and the dissipation's samples so far: each value's run
    // is the run it would be alone.
    EngineCheckpoint relaxed_engine;
    std::vector<ImpactEvent> relaxation_impacts;
    DissipationSeries relaxation_dissipation;
    relax.engine_out = &relaxed_engine;
    relax.impacts_out = &relaxation_impacts;
    relax.dissipation_out = &relaxation_dissipation;
    RunSummary mechanics;
    // Alone, a run's line is begun before it and ended after; shared, each line is whole.
    const char* const pending = share.alone() ? " ..." : "";
    if (relaxed_once) {
      if (share.alone())
        fmt::print("millfire sweep: seed {}: relaxation to t = {:g} s{}", item.seed, relax.until, pending);
      std::fflush(stdout);
      mechanics = run_case(base, relax);
      fmt::print("{} {:.0f} s wall\n",
                 share.alone()
                     ? ""
                     : fmt::format("millfire sweep{}: seed {}: relaxation to t = {:g} s:", who, item.seed, relax.until),
                 mechanics.wall_seconds + mechanics.settle_wall_seconds);
    }
    for (size_t v : to_run) {
      const std::string& value = values[v];
      const RunConfig config = config_of(item.seed, &value);
      RunOptions run = options;
      run.out_dir.clear();
      run.progress = false;
      if (relaxed_once) {
        run.start_engine = &relaxed_engine;
        run.start_impacts = &relaxation_impacts;
        run.start_dissipation = &relaxation_dissipation;
      }
      const std::string line = fmt::format("millfire sweep{}: {}{}seed {}", who,
                                           spec.parameter.empty() ? "" : spec.parameter + " = " + value,
                                           spec.parameter.empty() ? "" : ", ", item.seed);
      if (share.alone()) fmt::print("{}{}", line, pending);
      std::fflush(stdout);
      SweepRow row{value, item.seed, run_case(config, run)};
      if (const int signal = interruption_signal()) throw Interrupted{signal};  // the runs done are kept
      if (relaxed_once) {
        row.summary.settling = mechanics.settling;
        row.summary.wall_seconds += mechanics.wall_seconds / to_run.size();
      }
      const auto& r = row.summary.reaction;
      fmt::print("{} t95 = {}, cycles = {}, impact speed {} ({:.0f} s wall)\n", share.alone() ? "" : line + ":",
                 r.time_to_95 >= 0 ? fmt::format("{:.4f} s", r.time_to_95) : "not reached",
                 r.cycles_to_95 >= 0 ? fmt::format("{:.2f}", r.cycles_to_95) : "-",
                 row.summary.impacts.impacts ? fmt::format("{:.2f} m/s", row.summary.impacts.mean_speed)
                                             : std::string("- (no impacts counted)"),
                 row.summary.wall_seconds + row.summary.settle_wall_seconds);
      if (keeps_records)
        write_record(record_path(options.out_dir, spec, value, item.seed), run_fingerprint(config, options),
                     order_of(seed_index, v), row);
      mine.emplace_back(order_of(seed_index, v), std::move(row));
    }
  }

  // Every process's runs: gathered over MPI, or, for a job array's task, read from the
  // records that all tasks keep in the sweep's directory.
  std::vector<std::pair<size_t, SweepRow>> all;
  if (share.all_gather) {
    ArchiveWriter out;
    out.put(static_cast<std::uint64_t>(mine.size()));
    for (const auto& [order, row] : mine) put_row(out, order, row);
    for (const std::string& bytes : share.all_gather(out.bytes())) {
      ArchiveReader in(bytes);
      const auto n = in.get<std::uint64_t>();
      for (std::uint64_t k = 0; k < n; ++k) all.push_back(get_row(in));
    }
  } else if (!share.alone() && keeps_records) {
    for (size_t s = 0; s < spec.seeds.size(); ++s)
      for (size_t v = 0; v < values.size(); ++v) {
        const RunConfig config = config_of(spec.seeds[s], &values[v]);
        if (auto row = finished_run(record_path(options.out_dir, spec, values[v], spec.seeds[s]),
                                    run_fingerprint(config, options)))
          all.emplace_back(order_of(s, v), std::move(*row));
      }
  } else {
    all = std::move(mine);
  }
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<SweepRow> rows;
  for (auto& [order, row] : all) rows.push_back(std::move(row));

  const size_t total = spec.seeds.size() * values.size();
  if (keeps_records && share.writes_tables()) {
    if (rows.size() == total) {
      std::string csv =
          "parameter,value,seed,ignited,particles,first_ignition_s,time_to_50_s,time_to_95_s,"
          "cycles_to_95,mean_impact_speed_m_per_s,mean_restitution,time_to_steady_flow_s,"
          "ignition_peak_fraction,dissipated_power_W,max_grain_dose_J,mean_dose_rate_W,"
          "predicted_first_ignition_s,crossing_impacts,mean_crossing_impact_speed_m_per_s,wall_seconds\n";
      for (const auto& row : rows) csv += csv_row(spec, row);
      write_file_atomically(options.out_dir / "sweep_runs.csv", csv);
      write_file_atomically(options.out_dir / "sweep.md", sweep_table_markdown(spec, rows));
      for (const char* table : {"sweep_runs.csv", "sweep.md"}) record_in_enclosing_run(options.out_dir / table);
    } else {
      fmt::print(
          "millfire sweep{}: {} of {} runs are done; the tables are written by the task that finds them all "
          "(or by the same sweep run again without --task)\n",
          who, rows.size(), total);
    }
  }
  return rows;
}

std::string sweep_table_markdown(const SweepSpec& spec, const std::vector<SweepRow>& rows) {
  std::string out = fmt::format(
      "| {} | seeds | time to 95 % (mean ± sd [min, max]) | cycles to 95 % | time to 50 % | "
      "mean ball impact speed | dissipated power | first ignition, or its prediction |\n"
      "|---|---|---|---|---|---|---|---|\n",
      spec.parameter.empty() ? "config" : spec.parameter);
  std::vector<std::string> values;
  for (const auto& r : rows)
    if (std::find(values.begin(), values.end(), r.value) == values.end()) values.push_back(r.value);
  for (const auto& v : values) {
    std::vector<double> t95, c95, t50, speed, power, first;
    int total = 0;
    for (const auto& r : rows) {
      if (r.value != v) continue;
      ++total;
      const auto& f = r.summary.reaction;
      if (f.time_to_95 >= 0) t95.push_back(f.time_to_95), c95.push_back(f.cycles_to_95);
      if (f.time_to_50 >= 0) t50.push_back(f.time_to_50);
      if (r.summary.impacts.impacts)
        speed.push_back(r.summary.impacts.mean_speed);  // a run without impacts has no mean
      if (r.summary.dissipation_accounted && r.summary.end_time > r.summary.impacts_from)
        power.push_back(r.summary.steady_power.total());
      if (f.first_ignition >= 0)
        first.push_back(f.first_ignition);
      else if (r.summary.predicted_first_ignition > 0)
        first.push_back(r.summary.predicted_first_ignition);
    }
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", v.empty() ? "as given" : v, total,
                       cell(spread_of(t95), total, "s"), cell(spread_of(c95), total, ""),
                       cell(spread_of(t50), total, "s"), cell(spread_of(speed), total, "m/s"),
                       cell(spread_of(power), total, "W"), cell(spread_of(first), total, "s"));
  }
  return out;
}

}  // namespace millfire
