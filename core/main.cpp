// millfire: command-line entry point.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <exception>
#include <thread>

#include "config.hpp"
#include "kokkos_session.hpp"
#include "run.hpp"

namespace {

std::string backend_list() {
  std::string list;
  for (auto& b : millfire::available_backends()) list += (list.empty() ? "" : ", ") + b;
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"millfire: DEM of mechanically induced self-propagating reactions in a SPEX 8000 shaker mill"};
  app.require_subcommand(1);
  app.fallthrough();  // --threads and --backend also after the subcommand
  int threads = 0;
  std::string backend;
  app.add_option("--threads", threads, "host threads for the OpenMP backend (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--backend", backend, "backend: " + backend_list() + " (default: the first)");

  auto* run = app.add_subcommand("run", "run a config: settle, shake, ignite; write the run directory");
  std::string config_path, out_dir = "millfire-run";
  double until = -1;
  bool quiet = false;
  run->add_option("config", config_path, "TOML config (see configs/ and docs/config.md)")->required();
  run->add_option("--out", out_dir, "run directory (created; default millfire-run)");
  run->add_option("--until", until, "simulate to this time in s instead of run.end_time_s")->check(CLI::PositiveNumber);
  run->add_flag("--quiet", quiet, "no progress lines");

  auto* check = app.add_subcommand("check", "validate a config and print it resolved, without running");
  check->add_option("config", config_path, "TOML config")->required();

  auto* keys = app.add_subcommand("keys", "print the reference of every config key (Markdown)");
  auto* backends = app.add_subcommand("backends", "list the backends compiled into this binary");

  CLI11_PARSE(app, argc, argv);

  try {
    if (keys->parsed()) {
      fmt::print("{}", millfire::config_reference_markdown());
      return 0;
    }
    if (backends->parsed()) {
      fmt::print("{}\n", backend_list());
      return 0;
    }
    const millfire::RunConfig config = millfire::load_config_file(config_path);
    if (check->parsed()) {
      fmt::print("{}", millfire::resolved_config_toml(config));
      return 0;
    }
    if (threads == 0) threads = static_cast<int>(std::thread::hardware_concurrency());
    millfire::KokkosSession kokkos(threads);
    millfire::RunOptions options;
    options.out_dir = out_dir;
    options.backend = backend;
    options.until = until;
    options.progress = !quiet;
    const millfire::RunSummary summary = millfire::run_case(config, options);
    fmt::print("{}", millfire::summary_text(config, summary));
    fmt::print("millfire: outputs in {}/\n", out_dir);
    return 0;
  } catch (const millfire::ConfigError& e) {
    fmt::print(stderr, "millfire: {}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "millfire: error: {}\n", e.what());
    return 1;
  }
}
