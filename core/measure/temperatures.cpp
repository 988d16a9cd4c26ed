#include "measure/temperatures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "io/atomic_file.hpp"
#include "measure/pyrometers.hpp"

namespace millfire {
namespace {

std::string cell(double x) { return std::isfinite(x) ? fmt::format("{:.6f}", x) : "nan"; }

}  // namespace

void Temperatures::observe(const HostState& state, const RigidKinematics&) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  double sum = 0, hottest = none, hottest_unignited = none, hottest_ball = none;
  for (size_t i = 0; i < state.temperature.size(); ++i) {
    const double t = state.temperature[i];
    sum += t;
    hottest = std::isnan(hottest) ? t : std::max(hottest, t);
    if (i < state.ignition_time.size() && state.ignition_time[i] < 0)
      hottest_unignited = std::isnan(hottest_unignited) ? t : std::max(hottest_unignited, t);
  }
  for (double t : state.ball_temperature) hottest_ball = std::isnan(hottest_ball) ? t : std::max(hottest_ball, t);
  const double mean = state.temperature.empty() ? none : sum / static_cast<double>(state.temperature.size());
  const double vial = state.vial_temperature.size() == 2 ? state.vial_temperature[1] : none;
  add_row(state.time, fmt::format("{:.7f},{},{},{},{},{},{}\n", state.time, cell(mean), cell(hottest),
                                  cell(hottest_unignited), glowing_grains(state), cell(hottest_ball), cell(vial)));
}

void Temperatures::finish(const std::filesystem::path& run_dir) {
  AtomicFile f(run_dir / "thermal.csv");
  f.write("time_s,grain_mean_K,grain_max_K,unignited_grain_max_K,grains_above_873K,ball_max_K,vial_K\n");
  for (const auto& row : rows()) f.write(row);
  f.commit();
}

}  // namespace millfire
