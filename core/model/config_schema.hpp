#pragma once
// The one list of config keys. A visitor walks it to read, write or document a config,
// so the three never disagree. Units are in the key names (length_mm, mass_g, ...);
// `scale` converts the written number to SI.
#include "model/parameters.hpp"

namespace millfire::config_schema {

enum class Bound { any, positive, non_negative, fraction };  // fraction: 0 < x <= 1

template <class Visitor>
void visit(Visitor& v, RunConfig& c) {
  v.section("run", "length of the run and its time step");
  v.real("end_time_s", c.run.end_time, 1, Bound::positive, "simulated time at which the run ends (s)");
  v.real("time_step_s", c.run.time_step, 1, Bound::positive, "Verlet time step dt (s); must be <= t_c/5 for every pair type");
  v.integer_u64("seed", c.run.seed, "seed of the initial placement and of the first ignited particle");

  v.section("vial", "inner geometry of the flat-ended cylinder");
  v.real("length_mm", c.vial.length, 1e-3, Bound::positive, "inner length (mm)");
  v.real("diameter_mm", c.vial.diameter, 1e-3, Bound::positive, "inner diameter (mm)");
  v.text("material", c.vial.material, "material of the vial, for Hertz contacts (a name in [materials])");

  v.section("motion", "prescribed rigid motion of the vial (docs/model.md section 2)");
  v.choice("model", c.motion.model, {"spex8000", "harmonic", "table"}, "motion model");
  v.real("frequency_hz", c.motion.frequency, 1, Bound::positive, "vial frequency (Hz)");
  v.real("arm_length_mm", c.motion.arm_length, 1e-3, Bound::positive, "spex8000: fulcrum to vial centre (mm, assumed)");
  v.real("stroke_amplitude_mm", c.motion.stroke_amplitude, 1e-3, Bound::non_negative,
         "axial stroke amplitude (mm): R psi0 for spex8000, a for harmonic (assumed)");
  v.real("vertical_amplitude_mm", c.motion.vertical_amplitude, 1e-3, Bound::non_negative,
         "spex8000: amplitude Az of z = Az sin(2wt + phi) (mm, assumed)");
  v.real("vertical_phase_rad", c.motion.vertical_phase, 1, Bound::any, "spex8000: phase phi (rad)");
  v.text("table_file", c.motion.table_file,
         "table: CSV with columns t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad over one period (relative to the config)");

  v.balls(c.balls);

  v.section("powder", "the reactive grains: one size, or a size distribution (docs/model.md section 3)");
  v.integer("count", c.powder.count, 0, "number of grains");
  v.real("mass_g", c.powder.mass, 1e-3, Bound::positive, "mass of a grain of diameter_mm (g)");
  v.real("diameter_mm", c.powder.diameter, 1e-3, Bound::positive,
         "diameter of the grains (mm); normal: the mean; lognormal: the median");
  {
    std::string sizes = size_distribution_name(c.powder.distribution);
    v.choice("size_distribution", sizes, {"monodisperse", "normal", "lognormal", "table"},
             "grain sizes: one diameter, or drawn per grain (seeded by run.seed)");
    c.powder.distribution = size_distribution_from(sizes);
  }
  v.real("diameter_sd_mm", c.powder.diameter_sd, 1e-3, Bound::non_negative, "normal: standard deviation (mm)");
  v.real("geometric_sd", c.powder.geometric_sd, 1, Bound::non_negative, "lognormal: geometric standard deviation (> 1)");
  v.real("min_diameter_mm", c.powder.min_diameter, 1e-3, Bound::non_negative,
         "normal, lognormal: smallest diameter drawn (mm); 0: mean - 3 sd, or median / gsd^3");
  v.real("max_diameter_mm", c.powder.max_diameter, 1e-3, Bound::non_negative,
         "normal, lognormal: largest diameter drawn (mm); 0: mean + 3 sd, or median * gsd^3");
  v.reals("table_diameters_mm", c.powder.table_diameters, 1e-3, "table: the diameters (mm)");
  v.reals("table_number_fractions", c.powder.table_number_fractions, 1,
          "table: how many grains of each diameter, relative (number fractions)");
  v.real("density_g_per_cm3", c.powder.density, 1e3, Bound::non_negative,
         "density of the grains (g/cm^3), which gives every grain's mass; 0: that of a grain of mass_g and "
         "diameter_mm");
  v.text("material", c.powder.material, "material of the grains, for Hertz contacts (a name in [materials])");

  v.section("contact", "the normal force per pair type: Eq. (1), linear spring-dashpot, or Hertz (docs/model.md section 4)");
  v.boolean("clamp_attraction", c.contact.clamp_attraction, "clamp the normal force at >= 0 (no dashpot pull)");
  for (int p = 0; p < 5; ++p) v.pair(pair_names[p], c.contact.pair[p]);
  v.materials(c.materials);

  v.section("neighbors", "Verlet list built through the cell grid");
  v.real("skin_mm", c.neighbors.skin, 1e-3, Bound::positive, "list radius beyond max(2 a_max, d_ig) (mm), a_max the largest grain radius");
  v.integer("reorder_every_builds", c.neighbors.reorder_every_builds, 0,
            "store the grains in space order every n-th list build, for memory locality (0: never; results "
            "differ in the last bits only)");

  v.section("settling", "static equilibrium before the motion starts (docs/model.md section 7)");
  v.choice("placement", c.settling.placement, {"random"}, "random sequential placement (seeded)");
  v.real("max_time_s", c.settling.max_time, 1, Bound::positive, "longest settling before a warning (s)");
  v.real("kinetic_energy_per_body_J", c.settling.kinetic_energy_per_body, 1, Bound::positive,
         "settled when the mean kinetic energy per body is below this (J)");
  v.real("drag_per_s", c.settling.drag, 1, Bound::non_negative,
         "velocity drag while settling only, v *= exp(-drag dt) per step (1/s): frictionless grains slosh otherwise");

  v.section("reaction", "JMAE kinetics and ignition spreading (docs/model.md section 6)");
  v.boolean("enabled", c.reaction.enabled, "ignite and follow the reaction");
  v.real("rate_constant", c.reaction.rate_constant, 1, Bound::positive, "k of Eq. (2)");
  v.real("avrami_exponent", c.reaction.avrami_exponent, 1, Bound::positive, "n of Eq. (2)");
  v.real("time_unit_s", c.reaction.time_unit, 1, Bound::positive, "unit t_unit of time in Eq. (2) (s)");
  v.real("initial_temperature_K", c.reaction.initial_temperature, 1, Bound::positive, "T0 (K)");
  v.real("maximum_temperature_K", c.reaction.maximum_temperature, 1, Bound::positive, "T_max reached at alpha = 1 (K)");
  v.real("ignition_temperature_K", c.reaction.ignition_temperature, 1, Bound::positive, "T_ig (K)");
  v.real("ignition_distance_mm", c.reaction.ignition_distance, 1e-3, Bound::positive, "d_ig, centre distance (mm)");
  v.integer("check_interval_steps", c.reaction.check_interval_steps, 1, "ignition rule checked every m steps");
  v.real("ignition_start_time_s", c.reaction.ignition_start_time, 1, Bound::non_negative, "t_ign0: first ignition (s)");
  v.ignition_start("start", c.reaction.start, "first particle: random (seeded) or hardest_hit (by the ball, last cycle)");

  v.section("output", "what the run writes");
  v.real("trajectory_interval_ms", c.output.trajectory_interval, 1e-3, Bound::positive, "between trajectory.csv rows (ms)");
  v.real("snapshot_interval_ms", c.output.snapshot_interval, 1e-3, Bound::non_negative, "between VTP snapshots (ms); 0 = none");
  v.real("reaction_interval_ms", c.output.reaction_interval, 1e-3, Bound::positive, "between reaction.csv rows (ms)");
  v.real("impact_speed_threshold_m_per_s", c.output.impact_speed_threshold, 1, Bound::non_negative,
         "slower ball contacts (with a wall or, relative, another ball) are rests, not impacts (m/s)");
  v.real("steady_state_start_s", c.output.steady_state_start, 1, Bound::non_negative,
         "without a steady flow found, impacts after this time count towards the means (s)");
  v.real("progress_interval_s", c.output.progress_interval, 1, Bound::positive, "wall time between progress lines (s)");
  v.real("checkpoint_interval_s", c.output.checkpoint_interval, 1, Bound::non_negative,
         "simulated time between checkpoints, for `run --resume` (s); 0 = only when a signal stops the run");

  v.section("render", "high-speed-camera footage (render/, docs/model.md section 11)");
  v.boolean("enabled", c.render.enabled, "render footage while the run goes");
  v.boolean("movies", c.render.movies, "also encode an MP4 per camera where ffmpeg is on the PATH");
  v.real("start_time_s", c.render.start_time, 1, Bound::non_negative, "footage starts (s)");
  v.real("end_time_s", c.render.end_time, 1, Bound::positive, "footage ends (s)");
  v.cameras(c.render.cameras_toml);
}

}  // namespace millfire::config_schema
