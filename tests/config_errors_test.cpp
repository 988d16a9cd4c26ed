// Config validation, in one place: each bad config is refused by parse_config with a
// ConfigError whose one-line message names the key (and the fix, for a wrong unit), and by
// `millfire check` with exit code 2 and that one line on stderr.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "engine/contact_calibration.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/contact_durations.hpp"
#include "model/default_config.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

struct BadConfig {
  const char* name;
  std::string toml;
  std::vector<std::string> message_contains;
};

std::ostream& operator<<(std::ostream& os, const BadConfig& b) { return os << b.name; }

std::string nested_key(int parts) {  // a.a.a...: a table header deeper than any config
  std::string key = "a";
  for (int k = 1; k < parts; ++k) key += ".a";
  return key;
}

const BadConfig bad_configs[] = {
    {"unknown_key", "[vial]\nlenght_mm = 20\n", {"vial.lenght_mm", "unknown key"}},
    {"unknown_section", "[vail]\nlength_mm = 20\n", {"[vail]", "unknown section"}},
    {"unknown_key_in_pair_table", "[contact.ball_vial]\nrestitutoin = 0.5\n", {"contact.ball_vial.restitutoin"}},
    {"negative_cohesion",
     "[contact.particle_particle]\ncohesion_energy_density_J_m3 = -1\n",
     {"contact.particle_particle.cohesion_energy_density_J_m3 = -1: must be in [0, 1e+12]"}},
    {"cohesion_outgrowing_the_spring",
     "[contact.particle_vial]\ncohesion_energy_density_J_m3 = 1e11\n",
     {"contact.particle_vial.cohesion_energy_density_J_m3 = 1e+11: the cohesion's pull grows faster", "below"}},
    {"wrong_unit_m_for_mm", "[vial]\nlength_m = 0.058\n", {"vial.length_m", "vial.length_mm"}},
    {"wrong_unit_in_ball", "[[ball]]\nmass_kg = 0.008\n", {"ball[0].mass_kg", "ball[0].mass_g"}},
    {"wrong_unit_ms_for_us",
     "[contact.particle_vial]\ncontact_duration_ms = 0.05\n",
     {"contact.particle_vial.contact_duration_ms", "contact_duration_us"}},
    {"not_a_number", "[vial]\nlength_mm = \"long\"\n", {"vial.length_mm", "number"}},
    {"negative_powder_mass", "[powder]\nmass_g = -1\n", {"powder.mass_g", "must be in [1e-18, 1000]"}},
    {"zero_ball_mass", "[[ball]]\nmass_g = 0\n", {"ball[0].mass_g", "must be in [1e-06, 1e+06]"}},
    {"zero_vial_diameter", "[vial]\ndiameter_mm = 0\n", {"vial.diameter_mm"}},
    {"restitution_above_one", "[contact.ball_vial]\nrestitution = 1.5\n", {"contact.ball_vial.restitution"}},
    {"both_pair_forms",
     "[contact.ball_vial]\nrestitution = 0.5\nstiffness_N_per_m = 1e7\ndamping_kg_per_s = 1\n",
     {"contact.ball_vial.restitution", "not both"}},
    {"overlapping_balls",
     "[[ball]]\nposition_mm = [0, 0, 0]\n[[ball]]\nposition_mm = [5, 0, 0]\n",
     {"ball[1].position_mm", "ball[0]"}},
    {"ball_outside_the_vial", "[[ball]]\nposition_mm = [28, 0, 0]\n", {"ball[0].position_mm"}},
    {"ball_too_big", "[[ball]]\ndiameter_mm = 40\n", {"ball[0].diameter_mm"}},
    {"time_step_above_tc_over_5",
     "[run]\ntime_step_s = 5e-6\n[contact.particle_particle]\ncontact_duration_us = 10\n",
     {"run.time_step_s", "contact.particle_particle"}},
    {"time_step_above_tc_over_5_raw_form",
     "[contact.ball_vial]\nstiffness_N_per_m = 1e10\ndamping_kg_per_s = 0\n",  // t_c = pi sqrt(m/k) = 2.8 us
     {"run.time_step_s", "contact.ball_vial"}},
    // Contacts that the validator passed on t_c alone and that exploded in the run.
    {"damping_beyond_the_explicit_dashpot_raw_form",
     "[contact.particle_particle]\nstiffness_N_per_m = 5e3\ndamping_kg_per_s = 1\n",
     {"run.time_step_s", "damping of contact.particle_particle", "m*/g_n"}},
    {"damping_beyond_the_explicit_dashpot_restitution_form",
     "[contact.particle_particle]\nrestitution = 1e-300\n",
     {"run.time_step_s", "damping of contact.particle_particle"}},
    // Values that pass "> 0" without being numbers to compute with.
    {"infinite_end_time", "[run]\nend_time_s = inf\n", {"run.end_time_s = inf", "finite"}},
    {"nan_vial_length", "[vial]\nlength_mm = nan\n", {"vial.length_mm", "finite"}},
    {"subnormal_time_step", "[run]\ntime_step_s = 5e-324\n", {"run.time_step_s = 5e-324", "must be in [1e-12, 0.001]"}},
    {"steps_beyond_counting", "[run]\nend_time_s = 1e6\ntime_step_s = 1e-7\n", {"run.end_time_s", "1e12"}},
    {"nan_ball_position", "[[ball]]\nposition_mm = [nan, nan, nan]\n", {"ball[0].position_mm", "finite"}},
    // 0.1 um grains, reach and skin make a grid of about 1e15 cells.
    {"neighbour_grid_beyond_an_int",
     "[powder]\ndiameter_mm = 1e-4\n[reaction]\nignition_distance_mm = 1e-4\n[neighbors]\nskin_mm = 1e-4\n",
     {"neighbors.skin_mm = 0.0001", "more than 2e9"}},
    {"a_zero_size_ball", "[[ball]]\ndiameter_mm = 5e-324\n", {"ball[0].diameter_mm", "must be in [0.01, 1000]"}},
    {"a_temperature_beyond_any_flame",
     "[reaction]\nmaximum_temperature_K = 1e308\n",
     {"reaction.maximum_temperature_K", "must be in [1, 100000]"}},
    {"more_grains_than_are_counted", "[powder]\ncount = 2147483648\n", {"powder.count", "[0, 2000000000]"}},
    {"a_header_nested_past_any_config", "[" + nested_key(40000) + "]\n", {"nested deeper than 32 levels"}},
    {"ignition_above_maximum_temperature",
     "[reaction]\nignition_temperature_K = 2500\n",
     {"reaction.ignition_temperature_K"}},
    {"invalid_toml", "[vial\nlength_mm = 20\n", {"not valid TOML", "bad.toml:1:"}},
    // Hertz contacts and their materials.
    {"hertz_titanium_grains_too_stiff_for_the_step",
     "[contact.particle_particle]\nmodel = \"hertz\"\n",
     {"run.time_step_s", "contact.particle_particle", "10 m/s Hertz impact", "youngs_modulus_GPa"}},
    {"hertz_with_a_contact_duration",
     "[contact.ball_vial]\nmodel = \"hertz\"\ncontact_duration_us = 50\n",
     {"contact.ball_vial", "restitution only"}},
    {"unknown_pair_model", "[contact.ball_vial]\nmodel = \"jkr\"\n", {"contact.ball_vial.model", "linear, hertz"}},
    {"unknown_material", "[vial]\nmaterial = \"glass\"\n", {"vial.material = \"glass\"", "[materials.glass]"}},
    {"incompressible_material",
     "[materials.rubber]\nyoungs_modulus_GPa = 0.01\npoisson_ratio = 0.5\n",
     {"materials.rubber.poisson_ratio"}},
    {"new_material_without_modulus",
     "[materials.clay]\npoisson_ratio = 0.3\n",
     {"materials.clay", "youngs_modulus_GPa"}},
    {"new_material_without_poisson_ratio",
     "[materials.clay]\nyoungs_modulus_GPa = 1\n",
     {"materials.clay.poisson_ratio: must be given for a material that is not built in"}},
    {"hertz_with_a_tangential_ratio",
     "[contact.ball_vial]\nmodel = \"hertz\"\ntangential_damping_ratio = 0.2\n",
     {"contact.ball_vial.tangential_damping_ratio", "restitution only"}},
    {"raw_form_without_damping",
     "[contact.ball_ball]\nstiffness_N_per_m = 1e7\n",
     {"contact.ball_ball.damping_kg_per_s: must be given in the raw form"}},
    {"a_pair_table_that_is_a_number", "[contact]\nball_vial = 3\n", {"contact.ball_vial: must be a table"}},
    {"a_ball_that_is_a_number", "ball = [1, 2]\n", {"ball: must be an array of tables"}},
    {"material_modulus_in_pascal",
     "[materials.steel]\nyoungs_modulus_Pa = 2e11\n",
     {"materials.steel.youngs_modulus_Pa", "youngs_modulus_GPa"}},
    {"hertz_balls_of_four_materials",
     "[[ball]]\ndiameter_mm = 6\n[[ball]]\nmaterial = \"titanium\"\ndiameter_mm = 6\n[[ball]]\ndiameter_mm = 6\n"
     "[[ball]]\nmaterial = \"quartz\"\ndiameter_mm = 6\n[[ball]]\nmaterial = \"soft\"\ndiameter_mm = 6\n"
     "[materials.soft]\nyoungs_modulus_GPa = 1e-4\npoisson_ratio = 0.3\n[contact.ball_ball]\nmodel = \"hertz\"\n",
     {"ball[4].material = \"soft\"", "at most 3 materials", "(they have 4)"}},
    {"hertz_seventeen_balls_of_two_materials",
     [] {
       std::string text =
           "[contact.ball_vial]\nmodel = \"hertz\"\n[[ball]]\nmaterial = \"titanium\"\ndiameter_mm = 2\n";
       for (int b = 1; b < 17; ++b) text += "[[ball]]\ndiameter_mm = 2\n";
       return text;
     }(),
     {"ball:", "at most 16 balls", "(there are 17)"}},
    // Grain size distributions.
    {"normal_without_sd", "[powder]\nsize_distribution = \"normal\"\n", {"powder.diameter_sd_mm", "> 0"}},
    {"sd_for_monodisperse", "[powder]\ndiameter_sd_mm = 0.1\n", {"powder.diameter_sd_mm", "only for"}},
    {"normal_reaching_zero",
     "[powder]\nsize_distribution = \"normal\"\ndiameter_sd_mm = 0.3\n",
     {"powder.min_diameter_mm", "> 0"}},
    {"truncation_without_draws",
     "[powder]\nsize_distribution = \"normal\"\ndiameter_sd_mm = 0.01\nmin_diameter_mm = 1\nmax_diameter_mm = 1.2\n",
     {"powder.min_diameter_mm, max_diameter_mm", "widen"}},
    {"lognormal_gsd_one", "[powder]\nsize_distribution = \"lognormal\"\ngeometric_sd = 1\n", {"powder.geometric_sd"}},
    {"table_lengths_differ",
     "[powder]\nsize_distribution = \"table\"\ntable_diameters_mm = [0.3, 0.9]\ntable_number_fractions = [1]\n",
     {"powder.table_diameters_mm", "as many"}},
    {"table_not_numbers",
     "[powder]\nsize_distribution = \"table\"\ntable_diameters_mm = [\"a\"]\n",
     {"powder.table_diameters_mm", "list of numbers"}},
    {"grain_mass_and_density_disagree",
     "[powder]\nmass_g = 7e-4\ndensity_g_per_cm3 = 3\n",
     {"powder.mass_g", "density_g_per_cm3", "disagree"}},
    {"largest_grain_does_not_fit",
     "[powder]\nsize_distribution = \"table\"\ntable_diameters_mm = [0.3, 40]\ntable_number_fractions = [1, 1]\n",
     {"powder.diameter_mm", "40 mm"}},
    // The heat.
    {"heat_without_the_grains_heat_capacity",
     "[thermal]\nenabled = true\n[materials.tic]\nyoungs_modulus_GPa = 400\npoisson_ratio = 0.2\n"
     "thermal_conductivity_W_per_m_K = 20\n[powder]\nmaterial = \"tic\"\n",
     {"materials.tic.heat_capacity_J_per_kg_K", "powder.material = \"tic\""}},
    {"heat_without_the_vials_conductivity",
     "[thermal]\nenabled = true\n[materials.glass]\nyoungs_modulus_GPa = 70\npoisson_ratio = 0.2\n"
     "[vial]\nmaterial = \"glass\"\n",
     {"materials.glass.thermal_conductivity_W_per_m_K", "vial.material"}},
    {"heat_past_its_time_step",
     "[thermal]\nenabled = true\n[powder]\ndiameter_mm = 0.01\nmass_g = 3.24e-9\n",
     {"run.time_step_s = 5e-06", "heat's conduction", "4.06e-07 s"}},
    {"heat_capacity_out_of_range",
     "[materials.steel]\nheat_capacity_J_per_kg_K = -5\n",
     {"materials.steel.heat_capacity_J_per_kg_K"}},
};

// Soft grains (10 MPa) with Hertz contacts among themselves and with the steel vial.
constexpr const char* soft_hertz_grains =
    "[materials.soft]\nyoungs_modulus_GPa = 0.01\npoisson_ratio = 0.3\n[powder]\nmaterial = \"soft\"\n"
    "[contact.particle_particle]\nmodel = \"hertz\"\nrestitution = 0.6\n[contact.particle_vial]\nmodel = \"hertz\"\n";

class ConfigErrors : public ::testing::TestWithParam<BadConfig> {};

TEST(ConfigErrorsBaseline, EmptyAndSmallConfigsAreValid) {
  EXPECT_NO_THROW(parse_config("", "empty.toml"));  // the paper's case
  EXPECT_NO_THROW(parse_config("[run]\ntime_step_s = 5e-6\n[contact.particle_particle]\ncontact_duration_us = 26\n",
                               "limit.toml"));  // dt <= t_c/5
  EXPECT_NO_THROW(load_config_file(source_file("configs/small_test.toml")));
  EXPECT_NO_THROW(load_config_file(source_file("configs/paper_case.toml")));
  EXPECT_NO_THROW(parse_config(soft_hertz_grains, "soft.toml"));
}

// E* from the two materials, and the same config again from the resolved one.
TEST(ConfigErrorsBaseline, HertzModuliFollowTheMaterialsAndSurviveTheResolvedConfig) {
  const RunConfig c = parse_config(soft_hertz_grains, "soft.toml");
  const auto& pp = c.contact.pair[3];  // particle_particle
  const auto& pv = c.contact.pair[1];  // particle_vial: soft grain on steel
  ASSERT_EQ(pp.form, PairForm::hertz);
  EXPECT_NEAR(pp.effective_modulus, 1 / (2 * (1 - 0.09) / 0.01e9), 1e-6 * pp.effective_modulus);
  EXPECT_NEAR(pv.effective_modulus, 1 / ((1 - 0.09) / 0.01e9 + (1 - 0.09) / 200e9), 1e-6 * pv.effective_modulus);
  EXPECT_EQ(c.contact.pair[0].form, PairForm::restitution_duration);  // ball_vial stays Eq. (1)
  const RunConfig again = parse_config(resolved_config_toml(c), "resolved.toml");
  for (int t = 0; t < 5; ++t) {
    EXPECT_EQ(again.contact.pair[t].form, c.contact.pair[t].form) << t;
    EXPECT_EQ(again.contact.pair[t].effective_modulus, c.contact.pair[t].effective_modulus) << t;
    EXPECT_EQ(again.contact.pair[t].restitution, c.contact.pair[t].restitution) << t;
  }
  EXPECT_EQ(resolved_config_toml(again), resolved_config_toml(c));
}

// A steel ball and a tungsten carbide one: each ball pair type's moduli per material, ball[0]'s
// in the pair types' own parameters; the laws' variant slots hold them.
TEST(ConfigErrorsBaseline, HertzBallsOfTwoMaterialsGetTheirOwnModuli) {
  const RunConfig c = parse_config(
      "[materials.carbide]\nyoungs_modulus_GPa = 600\npoisson_ratio = 0.22\n[[ball]]\ndiameter_mm = 8\n"
      "[[ball]]\nmaterial = \"carbide\"\ndiameter_mm = 8\n[[ball]]\ndiameter_mm = 8\n"
      "[contact.ball_vial]\nmodel = \"hertz\"\n[contact.ball_ball]\nmodel = \"hertz\"\n"
      "[run]\ntime_step_s = 1e-7\n",
      "carbide.toml");
  auto star = [](double e1, double nu1, double e2, double nu2) {
    return 1 / ((1 - nu1 * nu1) / e1 + (1 - nu2 * nu2) / e2);
  };
  const double steel_steel = star(200e9, 0.3, 200e9, 0.3), carbide_steel = star(600e9, 0.22, 200e9, 0.3);
  const double carbide_carbide = star(600e9, 0.22, 600e9, 0.22);
  const BallMaterials& m = c.contact.ball_materials;
  EXPECT_EQ(m.of_ball, (std::vector<int>{0, 1, 0}));
  ASSERT_EQ(m.count(), 2);
  EXPECT_NEAR(c.contact.pair[0].effective_modulus, steel_steel, 1e-9 * steel_steel);
  EXPECT_NEAR(m.with_vial[1].effective_modulus, carbide_steel, 1e-9 * carbide_steel);
  EXPECT_NEAR(m.with_ball[0][1].effective_modulus, carbide_steel, 1e-9 * carbide_steel);
  EXPECT_NEAR(m.with_ball[1][1].effective_modulus, carbide_carbide, 1e-9 * carbide_carbide);
  const ContactLaws laws = contact_laws_from(c.contact);
  auto hertz_k = [&](PairType t) { return laws[t].normal.hertz.stiffness; };
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_ball(PairType::ball_vial, 0)), 4.0 / 3 * c.contact.pair[0].effective_modulus);
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_ball(PairType::ball_vial, 2)), 4.0 / 3 * c.contact.pair[0].effective_modulus);
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_ball(PairType::ball_vial, 1)), 4.0 / 3 * m.with_vial[1].effective_modulus);
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_balls(0, 2)), 4.0 / 3 * c.contact.pair[4].effective_modulus);
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_balls(1, 2)), 4.0 / 3 * m.with_ball[0][1].effective_modulus);
  EXPECT_DOUBLE_EQ(hertz_k(laws.for_balls(2, 1)), 4.0 / 3 * m.with_ball[0][1].effective_modulus);
  // The resolved config (what a run writes and --resume reads) gives the same moduli.
  const RunConfig again = parse_config(resolved_config_toml(c), "resolved.toml");
  EXPECT_EQ(again.contact.ball_materials.of_ball, m.of_ball);
  ASSERT_EQ(again.contact.ball_materials.count(), 2);
  EXPECT_EQ(again.contact.ball_materials.with_ball[0][1].effective_modulus, m.with_ball[0][1].effective_modulus);
  EXPECT_EQ(again.contact.ball_materials.with_vial[1].effective_shear_modulus, m.with_vial[1].effective_shear_modulus);
  // ball_particle stays Eq. (1): its variant is the same law.
  EXPECT_EQ(laws[laws.for_ball(PairType::ball_particle, 1)].normal.linear.stiffness_per_mass,
            laws[PairType::ball_particle].normal.linear.stiffness_per_mass);
  // The time step is checked against the stiffest ball on the vial, carbide on steel
  // (t_c ~ E*^(-2/5)): a step the steel balls would allow is refused.
  const double R = vial_side_radius(4e-3, 0.5 * c.vial.diameter);
  const double carbide_tc = hertz_impact(carbide_steel, R, 8e-3, hertz_check_speed).duration;
  const double steel_tc = hertz_impact(steel_steel, R, 8e-3, hertz_check_speed).duration;
  bool checked = false;
  for (const DurationCheck& d : contact_duration_checks(c))
    if (d.type == PairType::ball_vial) {
      EXPECT_NEAR(d.contact_duration, carbide_tc, 1e-9 * carbide_tc);
      checked = true;
    }
  EXPECT_TRUE(checked);
  const double dt = 1.05 * carbide_tc / 5;
  ASSERT_LT(dt, steel_tc / 5);
  const std::string two_balls =
      "[materials.carbide]\nyoungs_modulus_GPa = 600\npoisson_ratio = 0.22\n[[ball]]\ndiameter_mm = 8\n"
      "[[ball]]\nmaterial = \"carbide\"\ndiameter_mm = 8\n[contact.ball_vial]\nmodel = \"hertz\"\n";
  EXPECT_NO_THROW(parse_config(
      two_balls + "[run]\ntime_step_s = " + fmt::format("{:.9g}", 0.95 * carbide_tc / 5) + "\n", "carbide_dt.toml"));
  try {
    parse_config(two_balls + "[run]\ntime_step_s = " + fmt::format("{:.9g}", dt) + "\n", "carbide_dt.toml");
    ADD_FAILURE() << "a step above the carbide ball's t_c/5 was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("contact.ball_vial"), std::string::npos) << e.what();
  }
}

TEST_P(ConfigErrors, ParseConfigNamesTheKey) {
  const BadConfig& bad = GetParam();
  try {
    parse_config(bad.toml, "bad.toml");
    ADD_FAILURE() << bad.name << ": accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    for (const auto& s : bad.message_contains) EXPECT_NE(message.find(s), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
  }
}

TEST_P(ConfigErrors, CliCheckExitsWith2AndOneLineNamingTheKey) {
  const BadConfig& bad = GetParam();
  ScratchDir scratch;
  const fs::path file = scratch.path() / "bad.toml";
  write_text(file, bad.toml);
  const CommandResult r = run_cli("check " + quoted(file.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line on stderr: " << r.err;
  for (const auto& s : bad.message_contains) {
    // The CLI reads the file by its path, so a position reads "<path>:line:col".
    const std::string want = s == "bad.toml:1:" ? file.string() + ":1:" : s;
    EXPECT_NE(r.err.find(want), std::string::npos) << r.err;
  }
  EXPECT_TRUE(r.out.empty()) << "nothing resolved on stdout: " << r.out;
}

INSTANTIATE_TEST_SUITE_P(EveryCase, ConfigErrors, ::testing::ValuesIn(bad_configs),
                         [](const ::testing::TestParamInfo<BadConfig>& i) { return std::string(i.param.name); });

TEST(ConfigErrorsFiles, MissingFileIsRefusedWithItsPath) {
  ScratchDir scratch;
  const fs::path missing = scratch.path() / "no_such_config.toml";
  try {
    load_config_file(missing.string());
    ADD_FAILURE() << "accepted a missing file";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  const CommandResult r = run_cli("check " + quoted(missing.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(missing.string()), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
}

TEST(ConfigErrorsFiles, TableMotionWithoutItsFileIsRefused) {
  ScratchDir scratch;
  const fs::path file = scratch.path() / "table.toml";
  write_text(file, "[motion]\nmodel = \"table\"\ntable_file = \"missing.csv\"\n");
  const CommandResult r = run_cli("check " + quoted(file.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("motion.table_file"), std::string::npos) << r.err;
}

// A table config's own relative table_file resolves against the config's directory, and
// --set still applies to it (a table config used to be reloaded without the overrides).
TEST(ConfigErrorsFiles, TableMotionKeepsOverridesAndFindsItsTableBesideTheConfig) {
  ScratchDir scratch;
  const fs::path dir = scratch.path() / "case";
  fs::create_directories(dir);
  std::string csv = "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n";
  for (int i = 0; i < 16; ++i)
    csv += std::to_string(i / (16 * 14.58)) + "," + std::to_string(0.02 * std::sin(2 * M_PI * i / 16)) + ",0,0,0,0,0\n";
  write_text(dir / "stroke.csv", csv);
  write_text(dir / "case.toml", "[motion]\nmodel = \"table\"\ntable_file = \"stroke.csv\"\n");
  const CommandResult r =
      run_cli("check " + quoted((dir / "case.toml").string()) + " --set run.seed=9", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("seed = 9"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((fs::absolute(dir) / "stroke.csv").lexically_normal().string()), std::string::npos) << r.out;
}

// `check` reads the motion table as `run` does: each bad table is refused in one line that
// names the row, the column and the reason; a bare config name finds its table beside it.
TEST(ConfigErrorsFiles, ABadMotionTableIsRefusedByCheckWithItsRowAndColumn) {
  ScratchDir scratch;
  std::vector<std::string> rows = {"t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad"};
  for (int i = 0; i < 16; ++i)
    rows.push_back(std::to_string(i / (16 * 14.58)) + "," + std::to_string(0.02 * std::sin(2 * M_PI * i / 16)) +
                   ",0,0,0,0,0");
  auto table = [&](std::vector<std::string> r) {
    std::string csv;
    for (const auto& line : r) csv += line + "\n";
    return csv;
  };
  std::vector<std::string> unsorted = rows, with_nan = rows, with_text = rows;
  std::swap(unsorted[3], unsorted[7]);
  with_nan.insert(with_nan.begin() + 3, "nan,0,0,0,0,0,0");
  with_text[3] = "0.01,abc,0,0,0,0,0";
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"", "need at least 4 samples"},
      {std::string("\x01\x02\x03,\xff\n\x04\x05,\x06\n", 11), "line 2: column 1 (t_s) is not a number"},
      {table({rows[0], rows[1]}), "need at least 4 samples"},
      {table(unsorted), "times must increase"},
      {table(with_nan), "line 4: column 1 (t_s) is nan, not a finite number"},
      {table(with_text), "line 4: column 2 (x_m) is not a number"},
      {std::string(2 << 20, '0'), "at most 1 MiB"},
  };
  write_text(scratch.path() / "case.toml", "[motion]\nmodel = \"table\"\ntable_file = \"stroke.csv\"\n");
  for (const auto& [csv, says] : bad) {
    write_text(scratch.path() / "stroke.csv", csv);
    const CommandResult r = run_cli("check " + quoted((scratch.path() / "case.toml").string()), scratch.path());
    EXPECT_EQ(r.exit_code, 2) << says << ": " << r.err;
    EXPECT_NE(r.err.find("motion.table_file"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  write_text(scratch.path() / "stroke.csv", table(rows));
  const CommandResult bare =
      run_cli("check case.toml", scratch.path(), "cd " + quoted(scratch.path().string()) + " &&");
  EXPECT_EQ(bare.exit_code, 0) << "a bare config name: " << bare.err;
}

TEST(ConfigErrorsFiles, CliCheckAcceptsAGoodConfig) {
  ScratchDir scratch;
  const CommandResult r = run_cli("check " + quoted(source_file("configs/small_test.toml")), scratch.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("length_mm = 20"), std::string::npos) << r.out;
}

// The cohesion is a key of each pair table: the resolved config writes it where it acts
// (never for the paper's case) and reads it back; the laws then leave the linear kernels.
TEST(ConfigCohesion, IsAPairKeyThatTheResolvedConfigKeepsWhereItActs) {
  const RunConfig plain = parse_config(embedded_paper_case, "paper");
  EXPECT_EQ(resolved_config_toml(plain).find("cohesion"), std::string::npos);
  EXPECT_TRUE(contact_laws_from(plain.contact).all_linear());
  const RunConfig c = parse_config(
      apply_overrides(embedded_paper_case, {"contact.particle_particle.cohesion_energy_density_J_m3=2e5"}), "paper");
  const int pp = static_cast<int>(PairType::particle_particle);
  EXPECT_EQ(c.contact.pair[pp].cohesion_energy_density, 2e5);
  const RunConfig again = parse_config(resolved_config_toml(c), "resolved.toml");
  EXPECT_EQ(again.contact.pair[pp].cohesion_energy_density, 2e5);
  EXPECT_EQ(resolved_config_toml(again), resolved_config_toml(c));
  const ContactLaws laws = contact_laws_from(c.contact);
  EXPECT_EQ(laws[PairType::particle_particle].cohesion.energy_density, 2e5);
  EXPECT_FALSE(laws[PairType::particle_vial].cohesion.on());
  EXPECT_FALSE(laws.all_linear());
}

// The lines of one [TABLE] of a resolved config, up to the next table's header (read as
// text: toml++ is host code, which the CUDA build's test files cannot include).
std::vector<std::string> table_lines(const std::string& resolved, const std::string& table) {
  std::vector<std::string> lines;
  std::istringstream in(resolved);
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    const std::string trimmed = line.substr(std::min(line.find_first_not_of(' '), line.size()));
    if (!trimmed.empty() && trimmed[0] == '[') {
      inside = trimmed == "[" + table + "]";
      continue;
    }
    if (inside && !trimmed.empty()) lines.push_back(trimmed);
  }
  return lines;
}
bool has_key(const std::vector<std::string>& lines, const std::string& key) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return l.rfind(key + " = ", 0) == 0; });
}

// Every form a pair table, a material and a ball take comes back from the resolved config
// as it was, and the resolved config holds the keys that apply and no other.
TEST(ConfigSubSchemas, EveryFormOfAPairTableAMaterialAndABallSurvivesTheResolvedConfig) {
  const std::vector<std::string> sets = {
      "contact.ball_vial={ stiffness_N_per_m = 2e7, damping_kg_per_s = 0.5, friction = 0.2 }",
      "contact.particle_particle={ model = \"hertz\", restitution = 0.6, friction = 0.3, rolling_friction = 0.05, "
      "rolling_model = \"epsd\", rolling_damping_ratio = 0.2 }",
      "contact.particle_vial.cohesion_energy_density_J_m3=1e4",
      "materials.soft={ youngs_modulus_GPa = 0.01, poisson_ratio = 0.3 }",
      "materials.steel.poisson_ratio=0.28",
      "powder.material=\"soft\"",
      "ball=[{ mass_g = 4, diameter_mm = 10, position_mm = [1.5, 2.25, -3.1] }, { material = \"quartz\" }]",
  };
  const RunConfig c = parse_config(apply_overrides(embedded_paper_case, sets), "forms.toml");
  const std::string resolved = resolved_config_toml(c);
  const RunConfig again = parse_config(resolved, "resolved.toml");
  EXPECT_EQ(resolved_config_toml(again), resolved);
  const auto raw = table_lines(resolved, "contact.ball_vial");
  EXPECT_TRUE(has_key(raw, "stiffness_N_per_m") && has_key(raw, "damping_kg_per_s"));
  EXPECT_FALSE(has_key(raw, "restitution") || has_key(raw, "contact_duration_us") || has_key(raw, "model"));
  EXPECT_EQ(again.contact[PairType::ball_vial].form, PairForm::stiffness_damping);
  const auto hertz = table_lines(resolved, "contact.particle_particle");
  EXPECT_TRUE(has_key(hertz, "model") && has_key(hertz, "rolling_model") && has_key(hertz, "rolling_damping_ratio"));
  for (const char* absent : {"contact_duration_us", "stiffness_N_per_m", "tangential_stiffness_ratio",
                             "tangential_damping_ratio", "cohesion_energy_density_J_m3"})
    EXPECT_FALSE(has_key(hertz, absent)) << absent;
  const PairParams& pp = again.contact[PairType::particle_particle];
  EXPECT_EQ(pp.form, PairForm::hertz);
  EXPECT_EQ(pp.rolling_model, RollingModel::epsd);
  EXPECT_EQ(pp.rolling_damping_ratio, 0.2);
  EXPECT_FALSE(has_key(table_lines(resolved, "contact.ball_ball"), "rolling_damping_ratio"));
  EXPECT_TRUE(has_key(table_lines(resolved, "contact.particle_vial"), "cohesion_energy_density_J_m3"));
  EXPECT_EQ(again.contact[PairType::particle_vial].cohesion_energy_density, 1e4);
  EXPECT_EQ(again.materials.at("steel").poisson_ratio, 0.28);
  EXPECT_EQ(again.materials.at("soft").youngs_modulus, c.materials.at("soft").youngs_modulus);
  ASSERT_EQ(again.balls.size(), 2u);
  EXPECT_TRUE(again.balls[0].placed);
  EXPECT_EQ(again.balls[0].position[1], c.balls[0].position[1]);
  EXPECT_FALSE(again.balls[1].placed);
  EXPECT_EQ(again.balls[1].material, "quartz");
  EXPECT_NE(resolved.find("position_mm = [ 1.5, 2.25,"), std::string::npos) << "as written, not 2.2500000000000004";
}

// A key given where the keys before it say it does not apply is refused, naming it, for
// every pair type.
TEST(ConfigSubSchemas, AKeyThatDoesNotApplyIsRefusedInEveryPairTable) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"model = \"hertz\"", "contact_duration_us = 40"},
      {"model = \"hertz\"", "stiffness_N_per_m = 1e7"},
      {"model = \"hertz\"", "tangential_stiffness_ratio = 0.3"},
      {"stiffness_N_per_m = 1e7\ndamping_kg_per_s = 1", "contact_duration_us = 40"},
      {"rolling_friction = 0.1", "rolling_damping_ratio = 0.2"},
  };
  for (const char* pair : pair_names)
    for (const auto& [given, refused] : cases) {
      const std::string key = refused.substr(0, refused.find(' '));
      try {
        parse_config(fmt::format("[contact.{}]\n{}\n{}\n", pair, given, refused), "applies.toml");
        ADD_FAILURE() << pair << ": " << refused << " after " << given << " was accepted";
      } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find(fmt::format("contact.{}.{}: ", pair, key)), std::string::npos) << e.what();
      }
    }
}

}  // namespace
}  // namespace millfire::test
