#include "measure/pyrometers.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/atomic_file.hpp"

namespace millfire {
namespace {

constexpr double planck_h = 6.62607015e-34, light_c = 2.99792458e8, boltzmann_k = 1.380649e-23;
constexpr double c1 = 2 * planck_h * light_c * light_c, c2 = planck_h * light_c / boltzmann_k;  // c2 in m K

// Bisection of a function increasing in T over (lo, hi); NaN if the target is outside.
template <class F>
double solve_increasing(F f, double target, double lo, double hi) {
  if (!(f(lo) <= target && target <= f(hi))) return NAN;
  for (int i = 0; i < 200 && hi - lo > 1e-9 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::string cell(double x) { return std::isfinite(x) ? fmt::format("{:.2f}", x) : std::string(); }

}  // namespace

double planck_radiance(double l, double T) { return c1 / std::pow(l, 5) / std::expm1(c2 / (l * T)); }

double ratio_temperature(double ratio, double l1, double l2) {
  if (!(ratio > 0)) return NAN;
  // log ratio: the ratio spans hundreds of decades between 100 K and 20000 K
  auto log_ratio = [&](double T) { return std::log(planck_radiance(l1, T) / planck_radiance(l2, T)); };
  return solve_increasing(log_ratio, std::log(ratio), 100, 20000);
}

double brightness_temperature(double radiance, double l) {
  if (!(radiance > 0)) return NAN;
  return c2 / (l * std::log1p(c1 / (std::pow(l, 5) * radiance)));  // Planck inverted exactly
}

Pyrometer::Pyrometer(const PyrometerSpec& spec, const StrokeAxis& stroke)
    : spec_(spec), centre_(stroke.lab_point(spec.spot_centre)),
      direction_((stroke.mean_orientation * spec.view_direction).normalized()) {}

PyrometerReading Pyrometer::read(const HostState& s, const RigidKinematics& vial) const {
  PyrometerReading r;
  const double l1 = spec_.wavelength_1, l2 = spec_.wavelength_2, e = spec_.emissivity;
  const double spot_area = M_PI * spec_.spot_radius * spec_.spot_radius;
  double s1 = 0, s2 = 0, area = 0;
  const size_t n = s.temperature.size();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d lab =
        vial.orientation *
            Eigen::Vector3d(s.powder_position[3 * i], s.powder_position[3 * i + 1], s.powder_position[3 * i + 2]) +
        vial.position;
    const Eigen::Vector3d off = lab - centre_;
    if ((off - off.dot(direction_) * direction_).squaredNorm() > spec_.spot_radius * spec_.spot_radius) continue;
    const double a = i < s.powder_radius.size() ? s.powder_radius[i] : 0.3e-3, T = s.temperature[i];
    const double grain_area = M_PI * a * a;
    s1 += e * grain_area * planck_radiance(l1, T);
    s2 += e * grain_area * planck_radiance(l2, T);
    area += grain_area;
    if (T >= spec_.min_temperature) {
      ++r.hot_grains;
      r.fill += grain_area / spot_area;
    }
  }
  double T = NAN;
  if (spec_.model == PyrometerModel::ratio) {
    if (s2 >= spec_.min_fill * spot_area * e * planck_radiance(l2, spec_.min_temperature))
      T = ratio_temperature(s1 / s2, l1, l2);
  } else if (area > 0) {
    T = brightness_temperature(s1 / (e * std::max(spot_area, area)), l1);
  }
  if (T >= spec_.min_temperature && T <= spec_.max_temperature) r.temperature = T;
  return r;
}

long glowing_grains(const HostState& state) {
  long glowing = 0;
  for (double t : state.temperature) glowing += t >= glowing_temperature_K;
  return glowing;
}

Pyrometers::Pyrometers(const PyrometerParams& params, const StrokeAxis& stroke)
    : RowsOnATimeGrid(std::max(0.0, params.start_time), params.interval), params_(params), stroke_(stroke) {
  for (const auto& spec : params.instruments) instruments_.emplace_back(spec, stroke);
}

void Pyrometers::observe(const HostState& state, const RigidKinematics& vial) {
  std::string row = fmt::format("{:.7f},{:.7g}", state.time, stroke_.stroke_position(vial));
  for (const auto& p : instruments_) {
    const PyrometerReading r = p.read(state, vial);
    row += fmt::format(",{},{},{:.4g}", cell(r.temperature), r.hot_grains, r.fill);
  }
  add_row(state.time, row + "\n");
}

void Pyrometers::finish(const std::filesystem::path& run_dir) {
  AtomicFile f(run_dir / "pyrometers.csv");
  std::string header = "time_s,vial_stroke_position_m";
  for (const auto& p : instruments_) header += fmt::format(",{0}_temperature_K,{0}_hot_grains,{0}_fill", p.spec().name);
  f.write(header + "\n");
  for (const auto& row : rows()) f.write(row);
  f.commit();
}

}  // namespace millfire
