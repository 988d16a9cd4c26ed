#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "model/config.hpp"
#include "model/config_text.hpp"
#include "model/contact_durations.hpp"
#include "model/grain_sizes.hpp"
#include "model/heat_limits.hpp"
#include "model/neighbor_reach.hpp"
#include "model/vial_motion.hpp"

namespace millfire {
namespace {

using config_text::fail;

// Probability that a draw of the distribution lies within its truncation bounds.
double kept_fraction(const PowderParams& p, const GrainSizeRange& r) {
  auto phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  if (p.distribution == SizeDistribution::normal)
    return phi((r.largest - p.diameter) / p.diameter_sd) - phi((r.smallest - p.diameter) / p.diameter_sd);
  const double s = std::log(p.geometric_sd), m = std::log(p.diameter);
  return phi((std::log(r.largest) - m) / s) - phi((std::log(r.smallest) - m) / s);
}

void validate_grain_sizes(const PowderParams& p) {
  const std::string name = size_distribution_name(p.distribution);
  auto only_for = [&](bool given, const char* key, SizeDistribution d1, SizeDistribution d2) {
    if (given && p.distribution != d1 && p.distribution != d2)
      fail(fmt::format("powder.{}: only for size_distribution = \"{}\"{} (it is \"{}\")", key,
                       size_distribution_name(d1),
                       d1 == d2 ? "" : fmt::format(" or \"{}\"", size_distribution_name(d2)), name));
  };
  using SD = SizeDistribution;
  only_for(p.diameter_sd > 0, "diameter_sd_mm", SD::normal, SD::normal);
  only_for(p.geometric_sd > 0, "geometric_sd", SD::lognormal, SD::lognormal);
  only_for(p.min_diameter > 0, "min_diameter_mm", SD::normal, SD::lognormal);
  only_for(p.max_diameter > 0, "max_diameter_mm", SD::normal, SD::lognormal);
  only_for(!p.table_diameters.empty(), "table_diameters_mm", SD::table, SD::table);
  only_for(!p.table_number_fractions.empty(), "table_number_fractions", SD::table, SD::table);
  if (p.distribution == SD::normal && p.diameter_sd == 0)
    fail("powder.diameter_sd_mm: size_distribution = \"normal\" needs a standard deviation > 0");
  if (p.distribution == SD::lognormal && !(p.geometric_sd > 1))
    fail("powder.geometric_sd: size_distribution = \"lognormal\" needs a geometric standard deviation > 1");
  if (p.distribution == SD::table) {
    if (p.table_diameters.empty() || p.table_diameters.size() != p.table_number_fractions.size())
      fail(
          fmt::format("powder.table_diameters_mm: size_distribution = \"table\" needs as many diameters as "
                      "table_number_fractions ({} and {})",
                      p.table_diameters.size(), p.table_number_fractions.size()));
    double sum = 0;
    for (size_t k = 0; k < p.table_diameters.size(); ++k) {
      if (p.table_diameters[k] == 0) fail("powder.table_diameters_mm: every diameter must be > 0");
      sum += p.table_number_fractions[k];
    }
    if (!(sum > 0)) fail("powder.table_number_fractions: must not all be 0");
    return;
  }
  if (p.distribution == SD::monodisperse) return;
  const GrainSizeRange r = grain_size_range(p);
  if (!(r.smallest > 0))
    fail(fmt::format("powder.min_diameter_mm: the distribution reaches {:g} mm; give min_diameter_mm > 0",
                     r.smallest * 1e3));
  if (!(r.largest > r.smallest))
    fail(fmt::format("powder.max_diameter_mm = {:g}: must be above min_diameter_mm = {:g}", r.largest * 1e3,
                     r.smallest * 1e3));
  const double kept = kept_fraction(p, r);
  if (!(kept >= 1e-3))
    fail(
        fmt::format("powder.min_diameter_mm, max_diameter_mm: only {:.2g} of the {} distribution's draws fall between "
                    "{:g} and {:g} mm; widen them or move diameter_mm between them",
                    kept, name, r.smallest * 1e3, r.largest * 1e3));
}

// What one pair type's keys require of each other (each key's own range is the reader's).
void validate_pair(const std::string& name, const PairParams& p) {
  if (p.rolling_model == RollingModel::epsd && p.rolling_friction <= 0)
    fail("contact." + name +
         ".rolling_model = \"epsd\": the spring's torque is capped at mu_r R* F_n and its stiffness is "
         "2.25 mu_r^2 k_n R*^2; give rolling_friction > 0");
}

}  // namespace

std::vector<std::string> config_warnings(const RunConfig& c) {
  std::vector<std::string> out;
  const double largest_grain = grain_size_range(c.powder).largest;
  if (c.reaction.enabled && c.powder.count > 1 && c.reaction.ignition_distance < largest_grain)
    out.push_back(
        fmt::format("reaction.ignition_distance_mm = {:g} is below the largest grain's diameter ({:g} mm): "
                    "touching grains whose radii add up to more never ignite each other",
                    c.reaction.ignition_distance * 1e3, largest_grain * 1e3));
  for (const auto& check : contact_duration_checks(c))
    if (c.run.time_step > check.contact_duration / 10 * (1 + 1e-9))  // t_c = 10 dt exactly is fine
      out.push_back(
          fmt::format("run.time_step_s = {:g} is above t_c/10 = {:.3g} s for contact.{}: expect a few % error "
                      "in its restitution and duration",
                      c.run.time_step, check.contact_duration / 10, check.pair_name()));
  return out;
}

namespace {
// The heat's materials (docs/model.md section 12): each body's material gives the constants
// the heat needs, and the explicit step stays within the conduction's limit.
const Material& thermal_material(const RunConfig& c, const std::string& name, const std::string& key) {
  const auto it = c.materials.find(name);
  if (it == c.materials.end())
    fail(
        fmt::format("{} = \"{}\": no such material; thermal.enabled needs its constants, in a [materials.{}] "
                    "table",
                    key, name, name));
  return it->second;
}
void require_thermal_constant(double value, const std::string& material, const char* constant, const std::string& key) {
  if (!(value > 0))
    fail(
        fmt::format("materials.{}.{}: thermal.enabled needs it for {} = \"{}\"; give it in [materials.{}] (or "
                    "thermal.enabled = false)",
                    material, constant, key, material, material));
}

void validate_thermal(const RunConfig& c) {
  if (c.reaction.enabled && c.reaction.spread == "thermal" && !c.thermal.enabled)
    fail(
        "reaction.spread = \"thermal\": a grain's own temperature moves only with the heat; set "
        "thermal.enabled = true (or spread = \"distance\")");
  if (!c.thermal.enabled) return;
  if (c.thermal.dissipation_heats && !(c.output.dissipation_interval > 0))
    fail(
        "output.dissipation_interval_ms = 0: thermal.dissipation_heats needs the dissipation accounted; set it > 0 "
        "(or thermal.dissipation_heats = false)");
  const Material& powder = thermal_material(c, c.powder.material, "powder.material");
  require_thermal_constant(powder.heat_capacity, c.powder.material, "heat_capacity_J_per_kg_K", "powder.material");
  require_thermal_constant(powder.thermal_conductivity, c.powder.material, "thermal_conductivity_W_per_m_K",
                           "powder.material");
  const Material& vial = thermal_material(c, c.vial.material, "vial.material");
  require_thermal_constant(vial.thermal_conductivity, c.vial.material, "thermal_conductivity_W_per_m_K",
                           "vial.material");
  double partner_conductivity = std::max(
      powder.thermal_conductivity, effective_conductivity(powder.thermal_conductivity, vial.thermal_conductivity));
  for (size_t i = 0; i < c.balls.size(); ++i) {
    const std::string key = fmt::format("ball[{}].material", i);
    const Material& m = thermal_material(c, c.balls[i].material, key);
    require_thermal_constant(m.heat_capacity, c.balls[i].material, "heat_capacity_J_per_kg_K", key);
    require_thermal_constant(m.thermal_conductivity, c.balls[i].material, "thermal_conductivity_W_per_m_K", key);
    partner_conductivity =
        std::max(partner_conductivity, effective_conductivity(powder.thermal_conductivity, m.thermal_conductivity));
  }
  if (c.thermal.vial_heat_capacity > 0) {
    // The lumped vial's update: every grain and ball on its walls at once, each at its limit.
    double largest_ball = 0;
    for (const auto& b : c.balls) largest_ball = std::max(largest_ball, 0.5 * b.diameter);
    const double k =
        effective_conductivity(std::max(powder.thermal_conductivity, partner_conductivity), vial.thermal_conductivity);
    const double conductance = 2 * k *
                               (c.powder.count * 0.5 * grain_size_range(c.powder).largest +
                                static_cast<double>(c.balls.size()) * largest_ball);
    if (c.run.time_step * conductance > c.thermal.vial_heat_capacity * (1 + 1e-9))
      fail(fmt::format(
          "thermal.vial_heat_capacity_J_per_K = {:g}: too small for the step (every body on the walls could take "
          "it past their temperature in a step of {:g} s); it must be >= dt sum H = {:.3g} J/K, or 0 (held)",
          c.thermal.vial_heat_capacity, c.run.time_step, c.run.time_step * conductance));
  }
  if (c.powder.count == 0) return;
  // The smallest grain's explicit update (model/heat_limits.hpp).
  const double a = 0.5 * grain_size_range(c.powder).smallest;
  const double limit =
      conduction_time_step_limit(a, grain_density(c.powder), powder.heat_capacity, partner_conductivity);
  if (c.run.time_step > limit * (1 + 1e-9))
    fail(
        fmt::format("run.time_step_s = {:g}: too large for the heat's conduction (the smallest grain, {:g} mm, "
                    "could exchange more heat in a step than takes it to its partners' temperature); dt must be <= "
                    "m c_p / (2 Z k_eff a) = {:.3g} s: lower time_step_s, or thermal.enabled = false",
                    c.run.time_step, 2 * a * 1e3, limit));
}

}  // namespace

void validate(const RunConfig& c) {
  if (c.motion.model == "table") make_vial_motion(c.motion);  // the table read and checked, as a run reads it
  const double Rv = 0.5 * c.vial.diameter, Lh = 0.5 * c.vial.length;
  if (c.balls.empty() && c.powder.count == 0) fail("ball, powder.count: nothing to simulate; add a [[ball]] or powder");
  for (size_t i = 0; i < c.balls.size(); ++i)
    if (0.5 * c.balls[i].diameter >= std::min(Rv, Lh))
      fail(fmt::format(
          "ball[{}].diameter_mm = {:g}: the ball does not fit in the vial (diameter {:g} mm, length {:g} mm)", i,
          c.balls[i].diameter * 1e3, c.vial.diameter * 1e3, c.vial.length * 1e3));
  for (size_t i = 0; i < c.balls.size(); ++i) {
    const auto& b = c.balls[i];
    if (!b.placed) continue;
    const double a = 0.5 * b.diameter;
    if (std::hypot(b.position[1], b.position[2]) + a > Rv || std::fabs(b.position[0]) + a > Lh)
      fail(
          fmt::format("ball[{}].position_mm: the ball overlaps the vial wall; move it inside (radius {:g} mm, "
                      "half-length {:g} mm)",
                      i, Rv * 1e3, Lh * 1e3));
    for (size_t j = 0; j < i; ++j) {
      const auto& o = c.balls[j];
      if (!o.placed) continue;
      const double d =
          std::hypot(b.position[0] - o.position[0], b.position[1] - o.position[1], b.position[2] - o.position[2]);
      if (d < a + 0.5 * o.diameter)
        fail(
            fmt::format("ball[{}].position_mm: overlaps ball[{}] (centres {:g} mm apart, radii sum {:g} mm); "
                        "move them apart",
                        i, j, d * 1e3, (a + 0.5 * o.diameter) * 1e3));
    }
  }
  for (int t = 0; t < pair_type_count; ++t) validate_pair(pair_names[t], c.contact.pair[t]);
  validate_grain_sizes(c.powder);
  const GrainSizeRange grains = grain_size_range(c.powder);
  if (c.powder.count > 0 && 0.5 * grains.largest >= std::min(Rv, Lh))
    fail(fmt::format("powder.diameter_mm: a grain of {:g} mm does not fit in the vial", grains.largest * 1e3));
  // Rough capacity check: random placement cannot exceed ~30 % volume fraction.
  double solid = 0;
  for (auto& b : c.balls) solid += M_PI / 6 * std::pow(b.diameter, 3);
  if (c.powder.distribution == SizeDistribution::monodisperse) {
    solid += c.powder.count * M_PI / 6 * std::pow(c.powder.diameter, 3);
  } else if (c.powder.count > 0) {
    // The grains' volume from their draws (from a million of them, scaled, for more).
    PowderParams sample = c.powder;
    sample.count = std::min(c.powder.count, 1000000);
    double drawn = 0;
    for (double d : grain_diameters(sample, c.run.seed)) drawn += M_PI / 6 * d * d * d;
    solid += drawn * (static_cast<double>(c.powder.count) / sample.count);
  }
  const double vial_volume = M_PI * Rv * Rv * c.vial.length;
  if (solid > 0.3 * vial_volume)
    fail(
        fmt::format("powder.count = {}: bodies fill {:.0f} % of the vial, too much for an overlap-free start "
                    "(at most 30 %); use fewer or smaller grains or a larger vial",
                    c.powder.count, 100 * solid / vial_volume));
  if (c.motion.model == "table" && c.motion.table_file.empty())
    fail("motion.table_file: the table model needs a CSV file (t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad)");

  // The neighbour list's grid numbers its cells with an int, and its rows live in memory.
  if (c.powder.count > 0) {
    const double cells = neighbor_grid_cells(c), entries = neighbor_list_entries(c);
    if (cells > 2e9)
      fail(
          fmt::format("neighbors.skin_mm = {:g}: the neighbour grid's cells of {:.3g} mm (interaction radius + skin) "
                      "would number {:.3g} over the vial, more than 2e9; raise neighbors.skin_mm",
                      c.neighbors.skin * 1e3, (interaction_radius_of(c) + c.neighbors.skin) * 1e3, cells));
    if (entries * 4 > 32e9)
      fail(
          fmt::format("neighbors.skin_mm = {:g}: each grain would list about {:.3g} neighbours, {:.3g} GB for the "
                      "list; lower neighbors.skin_mm (or reaction.ignition_distance_mm)",
                      c.neighbors.skin * 1e3, entries / c.powder.count, entries * 4 / 1e9));
  }
  const double steps = c.run.end_time / c.run.time_step;
  if (steps > 1e12)
    fail(
        fmt::format("run.end_time_s = {:g}: {:.3g} steps of run.time_step_s = {:g}, more than any run can take "
                    "(1e12); shorten the run",
                    c.run.end_time, steps, c.run.time_step));
  // dt against the shortest contact duration of every pair type (docs/model.md section 4).
  for (const auto& check : contact_duration_checks(c)) {
    if (c.run.time_step > check.contact_duration / 5 * (1 + 1e-9))
      fail(fmt::format(
          "run.time_step_s = {:g}: too large for contact.{} (t_c = {:.3g} s{}); dt must be <= t_c/5 = {:.3g} "
          "s: lower time_step_s or {}",
          c.run.time_step, check.pair_name(), check.contact_duration,
          check.hertz ? fmt::format(" for a {:g} m/s Hertz impact", hertz_check_speed) : "", check.contact_duration / 5,
          check.hertz ? "give the bodies softer materials (a lower youngs_modulus_GPa)" : "raise contact_duration_us"));
    // The dashpot is explicit: a step must not take away more than the velocity it damps,
    // dt g_n/m* <= 1 (it is unstable beyond 2).
    const double damping_rate = check.damping / check.reduced_mass;
    if (c.run.time_step * damping_rate > 1 + 1e-9)
      fail(
          fmt::format("run.time_step_s = {:g}: too large for the damping of contact.{} (g_n/m* = {:.3g} 1/s); "
                      "dt must be <= m*/g_n = {:.3g} s: lower time_step_s, or give contact.{} a higher restitution "
                      "or a lower damping_kg_per_s",
                      c.run.time_step, check.pair_name(), damping_rate, 1 / damping_rate, check.pair_name()));
    // A linear law's spring must outgrow the cohesion, whose pull grows as 2 pi r k d at
    // small overlap: k_n of the lightest bodies against the widest contact.
    const PairParams& p = c.contact[check.type];
    const double cohesion_stiffness = 2 * M_PI * check.widest_contact_radius * p.cohesion_energy_density;
    if (p.form != PairForm::hertz && cohesion_stiffness >= check.stiffness)
      fail(fmt::format(
          "contact.{}.cohesion_energy_density_J_m3 = {:g}: the cohesion's pull grows faster with the overlap "
          "({:.3g} N/m) than the spring's push (k_n = {:.3g} N/m), so the contact would not hold the bodies "
          "apart; it must be below {:.3g}, or use model = \"hertz\"",
          check.pair_name(), p.cohesion_energy_density, cohesion_stiffness, check.stiffness,
          check.stiffness / (2 * M_PI * check.widest_contact_radius)));
  }
  if (c.reaction.enabled) {
    const auto& r = c.reaction;
    if (r.maximum_temperature <= r.initial_temperature)
      fail("reaction.maximum_temperature_K: must exceed initial_temperature_K");
    if (r.ignition_temperature <= r.initial_temperature)
      fail(
          "reaction.ignition_temperature_K: must exceed initial_temperature_K (or a fresh particle would ignite its "
          "neighbours)");
    if (r.ignition_temperature > r.maximum_temperature)
      fail(fmt::format(
          "reaction.ignition_temperature_K = {:g}: above maximum_temperature_K = {:g}, so no particle could "
          "ever ignite another; raise maximum_temperature_K (docs/model.md section 6)",
          r.ignition_temperature, r.maximum_temperature));
    if (c.powder.count == 0) fail("reaction.enabled: there is no powder to react; set powder.count or enabled = false");
    if (r.start == IgnitionStart::dose && !(r.critical_dose > 0))
      fail("reaction.critical_dose_J: start = \"dose\" needs the dose at which a grain ignites (> 0 J)");
    if (r.start == IgnitionStart::dose && !(c.output.dissipation_interval > 0))
      fail(
          "output.dissipation_interval_ms = 0: start = \"dose\" needs the dissipation accounted; set it > 0 (or "
          "another reaction.start)");
  }
  validate_thermal(c);
  if (c.render.end_time <= c.render.start_time) fail("render.end_time_s: must be after render.start_time_s");
}

}  // namespace millfire
