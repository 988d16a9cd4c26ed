// millfire: command-line entry point.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <thread>
#include <vector>

#include "app/arguments.hpp"
#include "app/mpi_session.hpp"
#include "app/render_command.hpp"
#include "engine/backend_probe.hpp"
#include "engine/divergence.hpp"
#include "engine/kokkos_session.hpp"
#include "engine/openmp_environment.hpp"
#include "io/staged_directory.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/default_config.hpp"
#include "report/report.hpp"
#include "run/calibrate.hpp"
#include "run/checkpoint.hpp"
#include "run/footage_observer.hpp"
#include "run/interruption.hpp"
#include "run/run.hpp"
#include "run/sweep.hpp"

namespace {

std::string backend_list() {
  std::string list;
  for (auto& b : millfire::available_backends()) list += (list.empty() ? "" : ", ") + b;
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  millfire::start_again_with_openmp_defaults(argv);
  millfire::MpiSession mpi(argc, argv);
  CLI::App app{"millfire: DEM of mechanically induced self-propagating reactions in a SPEX 8000 shaker mill"};
  app.require_subcommand(1);
  app.fallthrough();  // --threads and --backend also after the subcommand
  int threads = 0;
  std::string backend;
  std::vector<std::string> sets;
  app.add_option("--threads", threads, "host threads for the OpenMP backend (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  bool fixed_threads = false;
  app.add_flag("--fixed-threads", fixed_threads,
               "keep every OpenMP thread on every step (default: a step runs on one thread while that "
               "measures faster, as when other work takes the cores)");
  app.add_option("--backend", backend, "backend: " + backend_list() + " (default: the first)");
  app.add_option("--set", sets, "override a config key: section.key=value (repeatable)");

  auto* run = app.add_subcommand("run", "run a config: settle, shake, ignite; write the run directory");
  std::string config_path, out_dir = "millfire-run", resume_dir;
  double until = -1;
  bool quiet = false;
  run->add_option("config", config_path, "TOML config, or 'paper' (default) for the embedded paper's case");
  run->add_option("--out", out_dir, "run directory (created; default millfire-run)");
  run->add_option("--resume", resume_dir,
                  "go on with the unfinished run in this directory from its last checkpoint (its own config)");
  run->add_option("--until", until, "simulate to this time in s instead of run.end_time_s");
  run->add_flag("--quiet", quiet, "no progress lines");

  auto* sweep = app.add_subcommand("sweep", "one config over several seeds and values of one parameter");
  std::string parameter, values, seeds = "1-5", sweep_out = "millfire-sweep", task;
  sweep->add_option("config", config_path, "TOML config, or 'paper' (default)");
  sweep->add_option("--param", parameter, "dotted key to vary, e.g. reaction.time_unit_s");
  sweep->add_option("--values", values, "comma-separated TOML values for --param, e.g. 0.5e-3,1e-3,2e-3");
  sweep->add_option("--seeds", seeds, "seeds: 1-5 or 1,3,8 (default 1-5)");
  sweep->add_option("--out", sweep_out, "directory for sweep.md and sweep_runs.csv (default millfire-sweep)");
  sweep->add_option("--until", until, "simulate each run to this time in s");
  sweep->add_option("--task", task,
                    "I/N: run only the I-th of N shares of the runs (a job array's task; see docs/ensembles.md)");

  auto* calibrate =
      app.add_subcommand("calibrate", "bring one figure's mean over seeds to a target by regula falsi on one key");
  std::string target, bracket, calibration_out = "millfire-calibration";
  double tolerance = 0;
  int max_runs = 8;
  calibrate->add_option("config", config_path, "TOML config, or 'paper' (default)");
  calibrate->add_option("--param", parameter, "dotted key to vary, e.g. motion.stroke_amplitude_mm")->required();
  calibrate->add_option("--target", target, "FIGURE=VALUE, e.g. mean_impact_speed_m_per_s=4.9")->required();
  calibrate->add_option("--bracket", bracket, "LOW,HIGH: values of --param whose figures lie either side of the target")
      ->required();
  calibrate->add_option("--tolerance", tolerance, "|mean - target| counted as reached (default: 2 % of the target)");
  calibrate->add_option("--max-runs", max_runs, "values to try, the bracket's ends included (default 8)")
      ->check(CLI::Range(2, 100));
  calibrate->add_option("--seeds", seeds, "seeds: 1-5 or 1,3,8 (default 1-5)");
  calibrate->add_option("--until", until, "simulate each run to this time in s");
  calibrate->add_option("--out", calibration_out, "directory for calibration.md and calibration.csv");

  auto* rerender = app.add_subcommand("render", "re-render a finished run's snapshots with other cameras");
  std::string run_dir, cameras_file, render_out;
  bool no_movies = false;
  rerender->add_option("run_dir", run_dir, "run directory (with snapshots.pvd)")->required();
  rerender->add_option("--cameras", cameras_file, "TOML file with [[camera]] entries (default: the run's cameras)");
  rerender->add_option("--out", render_out, "where the frames go (default RUN_DIR/rerender)");
  rerender->add_flag("--no-movies", no_movies, "PNG frames only");

  auto* report = app.add_subcommand("report", "figures, calibration table and report.html for a finished run");
  std::string report_dir, report_seeds, report_value, report_notes;
  report->add_option("run_dir", report_dir, "run directory written by `millfire run`")->required();
  report->add_option("--seeds-dir", report_seeds, "a `millfire sweep --out` directory: its seeds join the table");
  report->add_option("--sweep-value", report_value, "the value of the sweep's --param to take, if it has several");
  report->add_option("--notes", report_notes, "'target_id: what was tried' lines (default RUN_DIR/report_notes.txt)");

  auto* check = app.add_subcommand("check", "validate a config and print it resolved, without running");
  check->add_option("config", config_path, "TOML config, or 'paper'");

  auto* keys = app.add_subcommand("keys", "print the reference of every config key (Markdown)");
  auto* backends = app.add_subcommand("backends", "list the backends compiled into this binary");
  bool probe = false;
  backends->add_flag("--probe", probe, "start every backend and run a small kernel on each (a GPU's name too)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; a bad command line gets CLI11's line on stderr and exit 2.
    if (e.get_exit_code() == 0) return app.exit(e);
    fmt::print(stderr, "millfire: {} (millfire --help lists the commands and options)\n", e.what());
    return 2;
  }

  try {
    if (keys->parsed()) {
      fmt::print("{}", millfire::config_reference_markdown());
      return 0;
    }
    if (backends->parsed()) {
      fmt::print("{}\n", backend_list());
      if (const std::string omp = millfire::openmp_settings(); !omp.empty()) fmt::print("{}\n", omp);
      if (!probe) return 0;
      // Kokkos starts every backend compiled in: a GPU that cannot run this binary's code
      // aborts here, and this line says what was being tried.
      fmt::print("probe: starting Kokkos with {}\n", backend_list());
      std::fflush(stdout);
      if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
      millfire::KokkosSession kokkos(threads);
      bool all_passed = true;
      for (const auto& p : millfire::probe_backends()) {
        fmt::print("probe: {:<7} {:<6} {}; a small kernel and its fence take {:.2f} us\n", p.backend,
                   p.passed ? "ok" : "FAILED", p.device, p.launch_us);
        all_passed = all_passed && p.passed;
      }
      return all_passed ? 0 : 1;
    }
    if (report->parsed()) return millfire::run_report(report_dir, {report_seeds, report_value, report_notes});
    if (rerender->parsed()) {
      const int n = millfire::rerender_run({run_dir, cameras_file, render_out, !no_movies});
      fmt::print("millfire: rendered {} snapshots into {}\n", n,
                 render_out.empty() ? run_dir + "/rerender" : render_out);
      return 0;
    }
    // A resumed run takes the config it was started with from its directory.
    std::optional<millfire::ResumePoint> resume;
    if (run->parsed() && !resume_dir.empty()) {
      if (!config_path.empty() || !sets.empty() || until != -1 || run->count("--out"))
        throw millfire::ConfigError(
            "config error: --resume: the run goes on in its own directory with its own config "
            "and end time; give no CONFIG, --out, --set or --until");
      resume = millfire::find_resume_point(resume_dir);
      if (resume->finished_staging) {
        fmt::print("millfire: the run had written its last file when it was stopped; its files are now in {}/\n",
                   resume_dir);
        return 0;
      }
      config_path = (resume->directory / "config.resolved.toml").string();
    }
    millfire::ConfigSource source = millfire::config_source(config_path);
    if (resume) source.name = resume->checkpoint.config_source;
    const millfire::RunConfig config = millfire::load(source, sets);
    if (resume && millfire::config_fingerprint(config) != resume->checkpoint.config_fingerprint)
      throw millfire::CheckpointRefused("--resume " + resume_dir +
                                        ": its config.resolved.toml is not the config "
                                        "the checkpoint was written with (edited?); run the config again instead");
    millfire::check_cameras(config);  // as a run checks them, before its first step
    for (const auto& w : millfire::config_warnings(config)) fmt::print(stderr, "millfire: warning: {}\n", w);
    if (check->parsed()) {
      fmt::print("{}", millfire::resolved_config_toml(config));
      return 0;
    }
    if (mpi.active() && !sweep->parsed() && !calibrate->parsed())
      throw millfire::ConfigError(fmt::format(
          "config error: {} under MPI ({}): one run is one process; share runs among ranks with `mpirun -np K "
          "millfire sweep ...`",
          run->parsed() ? "run" : "this command", mpi.share().name));
    // Under MPI each rank takes its share of its node's cores, and its own GPU.
    if (threads == 0)
      threads =
          std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / (mpi.active() ? mpi.local_size() : 1));
    millfire::KokkosSession kokkos(threads, mpi.active() ? mpi.local_rank() : -1);
    const millfire::InterruptionWatch interruptions;  // Ctrl-C ends a run at its current step
    millfire::RunOptions options;
    options.backend = backend;
    options.host_threads = fixed_threads ? millfire::HostThreads::fixed : millfire::HostThreads::adaptive;
    if (until != -1 && !(std::isfinite(until) && until > 0 && until <= 1e6))
      throw millfire::ConfigError(fmt::format("config error: --until {}: give a time in s, > 0 and finite", until));
    options.until = until;
    if (sweep->parsed()) {
      millfire::SweepSpec spec;
      spec.parameter = parameter;
      spec.values = millfire::split_list(values);
      spec.seeds = millfire::parse_seeds(seeds);
      spec.overrides = sets;
      if (!parameter.empty() && spec.values.empty())
        throw millfire::ConfigError("config error: --param " + parameter + ": give its values with --values a,b,c");
      if (sweep_out.empty()) throw millfire::ConfigError("config error: --out: give the sweep's directory a name");
      options.out_dir = sweep_out;
      millfire::EnsembleShare task_share;
      if (!task.empty()) {
        if (mpi.active())
          throw millfire::ConfigError("config error: --task: not under MPI, whose ranks share the runs already");
        task_share = millfire::parse_task(task);
        options.ensemble = &task_share;
      } else if (mpi.active()) {
        options.ensemble = &mpi.share();
      }
      const auto rows = millfire::run_sweep(source.text, source.name, spec, options);
      const size_t total = spec.seeds.size() * std::max<size_t>(1, spec.parameter.empty() ? 1 : spec.values.size());
      if (options.ensemble && !options.ensemble->writes_tables()) return 0;  // the first rank reports
      if (rows.size() < total) return 0;  // a task's share: the tables come with the last
      fmt::print("\n{}\nmillfire: sweep table in {}/sweep.md, runs in {}/sweep_runs.csv\n",
                 millfire::sweep_table_markdown(spec, rows), sweep_out, sweep_out);
      return 0;
    }
    if (calibrate->parsed()) {
      millfire::CalibrationSpec spec;
      spec.parameter = parameter;
      spec.seeds = millfire::parse_seeds(seeds);
      spec.overrides = sets;
      spec.max_evaluations = max_runs;
      const size_t eq = target.find('=');
      char* end = nullptr;
      spec.figure = target.substr(0, eq);
      spec.target = eq == std::string::npos ? NAN : std::strtod(target.c_str() + eq + 1, &end);
      if (eq == std::string::npos || !end || *end != '\0' || !std::isfinite(spec.target))
        throw millfire::ConfigError("config error: --target " + target + ": write FIGURE=VALUE, FIGURE one of " +
                                    millfire::calibration_figures());
      millfire::figure_of(millfire::RunSummary{}, spec.figure);
      const auto ends = millfire::split_list(bracket);
      double low = NAN, high = NAN;
      if (ends.size() == 2) {
        low = std::strtod(ends[0].c_str(), &end);
        if (*end != '\0') low = NAN;
        high = std::strtod(ends[1].c_str(), &end);
        if (*end != '\0') high = NAN;
      }
      if (!std::isfinite(low) || !std::isfinite(high) || low == high)
        throw millfire::ConfigError("config error: --bracket " + bracket + ": give two different numbers LOW,HIGH");
      spec.low = low;
      spec.high = high;
      spec.tolerance = tolerance > 0 ? tolerance : 0.02 * std::abs(spec.target);
      if (!(spec.tolerance > 0)) throw millfire::ConfigError("config error: --tolerance: must be > 0");
      if (calibration_out.empty())
        throw millfire::ConfigError("config error: --out: give the calibration's directory a name");
      options.out_dir = calibration_out;
      if (mpi.active()) options.ensemble = &mpi.share();
      const auto result = millfire::run_calibration(source.text, source.name, spec, options);
      if (mpi.active() && mpi.share().index != 0) return result.reached ? 0 : 3;
      fmt::print("\n{}\nmillfire: calibration in {}/calibration.md\n", millfire::calibration_markdown(spec, result),
                 calibration_out);
      return result.reached ? 0 : 3;
    }
    if (out_dir.empty()) throw millfire::ConfigError("config error: --out: give the run directory a name");
    options.out_dir = out_dir;
    options.progress = !quiet;
    if (resume) {
      out_dir = resume_dir;
      options.out_dir = resume_dir;
      options.until = resume->checkpoint.end_time;
      options.render = resume->checkpoint.render;
      options.resume = &*resume;
    }
    const millfire::RunSummary summary = millfire::run_case(config, options);
    fmt::print("{}", millfire::summary_text(config, summary));
    if (const int signal = millfire::interruption_signal(); signal && !summary.complete) {
      fmt::print(stderr, "millfire: {}; the run so far is in {}/ (\"complete\": false)\n", summary.stopped, out_dir);
      return 128 + signal;
    } else if (signal) {  // it came after the last step: the run finished its files and is complete
      fmt::print(stderr, "millfire: {} came after the last step; the run finished (\"complete\": true)\n",
                 millfire::signal_name(signal));
    }
    fmt::print("millfire: outputs in {}/\n", out_dir);
    return 0;
  } catch (const millfire::ConfigError& e) {
    fmt::print(stderr, "millfire: {}\n", e.what());
    return 2;
  } catch (const millfire::Interrupted& e) {
    if (sweep->parsed())
      fmt::print(stderr,
                 "millfire: interrupted by {} between runs; the runs done are kept in {}/runs/, and the same "
                 "sweep run again goes on from them\n",
                 millfire::signal_name(e.signal), sweep_out);
    else
      fmt::print(stderr, "millfire: interrupted by {} between runs\n", millfire::signal_name(e.signal));
    return 128 + e.signal;
  } catch (const millfire::CheckpointRefused& e) {
    fmt::print(stderr, "millfire: {}\n", e.what());
    return 2;
  } catch (const millfire::RunDirectoryRefused& e) {
    fmt::print(stderr, "millfire: {}\n", e.what());
    return 2;
  } catch (const millfire::RunDiverged& e) {
    fmt::print(stderr, "millfire: {}\n", e.what());
    return 4;
  } catch (const std::exception& e) {
    fmt::print(stderr, "millfire: error: {}\n", e.what());
    return 1;
  }
}
