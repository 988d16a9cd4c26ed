#pragma once
// The one list of config keys. A visitor walks it to read, write or document a config,
// so the three never disagree. Units are in the key names (length_mm, mass_g, ...);
// `scale` converts the written number to SI.
#include "model/parameters.hpp"

namespace millfire::config_schema {

// The values a key may take, in its written unit: [low, high], low itself excluded where
// `open_low`, and 0 as well where `or_zero` (a key that 0 turns off or leaves to its
// default). Every number is physical: a ball is millimetres, not 1e-324 m.
struct Bound {
  double low, high;
  bool open_low = false, or_zero = false;
  bool admits(double x) const { return (or_zero && x == 0) || ((open_low ? x > low : x >= low) && x <= high); }
};
constexpr Bound within(double low, double high) { return {low, high, false, false}; }
constexpr Bound above(double low, double high) { return {low, high, true, false}; }
constexpr Bound zero_or(double low, double high) { return {low, high, false, true}; }

// The pair tables', materials' and balls' keys (written by hand in config.cpp's visitors).
inline constexpr Bound restitution_range = above(0, 1);
inline constexpr Bound contact_duration_range = within(1e-6, 1e6);  // us
inline constexpr Bound stiffness_range = within(1e-6, 1e15);        // N/m
inline constexpr Bound damping_range = within(0, 1e12);             // kg/s
inline constexpr Bound friction_range = within(0, 10);
inline constexpr Bound tangential_ratio_range = within(0, 1e3);
inline constexpr Bound rolling_damping_range = within(0, 10);
inline constexpr Bound cohesion_energy_density_range = within(0, 1e12);  // J/m^3
inline constexpr Bound youngs_modulus_range = within(1e-6, 1e4);         // GPa
inline constexpr Bound poisson_ratio_range = within(0, 0.5);
inline constexpr Bound ball_mass_range = within(1e-6, 1e6);       // g
inline constexpr Bound ball_diameter_range = within(0.01, 1000);  // mm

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

  v.balls(c.balls);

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
  for (int p = 0; p < pair_type_count; ++p) v.pair(pair_names[p], c.contact.pair[p]);
  v.materials(c.materials);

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
                   "first particle: random (seeded) or hardest_hit (by the ball, last cycle)");

  v.section("output", "what the run writes");
  v.real("trajectory_interval_ms", c.output.trajectory_interval, 1e-3, within(1e-6, 1e9),
         "between trajectory.csv rows (ms)");
  v.real("snapshot_interval_ms", c.output.snapshot_interval, 1e-3, zero_or(1e-6, 1e9),
         "between VTP snapshots (ms); 0 = none");
  v.real("reaction_interval_ms", c.output.reaction_interval, 1e-3, within(1e-6, 1e9), "between reaction.csv rows (ms)");
  v.real("impact_speed_threshold_m_per_s", c.output.impact_speed_threshold, 1, within(0, 1e3),
         "slower ball contacts (with a wall or, relative, another ball) are rests, not impacts (m/s)");
  v.real("steady_state_start_s", c.output.steady_state_start, 1, within(0, 1e6),
         "without a steady flow found, impacts after this time count towards the means (s)");
  v.real("progress_interval_s", c.output.progress_interval, 1, within(1e-3, 1e6),
         "wall time between progress lines (s)");
  v.real("checkpoint_interval_s", c.output.checkpoint_interval, 1, zero_or(1e-9, 1e6),
         "simulated time between checkpoints, for `run --resume` (s); 0 = only when a signal stops the run");

  v.section("render", "high-speed-camera footage (render/, docs/model.md section 11)");
  v.boolean("enabled", c.render.enabled, "render footage while the run goes");
  v.boolean("movies", c.render.movies, "also encode an MP4 per camera where ffmpeg is on the PATH");
  v.real("start_time_s", c.render.start_time, 1, within(0, 1e6), "footage starts (s)");
  v.real("end_time_s", c.render.end_time, 1, above(0, 1e30), "footage ends (s)");
  v.cameras(c.render.cameras_toml);
}

}  // namespace millfire::config_schema
