// Step-throughput benchmark: particle-steps per second of the full step (contacts, forces,
// integration, reaction) for every backend compiled in, over N = 5e3 (the paper's case),
// 5e4, 5e5 and 2e6 grains (configs/scaling_*.toml: the same fill fraction), with where a
// step's time goes and the device memory per grain. Before a backend's figure is reported,
// its final state after a short run is checked against Serial's: OpenMP must give Serial's
// bits, any other backend must stay within --max-deviation (default 1e-11 m, the test
// suite's bound for CUDA after 200 steps of the stirred gas); a backend beyond its
// tolerance, or NaN, makes the benchmark exit with 3 once the table and the JSON are
// written. Every case starts from the same stirred gas and times the same window of steps
// (the median of fresh runs, with their spread): see stirred_gas and Window below.
//
//   millfire_step_benchmark [--sizes 5e3,5e4,5e5,2e6] [--threads-list 1,2] [--steps 400]
//                           [--work 5e7] [--stir-speed 1] [--backends cuda,openmp] [--json FILE]
//                           [--check-steps 200] [--max-deviation 1e-11] [--set KEY=VALUE ...]
//
// OpenMP's thread count is fixed when Kokkos starts, so each thread count runs in a child
// process of this binary (--worker); the parent prints one table and writes the JSON.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/kokkos_session.hpp"
#include "engine/simulation.hpp"
#include "engine/stirred_gas.hpp"
#include "launch_count.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/default_config.hpp"

namespace {

struct Row {
  std::string backend;
  int threads = 0;
  long particles = 0, steps = 0;  // steps timed per run, the same window for every case
  int runs = 0;                   // fresh runs of the window; the figures are their median
  double spread = 0;              // (slowest - fastest) / median wall time
  double particle_steps_per_s = 0, ns_per_particle_step = 0, bytes_per_particle = 0;
  double integration = 0, neighbors = 0, forces = 0, reaction = 0;  // fractions of the fenced step
  double max_deviation_from_serial = -1;                            // m; < 0: not checked
  double steps_per_build = 0;                                       // of the neighbour list, timed run
};

std::string config_text_for(long n, const std::string& config_dir) {
  if (n == 5000) return millfire::embedded_paper_case;
  const std::string tag = n == 50000 ? "5e4" : n == 500000 ? "5e5" : n == 2000000 ? "2e6" : "";
  if (tag.empty()) throw std::invalid_argument(fmt::format("--sizes: {} has no config (use 5e3, 5e4, 5e5, 2e6)", n));
  return millfire::read_text_file(config_dir + "/scaling_" + tag + ".toml");
}

// `extra`: the --set assignments, e.g. friction on every pair type.
millfire::RunConfig bench_config(long n, const std::string& dir, const std::vector<std::string>& extra = {}) {
  // A random gas start (no settling: 2e6 grains would settle for hours, see stirred_gas),
  // reaction on and burning from the start so that its kernels are in the timing.
  std::vector<std::string> overrides{"reaction.ignition_start_time_s=0", "render.enabled=false"};
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  return millfire::parse_config(millfire::apply_overrides(config_text_for(n, dir), overrides),
                                fmt::format("bench N={}", n));
}

// Every case starts from the stirred gas (core/engine/stirred_gas.hpp). 1 m/s is the order of the
// paper's grain speeds (the vial wall peaks at 2 pi f A = 2.3 m/s). The OpenMP backend's
// threads are fixed: a column is the named thread count's, never one thread's in its place.
std::unique_ptr<millfire::Simulation> stirred_gas(const millfire::RunConfig& c, const std::string& backend,
                                                  double stir_speed) {
  auto sim = millfire::make_stirred_gas(c, backend, stir_speed);
  sim->set_host_threads(millfire::HostThreads::fixed);
  return sim;
}

std::vector<double> final_positions(const millfire::RunConfig& c, const std::string& backend, long steps,
                                    double stir_speed) {
  auto sim = stirred_gas(c, backend, stir_speed);
  sim->steps(steps);
  return sim->copy_state().powder_position;
}

// Every backend, every N and every run times the same window of its case: steps warm-up
// + 1 to warm-up + steps from the stirred start, the same stretch of simulated time (2 ms by
// default), so the figures compare the same dynamics. (A window sized by the machine's speed
// put a faster backend or a smaller system later into its run, where more grains have met
// the walls and the list is rebuilt more often.) Small systems run the window more times,
// fresh, so that every case times about `work` particle-steps; the median run is reported.
struct Window {
  long warm_up = 50, steps = 400;
  int runs = 1;
};
Window window_for(long particles, long steps, double work) {
  Window w;
  w.steps = std::max(1L, steps);
  const double runs = std::ceil(work / (static_cast<double>(particles) * w.steps));
  w.runs = static_cast<int>(std::clamp(runs, 1.0, 25.0));
  return w;
}

Row measure(const millfire::RunConfig& c, const std::string& backend, long steps, double work, double stir_speed,
            long check_steps) {
  Row r;
  const Window w = window_for(c.powder.count, steps, work);
  std::vector<double> walls;
  std::unique_ptr<millfire::Simulation> sim;
  for (int k = 0; k < w.runs; ++k) {
    sim = stirred_gas(c, backend, stir_speed);
    sim->steps(w.warm_up);  // first neighbour build, first touches
    Kokkos::fence();
    const long builds_before = sim->stage_times().neighbor_builds;
    const auto t0 = std::chrono::steady_clock::now();
    sim->steps(w.steps);
    Kokkos::fence();
    walls.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    r.steps_per_build = static_cast<double>(w.steps) / std::max(1L, sim->stage_times().neighbor_builds - builds_before);
  }
  std::sort(walls.begin(), walls.end());
  const double median = walls[walls.size() / 2];
  r.backend = backend;
  r.threads = sim->backend().concurrency;
  r.particles = c.powder.count;
  r.steps = w.steps;
  r.runs = w.runs;
  r.particle_steps_per_s = static_cast<double>(w.steps) * c.powder.count / median;
  r.ns_per_particle_step = 1e9 / r.particle_steps_per_s;
  r.spread = (walls.back() - walls.front()) / median;
  // Memory after the timed run: the neighbour list's width follows the state it has seen.
  r.bytes_per_particle = static_cast<double>(sim->backend().device_bytes) / std::max(1, c.powder.count);
  // Where the time goes: a shorter fenced run (fences cost a little; fractions only).
  const auto before = sim->stage_times();
  sim->set_stage_timing(true);
  sim->steps(std::max(20L, w.steps / 5));
  const auto after = sim->stage_times();
  const double total = (after.integration - before.integration) + (after.neighbors - before.neighbors) +
                       (after.forces - before.forces) + (after.reaction - before.reaction);
  if (total > 0) {
    r.integration = (after.integration - before.integration) / total;
    r.neighbors = (after.neighbors - before.neighbors) / total;
    r.forces = (after.forces - before.forces) / total;
    r.reaction = (after.reaction - before.reaction) / total;
  }
  if (check_steps > 0 && backend != "serial") {
    const auto mine = final_positions(c, backend, check_steps, stir_speed),
               serial = final_positions(c, "serial", check_steps, stir_speed);
    double worst = 0;
    for (size_t i = 0; i < mine.size(); ++i) {
      const double d = std::fabs(mine[i] - serial[i]);
      worst = std::isfinite(mine[i]) && std::isfinite(serial[i]) ? std::max(worst, d) : INFINITY;  // NaN fails
    }
    r.max_deviation_from_serial = worst;
  } else if (check_steps > 0) {
    r.max_deviation_from_serial = 0;
  }
  return r;
}

std::string row_json(const Row& r) {
  return fmt::format(
      "{{\"backend\": \"{}\", \"threads\": {}, \"particles\": {}, \"steps\": {}, \"particle_steps_per_s\": {:.6g}, "
      "\"ns_per_particle_step\": {:.6g}, \"bytes_per_particle\": {:.1f}, \"fraction_integration\": {:.3f}, "
      "\"fraction_neighbors\": {:.3f}, \"fraction_forces\": {:.3f}, \"fraction_reaction\": {:.3f}, "
      "\"steps_per_neighbor_build\": {:.1f}, \"max_deviation_from_serial_m\": {:.3g}, \"runs\": {}, "
      "\"spread\": {:.3f}}}",
      r.backend, r.threads, r.particles, r.steps, r.particle_steps_per_s, r.ns_per_particle_step, r.bytes_per_particle,
      r.integration, r.neighbors, r.forces, r.reaction, r.steps_per_build, r.max_deviation_from_serial, r.runs,
      r.spread);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// The first line a shell command prints, or "" (for the JSON's provenance).
std::string first_line_of(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> p(popen(command.c_str(), "r"), pclose);
  char line[256] = {0};
  if (!p || !std::fgets(line, sizeof line, p.get())) return "";
  std::string out(line);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// What the JSON says of where its figures come from: when (UTC), the source checkout's
// commit (with "-dirty" where its source, the docs aside, has uncommitted changes; the
// binary's own source is the checkout it was built from), the Kokkos version and the machine.
std::string provenance_json(const std::string& config_dir, const std::vector<std::string>& sets, long steps,
                            double stir_speed) {
  const std::string repo = "git -C '" + config_dir + "/..' ";
  const std::string commit = first_line_of(repo + "rev-parse --short HEAD 2>/dev/null");
  const bool dirty =
      !commit.empty() &&
      !first_line_of(repo + "status --porcelain -uno -- CMakeLists.txt core kernels render benchmarks 2>/dev/null")
           .empty();
  std::vector<std::string> quoted;
  for (const auto& a : sets) quoted.push_back(fmt::format("\"{}\"", a));
  return fmt::format(
      "  \"date\": \"{}\",\n  \"commit\": \"{}{}\",\n  \"kokkos\": \"{}.{}.{}\",\n  \"cpu\": \"{}\",\n"
      "  \"cores\": {},\n  \"steps\": {},\n  \"stir_speed_m_per_s\": {},\n  \"sets\": [{}],\n",
      first_line_of("date -u +%Y-%m-%d"), commit.empty() ? "unknown" : commit, dirty ? "-dirty" : "",
      KOKKOS_VERSION / 10000, KOKKOS_VERSION / 100 % 100, KOKKOS_VERSION % 100, cpu_model(), first_line_of("nproc"),
      steps, stir_speed, fmt::join(quoted, ", "));
}

// The largest |dx| from Serial a backend may show: OpenMP runs every sum in Serial's order
// (docs/performance.md), so none; another backend rounds otherwise.
double tolerance_for(const std::string& backend, double max_deviation) {
  return backend == "serial" || backend == "openmp" ? 0.0 : max_deviation;
}

std::vector<long> parse_sizes(const std::string& text) {
  std::vector<long> out;
  std::stringstream s(text);
  for (std::string item; std::getline(s, item, ',');) out.push_back(std::lround(std::stod(item)));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"millfire step-throughput benchmark"};
  std::string sizes = "5e3,5e4,5e5,2e6", threads_list = "1,2", json = "step_benchmark.json",
              config_dir = MILLFIRE_CONFIG_DIR;
  long steps = 400;
  double work = 5e7;
  double stir_speed = 1.0;
  long check_steps = 200;
  double max_deviation = 1e-11;
  bool worker = false;
  int threads = 0;
  std::string worker_backends;
  app.add_option("--sizes", sizes, "grain counts (5e3, 5e4, 5e5, 2e6)");
  app.add_option("--threads-list", threads_list, "OpenMP thread counts, one child process each");
  app.add_option("--steps", steps, "steps timed per run, after 50 of warm-up (the same for every N)");
  app.add_option("--work", work, "particle-steps per case: runs = work / (N steps), 1 to 25; median reported");
  app.add_option("--stir-speed", stir_speed, "RMS speed of the grains at the start, m/s (0: at rest as placed)");
  app.add_option("--check-steps", check_steps, "steps of the check against Serial (N <= 5e4; 0 = off)");
  app.add_option("--max-deviation", max_deviation,
                 "largest |dx| from Serial's final state (m) a backend other than OpenMP may show; OpenMP must "
                 "match Serial's bits; beyond it the benchmark exits with 3")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", json, "where to write the table as JSON");
  app.add_option("--config-dir", config_dir, "where configs/scaling_*.toml are");
  bool count_launches = false;
  app.add_flag("--count-launches", count_launches,
               "count each backend's kernel launches and host synchronisations per step at N = 5e3 (no timing)");
  app.add_flag("--worker", worker, "(internal) measure in this process");
  app.add_option("--threads", threads, "(internal) threads of this process");
  app.add_option("--backends", worker_backends,
                 "backends to measure, e.g. cuda,openmp (default: every one compiled in)");
  std::vector<std::string> sets;
  app.add_option("--set", sets,
                 "KEY=VALUE applied to every case's config, repeatable (e.g. contact.particle_particle.friction=0.5)");
  CLI11_PARSE(app, argc, argv);
  std::string set_arguments;
  for (const auto& a : sets) {
    if (a.find('\'') != std::string::npos) {
      std::fprintf(stderr, "--set %s: no single quotes\n", a.c_str());
      return 2;
    }
    set_arguments += fmt::format(" --set '{}'", a);
  }

  if (worker) {
    millfire::KokkosSession kokkos(threads);
    std::stringstream bs(worker_backends);
    std::vector<std::string> backends;
    for (std::string b; std::getline(bs, b, ',');) backends.push_back(b);
    for (long n : parse_sizes(sizes)) {
      const auto config = bench_config(n, config_dir, sets);
      for (const auto& b : backends) {
        const Row r = measure(config, b, steps, work, stir_speed, n <= 50000 ? check_steps : 0);
        fmt::print("ROW {}\n", row_json(r));
        std::fflush(stdout);
      }
    }
    return 0;
  }

  // Parent: one child per OpenMP thread count (Serial and CUDA run in the first child).
  std::vector<std::string> rows;
  auto all = millfire::available_backends();
  if (!worker_backends.empty()) {
    std::vector<std::string> chosen;
    std::stringstream bs(worker_backends);
    for (std::string b; std::getline(bs, b, ',');) {
      if (std::find(all.begin(), all.end(), b) == all.end()) {
        fmt::print(stderr, "--backends: {} is not compiled into this binary (it has {})\n", b, fmt::join(all, ", "));
        return 2;
      }
      chosen.push_back(b);
    }
    all = chosen;
  }
  if (count_launches) {
    millfire::KokkosSession kokkos(threads);
    fmt::print("{:<8} {:<13} {:>6} {:>8} {:>11} {:>13} {:>12}\n", "backend", "step", "steps", "kernels", "reductions",
               "copies->host", "all copies");
    for (const auto& b : all) {
      for (const auto& r : launch_count::count(bench_config(5000, config_dir, sets), b, steps))
        fmt::print("{:<8} {:<13} {:>6} {:>8} {:>11} {:>13} {:>12}\n", r.backend, r.kind, r.steps, r.kernels,
                   r.reductions, r.to_host, r.copies);
    }
    return 0;
  }

  bool first = true;
  std::vector<std::string> deviations;  // rows beyond their tolerance
  fmt::print("millfire step throughput on {} ({})\n", cpu_model(), fmt::format("backends: {}", fmt::join(all, ", ")));
  if (!sets.empty()) fmt::print("every case with: {}\n", fmt::join(sets, ", "));
  if (check_steps > 0)
    fmt::print(
        "vs serial: final positions after {} steps (N <= 5e4); tolerance: openmp 0 (the same bits), other "
        "backends {:g} m; NaN fails\n",
        check_steps, max_deviation);
  fmt::print("{:<8} {:>7} {:>9} {:>14} {:>10} {:>7} {:>9}  {:>6} {:>6} {:>6} {:>6} {:>11}  {}\n", "backend", "threads",
             "N", "particle-st/s", "ns/p-step", "spread", "B/grain", "integ", "neigh", "force", "react", "steps/build",
             "vs serial");
  std::stringstream ts(threads_list);
  for (std::string t; std::getline(ts, t, ',');) {
    std::vector<std::string> here;
    for (const auto& b : all)
      if (b == "openmp" || first) here.push_back(b);
    first = false;
    if (here.empty()) continue;
    const std::string command = fmt::format(
        "OMP_PROC_BIND=false '{}' --worker --threads {} --backends {} --sizes {} "
        "--steps {} --work {} --stir-speed {} --check-steps {} --config-dir '{}'{}",
        argv[0], t, fmt::join(here, ","), sizes, steps, work, stir_speed, check_steps, config_dir, set_arguments);
    FILE* child = popen(command.c_str(), "r");
    if (!child) return 1;
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, child)) {
      std::string line(buffer);
      if (line.rfind("ROW ", 0) != 0) {
        fmt::print("{}", line);
        continue;
      }
      const std::string j = line.substr(4, line.size() - 5);
      rows.push_back(j);
      auto field = [&](const char* key) {
        const size_t a = j.find(fmt::format("\"{}\": ", key)) + std::string(key).size() + 4;
        return j.substr(a, j.find_first_of(",}", a) - a);
      };
      const double dev = std::stod(field("max_deviation_from_serial_m"));
      const std::string backend = field("backend").substr(1, field("backend").size() - 2);
      if (dev >= 0 && !(dev <= tolerance_for(backend, max_deviation)))  // inf (a NaN) fails too
        deviations.push_back(fmt::format("{} ({} threads, N = {}): max |dx| = {:.3g} m from Serial, tolerance {:g} m",
                                         backend, field("threads"), field("particles"), dev,
                                         tolerance_for(backend, max_deviation)));
      fmt::print(
          "{:<8} {:>7} {:>9} {:>14.4g} {:>10.2f} {:>6.0f}% {:>9.0f}  {:>5.0f}% {:>5.0f}% {:>5.0f}% {:>5.0f}% "
          "{:>11.1f}  {}\n",
          field("backend").substr(1, field("backend").size() - 2), field("threads"), field("particles"),
          std::stod(field("particle_steps_per_s")), std::stod(field("ns_per_particle_step")),
          100 * std::stod(field("spread")), std::stod(field("bytes_per_particle")),
          100 * std::stod(field("fraction_integration")), 100 * std::stod(field("fraction_neighbors")),
          100 * std::stod(field("fraction_forces")), 100 * std::stod(field("fraction_reaction")),
          std::stod(field("steps_per_neighbor_build")),
          dev < 0 ? "not checked (N > 5e4)" : fmt::format("max |dx| = {:.2g} m", dev));
      std::fflush(stdout);
    }
    if (pclose(child) != 0) {
      fmt::print(stderr, "millfire_step_benchmark: a worker failed\n");
      return 1;
    }
  }
  std::ofstream out(json);
  out << fmt::format("{{\n{}  \"rows\": [\n    {}\n  ]\n}}\n", provenance_json(config_dir, sets, steps, stir_speed),
                     fmt::join(rows, ",\n    "));
  fmt::print("millfire_step_benchmark: table written to {}\n", json);
  for (const auto& d : deviations) fmt::print(stderr, "millfire_step_benchmark: beyond the tolerance: {}\n", d);
  return deviations.empty() ? 0 : 3;
}
