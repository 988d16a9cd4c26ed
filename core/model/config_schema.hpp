#pragma once
// The one list of config keys. A visitor walks it to read, write or document a config,
// so the three never disagree. Units are in the key names (length_mm, mass_g, ...);
// `scale` converts the written number to SI.
//
// A visitor has, for a key: real, reals, integer, integer_u64, boolean, text, choice, point,
// ignition_start; for a section: section; for the tables within it: table (one named
// table), named_tables (a table of tables the config names, [materials.NAME]) and
// table_array (an array of tables, [[ball]]); and given(key), whether the table being read
// names the key (false for a visitor that does not read).
#include <initializer_list>
#include <string>
#include <utility>

#include "model/parameters.hpp"

namespace millfire::config_schema {

// The values a key may take, in its written unit: [low, high], low itself excluded where
// `open_low`, high where `open_high`, and 0 as well where `or_zero` (a key that 0 turns off
// or leaves to its default). Every number is physical: a ball is millimetres, not 1e-324 m.
struct Bound {
  double low, high;
  bool open_low = false, or_zero = false, open_high = false;
  bool admits(double x) const {
    return (or_zero && x == 0) || ((open_low ? x > low : x >= low) && (open_high ? x < high : x <= high));
  }
};
constexpr Bound within(double low, double high) { return {low, high, false, false, false}; }
constexpr Bound above(double low, double high) { return {low, high, true, false, false}; }
constexpr Bound zero_or(double low, double high) { return {low, high, false, true, false}; }
constexpr Bound half_open(double low, double high) { return {low, high, false, false, true}; }

// Whether a key of a table applies, given the keys visited before it: always, or while a
// condition holds. A reader refuses a key given where it does not apply (with `otherwise`:
// why, and the fix) and one missing where it is `required`; a writer leaves out a key that
// does not apply, and one at its off value (0, or its first choice) where `left_out_when_off`;
// the reference says `when` it applies.
struct Applies {
  bool holds = true;
  std::string when;       // "with model = \"linear\"": for the reference and the errors
  std::string otherwise;  // the error's text where the key is given but does not apply
  bool required = false;  // no default: it must be given where it applies
  bool left_out_when_off = false;
};
inline Applies left_out_when_off() {
  Applies a;
  a.left_out_when_off = true;
  return a;
}
inline Applies applies_if(bool holds, std::string when, std::string otherwise) {
  Applies a;
  a.holds = holds;
  a.when = std::move(when);
  a.otherwise = std::move(otherwise);
  return a;
}

// ---- a pair type's table, [contact.PAIR] (docs/model.md section 4) ---------------------

// The normal law's parameters: the linear law takes e and t_c, or k_n and g_n (the raw form,
// chosen by naming either); Hertz's law takes e only.
inline Applies normal_law_keys(const std::string& table, PairForm form, std::initializer_list<PairForm> forms,
                               const char* when, bool required = false) {
  Applies a;
  a.holds = false;
  for (PairForm f : forms) a.holds = a.holds || f == form;
  a.when = when;
  a.required = required;
  a.otherwise = form == PairForm::hertz
                    ? "model = \"hertz\" takes restitution only (its stiffness, contact duration and Mindlin's "
                      "tangential spring follow from the bodies' materials and e); remove the key, or replace the "
                      "whole table: --set '" +
                          table + "={ model = \"hertz\", restitution = 0.5 }'"
                    : "give either restitution + contact_duration_us or stiffness_N_per_m + damping_kg_per_s, not "
                      "both";
  return a;
}

inline constexpr Bound restitution_range = above(0, 1);
inline constexpr Bound contact_duration_range = within(1e-6, 1e6);  // us
inline constexpr Bound stiffness_range = within(1e-6, 1e15);        // N/m
inline constexpr Bound damping_range = within(0, 1e12);             // kg/s
inline constexpr Bound friction_range = within(0, 10);
// Above 1 the tangential spring oscillates faster than the time step resolves.
inline constexpr Bound tangential_stiffness_ratio_range = within(0, 1);
inline constexpr Bound tangential_damping_ratio_range = within(0, 1e3);
inline constexpr Bound rolling_damping_range = within(0, 10);
inline constexpr Bound cohesion_energy_density_range = within(0, 1e12);  // J/m^3

template <class Visitor>
void visit_pair(Visitor& v, const std::string& table, PairParams& p) {
  using F = PairForm;
  std::string model = p.form == F::hertz ? "hertz" : "linear";
  v.choice("model", model, {"linear", "hertz"},
           "normal force law: Eq. (1), or Hertz's (its stiffness from the two bodies' materials, restitution its "
           "only key, Mindlin's tangential spring where there is friction)",
           left_out_when_off());
  if (model == "hertz")
    p.form = F::hertz;
  else if (p.form == F::hertz)
    p.form = F::restitution_duration;
  if (p.form != F::hertz && (v.given("stiffness_N_per_m") || v.given("damping_kg_per_s")))
    p.form = F::stiffness_damping;
  const char* raw_form = "in the raw form (stiffness_N_per_m and damping_kg_per_s, instead of e and t_c)";
  v.real("restitution", p.restitution, 1, restitution_range, "coefficient of restitution e",
         normal_law_keys(table, p.form, {F::restitution_duration, F::hertz}, "unless in the raw form"));
  v.real("contact_duration_us", p.contact_duration, 1e-6, contact_duration_range, "contact duration t_c (us)",
         normal_law_keys(table, p.form, {F::restitution_duration}, "with model = \"linear\", unless in the raw form"));
  v.real("stiffness_N_per_m", p.stiffness, 1, stiffness_range, "k_n (N/m)",
         normal_law_keys(table, p.form, {F::stiffness_damping}, raw_form, true));
  v.real("damping_kg_per_s", p.damping, 1, damping_range, "g_n (kg/s)",
         normal_law_keys(table, p.form, {F::stiffness_damping}, raw_form, true));

  v.real("friction", p.friction, 1, friction_range,
         "Coulomb coefficient mu of the tangential force; 0 = frictionless (the paper's model)");
  const Applies linear_tangential =
      normal_law_keys(table, p.form, {F::restitution_duration, F::stiffness_damping}, "with model = \"linear\"");
  v.real("tangential_stiffness_ratio", p.tangential_stiffness_ratio, 1, tangential_stiffness_ratio_range,
         "k_t / k_n of the tangential spring: 2/7 gives it the normal period, above 1 it outruns the time step",
         linear_tangential);
  v.real("tangential_damping_ratio", p.tangential_damping_ratio, 1, tangential_damping_ratio_range,
         "g_t / g_n of the tangential dashpot", linear_tangential);

  v.real("rolling_friction", p.rolling_friction, 1, friction_range,
         "rolling resistance mu_r: a torque mu_r R* F_n against the relative spin (or that torque's limit, epsd)");
  std::string rolling = p.rolling_model == RollingModel::epsd ? "epsd" : "constant";
  v.choice("rolling_model", rolling, {"constant", "epsd"},
           "rolling resistance: a constant torque (type A), or an elastic-plastic spring-dashpot (k_r = 2.25 "
           "mu_r^2 k_n R*^2) against the relative rolling",
           left_out_when_off());
  p.rolling_model = rolling == "epsd" ? RollingModel::epsd : RollingModel::constant;
  v.real("rolling_damping_ratio", p.rolling_damping_ratio, 1, rolling_damping_range,
         "the rolling dashpot's fraction of critical damping eta_r",
         applies_if(p.rolling_model == RollingModel::epsd, "with rolling_model = \"epsd\"",
                    "only the spring-dashpot rolling resistance has a dashpot; set rolling_model = \"epsd\" or "
                    "remove rolling_damping_ratio"));

  v.real("cohesion_energy_density_J_m3", p.cohesion_energy_density, 1, cohesion_energy_density_range,
         "SJKR cohesion: an attraction k A over the contact area A while the surfaces overlap (J/m^3); 0 = none",
         left_out_when_off());
}

// ---- a material, [materials.NAME] ------------------------------------------------------

inline constexpr Bound youngs_modulus_range = within(1e-6, 1e4);  // GPa
// An incompressible solid (nu = 0.5) has no Hertz modulus.
inline constexpr Bound poisson_ratio_range = half_open(0, 0.5);
inline constexpr Bound heat_capacity_range = zero_or(1, 1e5);            // J/(kg K)
inline constexpr Bound thermal_conductivity_range = zero_or(1e-4, 1e4);  // W/(m K)

template <class Visitor>
void visit_material(Visitor& v, Material& m) {
  Applies new_material;  // a built-in material has both; a new one gives both
  new_material.required = m.youngs_modulus == 0;
  if (new_material.required) new_material.when = "for a material that is not built in";
  v.real("youngs_modulus_GPa", m.youngs_modulus, 1e9, youngs_modulus_range, "Young's modulus E (GPa)", new_material);
  v.real("poisson_ratio", m.poisson_ratio, 1, poisson_ratio_range, "Poisson's ratio nu", new_material);
  v.real("heat_capacity_J_per_kg_K", m.heat_capacity, 1, heat_capacity_range,
         "specific heat capacity c_p (J/(kg K)), for the heat; 0: not given", left_out_when_off());
  v.real("thermal_conductivity_W_per_m_K", m.thermal_conductivity, 1, thermal_conductivity_range,
         "thermal conductivity k (W/(m K)), for the heat; 0: not given", left_out_when_off());
}

// ---- a ball, [[ball]] ------------------------------------------------------------------

inline constexpr Bound ball_mass_range = within(1e-6, 1e6);       // g
inline constexpr Bound ball_diameter_range = within(0.01, 1000);  // mm

template <class Visitor>
void visit_ball(Visitor& v, BallParams& b) {
  v.real("mass_g", b.mass, 1e-3, ball_mass_range, "mass of the ball (g)");
  v.real("diameter_mm", b.diameter, 1e-3, ball_diameter_range, "diameter of the ball (mm)");
  v.text("material", b.material, "material of the ball, for Hertz contacts (a name in [materials])");
  v.point("position_mm", b.position, b.placed, 1e-3, "random",
          "start [x, y, z] (mm, vial frame); must lie inside the vial, clear of other balls");
}

// ---- the whole config ------------------------------------------------------------------

template <class Visitor>
void visit(Visitor& v, RunConfig& c) {
  v.section("run", "length of the run and its time step");
  v.real("end_time_s", c.run.end_time, 1, above(0, 1e6), "simulated time at which the run ends (s)");
  v.real("time_step_s", c.run.time_step, 1, within(1e-12, 1e-3),
         "Verlet time step dt (s); must be <= t_c/5 for every pair type");
  v.integer_u64("seed", c.run.seed, "seed of the initial placement and of the first ignited particle");

  v.section("vial", "inner geometry of the flat-ended cylinder");
  v.real("length_mm", c.vial.length, 1e-3, within(1, 1e4), "inner length (mm)");
  v.real("diameter_mm", c.vial.diameter, 1e-3, within(1, 1e4), "inner diameter (mm)");
  v.text("material", c.vial.material, "material of the vial, for Hertz contacts (a name in [materials])");

  v.section("motion", "prescribed rigid motion of the vial (docs/model.md section 2)");
  v.choice("model", c.motion.model, {"spex8000", "harmonic", "table"}, "motion model");
  v.real("frequency_hz", c.motion.frequency, 1, within(1e-3, 1e4), "vial frequency (Hz)");
  v.real("arm_length_mm", c.motion.arm_length, 1e-3, within(1, 1e5), "spex8000: fulcrum to vial centre (mm, assumed)");
  v.real("stroke_amplitude_mm", c.motion.stroke_amplitude, 1e-3, within(0, 1e4),
         "axial stroke amplitude (mm): R psi0 for spex8000, a for harmonic (assumed)");
  v.real("vertical_amplitude_mm", c.motion.vertical_amplitude, 1e-3, within(0, 1e4),
         "spex8000: amplitude Az of z = Az sin(2wt + phi) (mm, assumed)");
  v.real("vertical_phase_rad", c.motion.vertical_phase, 1, within(-1e3, 1e3), "spex8000: phase phi (rad)");
  v.text("table_file", c.motion.table_file,
         "table: CSV with columns t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad over one period (relative to the config)");

  v.table_array("ball", "array of tables, one [[ball]] per milling ball (default: one)", c.balls,
                [&](BallParams& b) { visit_ball(v, b); });

  v.section("powder", "the reactive grains: one size, or a size distribution (docs/model.md section 3)");
  v.integer("count", c.powder.count, 0, "number of grains");
  v.real("mass_g", c.powder.mass, 1e-3, within(1e-18, 1e3), "mass of a grain of diameter_mm (g)");
  v.real("diameter_mm", c.powder.diameter, 1e-3, within(1e-4, 100),
         "diameter of the grains (mm); normal: the mean; lognormal: the median");
  {
    std::string sizes = size_distribution_name(c.powder.distribution);
    v.choice("size_distribution", sizes, {"monodisperse", "normal", "lognormal", "table"},
             "grain sizes: one diameter, or drawn per grain (seeded by run.seed)");
    c.powder.distribution = size_distribution_from(sizes);
  }
  v.real("diameter_sd_mm", c.powder.diameter_sd, 1e-3, within(0, 100), "normal: standard deviation (mm)");
  v.real("geometric_sd", c.powder.geometric_sd, 1, zero_or(1, 10), "lognormal: geometric standard deviation (> 1)");
  v.real("min_diameter_mm", c.powder.min_diameter, 1e-3, zero_or(1e-4, 100),
         "normal, lognormal: smallest diameter drawn (mm); 0: mean - 3 sd, or median / gsd^3");
  v.real("max_diameter_mm", c.powder.max_diameter, 1e-3, zero_or(1e-4, 100),
         "normal, lognormal: largest diameter drawn (mm); 0: mean + 3 sd, or median * gsd^3");
  v.reals("table_diameters_mm", c.powder.table_diameters, 1e-3, "table: the diameters (mm)");
  v.reals("table_number_fractions", c.powder.table_number_fractions, 1,
          "table: how many grains of each diameter, relative (number fractions)");
  v.real("density_g_per_cm3", c.powder.density, 1e3, zero_or(0.01, 30),
         "density of the grains (g/cm^3), which gives every grain's mass; 0: that of a grain of mass_g and "
         "diameter_mm");
  v.text("material", c.powder.material, "material of the grains, for Hertz contacts (a name in [materials])");

  v.section("contact",
            "the normal force per pair type: Eq. (1), linear spring-dashpot, or Hertz (docs/model.md section 4)");
  v.boolean("clamp_attraction", c.contact.clamp_attraction, "clamp the normal force at >= 0 (no dashpot pull)");
  for (int p = 0; p < pair_type_count; ++p) {
    const std::string table = std::string("contact.") + pair_names[p];
    v.table(pair_names[p], [&] { visit_pair(v, table, c.contact.pair[p]); });
  }
  v.named_tables("materials",
                 "elastic and thermal constants of a material that vial.material, ball.material or "
                 "powder.material names (Hertz contacts, the heat)",
                 c.materials, [&](Material& m) { visit_material(v, m); });

  v.section("neighbors", "Verlet list built through the cell grid");
  v.real("skin_mm", c.neighbors.skin, 1e-3, above(0, 100),
         "list radius beyond max(2 a_max, d_ig) (mm), a_max the largest grain radius");
  v.integer("reorder_every_builds", c.neighbors.reorder_every_builds, 0,
            "store the grains in space order every n-th list build, for memory locality (0: never; results "
            "differ in the last bits only)");

  v.section("settling", "static equilibrium before the motion starts (docs/model.md section 7)");
  v.choice("placement", c.settling.placement, {"random"}, "random sequential placement (seeded)");
  v.real("max_time_s", c.settling.max_time, 1, above(0, 1e6), "longest settling before a warning (s)");
  v.real("kinetic_energy_per_body_J", c.settling.kinetic_energy_per_body, 1, within(1e-30, 1e3),
         "settled when the mean kinetic energy per body is below this (J)");
  v.real("drag_per_s", c.settling.drag, 1, within(0, 1e9),
         "velocity drag while settling only, v *= exp(-drag dt) per step (1/s): frictionless grains slosh otherwise");

  v.section("reaction", "JMAE kinetics and ignition spreading (docs/model.md section 6)");
  v.boolean("enabled", c.reaction.enabled, "ignite and follow the reaction");
  v.real("rate_constant", c.reaction.rate_constant, 1, within(1e-12, 1e12), "k of Eq. (2)");
  v.real("avrami_exponent", c.reaction.avrami_exponent, 1, within(0.1, 10), "n of Eq. (2)");
  v.real("time_unit_s", c.reaction.time_unit, 1, within(1e-9, 1e6), "unit t_unit of time in Eq. (2) (s)");
  v.real("initial_temperature_K", c.reaction.initial_temperature, 1, within(1, 1e4), "T0 (K)");
  v.real("maximum_temperature_K", c.reaction.maximum_temperature, 1, within(1, 1e5), "T_max reached at alpha = 1 (K)");
  v.real("ignition_temperature_K", c.reaction.ignition_temperature, 1, within(1, 1e5), "T_ig (K)");
  v.real("ignition_distance_mm", c.reaction.ignition_distance, 1e-3, within(1e-4, 100), "d_ig, centre distance (mm)");
  v.integer("check_interval_steps", c.reaction.check_interval_steps, 1, "ignition rule checked every m steps");
  v.real("ignition_start_time_s", c.reaction.ignition_start_time, 1, within(0, 1e6), "t_ign0: first ignition (s)");
  v.ignition_start("start", c.reaction.start,
                   "first particle: random (seeded) or hardest_hit (by the ball, last cycle), both at t_ign0; or "
                   "dose: the first whose dose reaches critical_dose_J, when it does");
  v.real("critical_dose_J", c.reaction.critical_dose, 1, zero_or(1e-30, 1e6),
         "start = \"dose\": the dose (J) at which a grain ignites");
  v.choice("spread", c.reaction.spread, {"distance", "thermal"},
           "how the reaction spreads: distance (a grain within ignition_distance_mm of one at "
           "ignition_temperature_K) or thermal (a grain whose own temperature reaches ignition_temperature_K; "
           "needs thermal.enabled)");

  v.section("thermal",
            "heat: the bodies' temperatures, conduction through the contacts and the dissipation's heat (docs/model.md "
            "section 12)");
  v.boolean("enabled", c.thermal.enabled,
            "give every grain and ball a temperature that conduction through the contacts (the materials' "
            "heat_capacity_J_per_kg_K and thermal_conductivity_W_per_m_K) and the contacts' dissipated energy "
            "change; off: a grain's temperature is the reaction's adiabatic map alone");
  v.real("vial_temperature_K", c.thermal.vial_temperature, 1, within(1, 1e4),
         "temperature of the vial's walls (K): held fixed, or the lumped vial's at the start");
  v.real("vial_heat_capacity_J_per_K", c.thermal.vial_heat_capacity, 1, zero_or(1e-6, 1e9),
         "heat capacity of the vial as one lumped body (J/K), warmed by what its walls conduct and their share of "
         "the dissipation; 0: held at vial_temperature_K",
         left_out_when_off());
  v.boolean("dissipation_heats", c.thermal.dissipation_heats,
            "each body's dose (its shares of its contacts' dissipated energy, output.dissipation_interval_ms > 0) "
            "heats it");

  v.section("output", "what the run writes");
  v.real("trajectory_interval_ms", c.output.trajectory_interval, 1e-3, within(1e-6, 1e9),
         "between trajectory.csv rows (ms)");
  v.real("snapshot_interval_ms", c.output.snapshot_interval, 1e-3, zero_or(1e-6, 1e9),
         "between VTP snapshots (ms); 0 = none");
  v.real("reaction_interval_ms", c.output.reaction_interval, 1e-3, within(1e-6, 1e9), "between reaction.csv rows (ms)");
  v.real("dissipation_interval_ms", c.output.dissipation_interval, 1e-3, zero_or(1e-6, 1e9),
         "between dissipation.csv rows (ms); 0 = no dissipation accounted");
  v.real("thermal_interval_ms", c.output.thermal_interval, 1e-3, within(1e-6, 1e9),
         "between thermal.csv rows, with the heat on (ms)");
  v.real("impact_speed_threshold_m_per_s", c.output.impact_speed_threshold, 1, within(0, 1e3),
         "slower ball contacts (with a wall or, relative, another ball) are rests, not impacts (m/s)");
  v.real("steady_state_start_s", c.output.steady_state_start, 1, within(0, 1e6),
         "without a steady flow found, impacts after this time count towards the means; the grains' steady "
         "dose rates and stress events count from it (s)");
  v.real("progress_interval_s", c.output.progress_interval, 1, within(1e-3, 1e6),
         "wall time between progress lines (s)");
  v.real("checkpoint_interval_s", c.output.checkpoint_interval, 1, zero_or(1e-9, 1e6),
         "simulated time between checkpoints, for `run --resume` (s); 0 = only when a signal stops the run");

  v.section("render", "high-speed-camera footage (render/, docs/model.md section 11)");
  v.boolean("enabled", c.render.enabled, "render footage while the run goes");
  v.boolean("movies", c.render.movies, "also encode an MP4 per camera where ffmpeg is on the PATH");
  v.choice("backend", c.render.backend, {"osmesa", "egl"},
           "OpenGL context: osmesa (Mesa's llvmpipe on the CPU) or egl (a GPU's driver, headless; Mesa's llvmpipe "
           "where there is none)");
  v.real("start_time_s", c.render.start_time, 1, within(0, 1e6), "footage starts (s)");
  v.real("end_time_s", c.render.end_time, 1, above(0, 1e30), "footage ends (s)");
  v.cameras(c.render.cameras_toml);
}

}  // namespace millfire::config_schema
