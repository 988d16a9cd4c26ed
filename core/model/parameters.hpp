#pragma once
// Every parameter of a run, one struct per concern, SI units inside. Defaults are the
// paper's case (docs/model.md section 1); where the paper is silent the default says why.
#include <map>
#include <string>
#include <vector>

#include "kernels/pair_type.hpp"

namespace millfire {

struct RunParams {
  double end_time = 1.2;    // s: the paper's relaxation (~1 s) plus the combustion window
  double time_step = 5e-6;  // s: the paper's dt
  unsigned long long seed = 1;
};

struct VialParams {
  double length = 58e-3;           // m, inner (paper section 2)
  double diameter = 38e-3;         // m, inner
  std::string material = "steel";  // for Hertz contacts (docs/model.md section 4)
};

// Elastic constants of a named material, for Hertz contacts, and its thermal constants, for
// the heat (docs/model.md section 12); 0: not given.
struct Material {
  double youngs_modulus = 0;        // E, Pa
  double poisson_ratio = 0;         // nu
  double heat_capacity = 0;         // c_p, J/(kg K)
  double thermal_conductivity = 0;  // k, W/(m K)
};

// The materials every config knows; [materials.NAME] adds to them or replaces one. Room-
// temperature handbook values: bearing steel (AISI 52100, the SPEX balls' and vials'),
// fused quartz, titanium (the paper's powder is Ti + C).
inline std::map<std::string, Material> builtin_materials() {
  return {
      {"steel", {200e9, 0.30, 475, 46.6}}, {"quartz", {72e9, 0.17, 740, 1.38}}, {"titanium", {116e9, 0.32, 523, 21.9}}};
}

// docs/model.md section 2. The SPEX 8000 trajectory is not in the paper: R, psi0 (through the
// axial stroke amplitude), Az and phi are assumptions, calibrated against the ball's mean
// impact speed (section 9).
struct MotionParams {
  std::string model = "spex8000";    // spex8000 | harmonic | table
  double frequency = 14.58;          // Hz (875 rpm)
  double arm_length = 0.10;          // m, spex8000: fulcrum to vial centre (assumed)
  double stroke_amplitude = 25e-3;   // m, axial amplitude: R psi0 (spex8000), a (harmonic) (assumed)
  double vertical_amplitude = 5e-3;  // m, spex8000 figure-eight: z = Az sin(2wt + phi) (assumed)
  double vertical_phase = 0;         // rad
  std::string table_file;            // table: CSV of t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad over one period
};

struct BallParams {
  double mass = 8e-3;              // kg (paper section 3)
  double diameter = 12.4e-3;       // m
  bool placed = false;             // true: start at `position` instead of a random spot
  double position[3] = {0, 0, 0};  // m, vial frame
  std::string material = "steel";  // for Hertz contacts
};

// Grain sizes (docs/model.md section 3): one diameter, or drawn per grain (seeded by
// run.seed) from a truncated normal or lognormal distribution or a table of diameters.
enum class SizeDistribution { monodisperse, normal, lognormal, table };
inline const char* size_distribution_name(SizeDistribution d) {
  switch (d) {
    case SizeDistribution::normal:
      return "normal";
    case SizeDistribution::lognormal:
      return "lognormal";
    case SizeDistribution::table:
      return "table";
    default:
      return "monodisperse";
  }
}
inline SizeDistribution size_distribution_from(const std::string& name) {
  if (name == "normal") return SizeDistribution::normal;
  if (name == "lognormal") return SizeDistribution::lognormal;
  if (name == "table") return SizeDistribution::table;
  return SizeDistribution::monodisperse;
}

struct PowderParams {
  int count = 5000;
  double mass = 7e-7;        // kg (7e-4 g): of a grain of `diameter`
  double diameter = 0.6e-3;  // m: the diameter; normal: the mean; lognormal: the median
  SizeDistribution distribution = SizeDistribution::monodisperse;
  double diameter_sd = 0;                      // m, normal: standard deviation
  double geometric_sd = 0;                     // lognormal: geometric standard deviation (> 1)
  double min_diameter = 0;                     // m: truncation (0: mean - 3 sd, or median / gsd^3)
  double max_diameter = 0;                     // m: truncation (0: mean + 3 sd, or median * gsd^3)
  std::vector<double> table_diameters;         // m, table
  std::vector<double> table_number_fractions;  // table: relative numbers of grains
  double density = 0;                          // kg/m^3 (0: that of a grain of `mass` and `diameter`)
  std::string material = "titanium";           // for Hertz contacts (the paper's powder is Ti + C)
};

// Eq. (1) from (e, t_c) or from (k_n, g_n); or the Hertz law from the two bodies' materials
// and e (docs/model.md section 4).
enum class PairForm { restitution_duration, stiffness_damping, hertz };

// The rolling resistance's form (docs/model.md section 4): a constant torque (type A) or
// Ai et al.'s elastic-plastic spring-dashpot.
enum class RollingModel { constant, epsd };

struct PairParams {
  PairForm form = PairForm::restitution_duration;
  double restitution = 0.5;         // e (the paper's e_n ~ 0.5 for the ball)
  double contact_duration = 50e-6;  // t_c, s (10 dt)
  double stiffness = 0;             // k_n, N/m
  double damping = 0;               // g_n, kg/s
  double effective_modulus = 0;     // hertz: E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2), Pa (from the materials)
  // Friction and rotation (docs/model.md section 4): off at mu = mu_r = 0, the paper's model.
  double friction = 0;                          // Coulomb mu
  double tangential_stiffness_ratio = 2.0 / 7;  // k_t / k_n, linear laws (2/7: the tangential period is the normal one)
  double tangential_damping_ratio = 0.5;        // g_t / g_n, linear laws
  double rolling_friction = 0;                  // mu_r: the rolling torque's limit mu_r R* F_n
  RollingModel rolling_model = RollingModel::constant;
  double rolling_damping_ratio = 0.3;  // epsd: eta_r, the rolling dashpot's fraction of critical
  double effective_shear_modulus = 0;  // hertz: G* = 1 / ((2 - nu1)/G1 + (2 - nu2)/G2), Pa (from the materials)
  // Cohesion (docs/model.md section 4): SJKR's attraction k A over the contact area; 0 = none.
  double cohesion_energy_density = 0;  // k, J/m^3
};

// Hertz's E* and G* of one pair of materials (Pa).
struct MaterialPairModuli {
  double effective_modulus = 0, effective_shear_modulus = 0;
};

// The balls' materials where some ball pair type takes Hertz's law (resolve_hertz_moduli;
// else empty): the ball pair types' moduli with a ball of each material, numbered in the
// order the balls first name them. PairParams::effective_modulus of ball_vial,
// ball_particle and ball_ball is that of ball[0]'s material (index 0).
struct BallMaterials {
  static constexpr int max_materials = 3;  // the kernels' law slots (kernels/contact_law.hpp)
  static constexpr int max_balls = 16;     // balls whose material the kernels tell apart (with 2 or more)
  std::vector<int> of_ball;                // per ball
  std::vector<MaterialPairModuli> with_vial, with_powder;  // [m]
  std::vector<std::vector<MaterialPairModuli>> with_ball;  // [m1][m2]
  int count() const { return static_cast<int>(with_vial.size()); }
};

struct ContactParams {
  PairParams pair[pair_type_count];  // indexed by PairType
  bool clamp_attraction = true;      // clamp Eq. (1) at >= 0 (docs/model.md section 4)
  BallMaterials ball_materials;      // derived from the materials, not read
  PairParams& operator[](PairType t) { return pair[static_cast<int>(t)]; }
  const PairParams& operator[](PairType t) const { return pair[static_cast<int>(t)]; }
};

struct NeighborParams {
  double skin = 0.3e-3;           // m: list radius = max(2 a_max, d_ig) + skin (docs/performance.md)
  int reorder_every_builds = 20;  // renumber the grains in space order every n-th build (0: never)
};

struct SettlingParams {
  std::string placement = "random";        // random sequential placement, seeded by run.seed
  double max_time = 0.5;                   // s of settling before giving up with a warning
  double kinetic_energy_per_body = 1e-12;  // J: settled when the mean KE falls below this
  double drag = 20;  // 1/s: numerical drag while settling only (frictionless grains do not come to rest)
};

enum class IgnitionStart { random_particle, hardest_hit, dose };

struct ReactionParams {
  bool enabled = true;
  double rate_constant = 6.86e-2;
  double avrami_exponent = 1.65;
  double time_unit = 1e-3;             // s (docs/model.md section 6: calibrated; t in s is far too slow)
  double initial_temperature = 298;    // K
  double maximum_temperature = 2183;   // K: the measured maximum (T_ad = 1991 K < T_ig)
  double ignition_temperature = 1993;  // K
  double ignition_distance = 0.7e-3;   // m
  int check_interval_steps = 1;
  double ignition_start_time = 1.0;  // s: after the paper's ~1 s relaxation
  IgnitionStart start = IgnitionStart::random_particle;
  double critical_dose = 0;  // J: start = dose ignites the first grain whose dose reaches it
  // How the reaction spreads: "distance" (the paper's rule: a hot grain within d_ig) or
  // "thermal" (a grain whose own temperature reaches T_ig; the heat on).
  std::string spread = "distance";
};

// Heat (docs/model.md section 12): off, every grain's temperature is the reaction's adiabatic
// map alone.
struct ThermalParams {
  bool enabled = false;
  double vial_temperature = 298;  // K: the vial's walls, held fixed (or the lumped vial's at the start)
  double vial_heat_capacity = 0;  // J/K: 0, the vial held at vial_temperature; else a lumped body
  bool dissipation_heats = true;  // each body's dose (its shares of the contacts' dissipation) heats it
};

struct OutputParams {
  double trajectory_interval = 1e-4;    // s between trajectory rows
  double snapshot_interval = 10e-3;     // s between particle snapshots (VTP); 0 = none
  double reaction_interval = 5e-5;      // s between rows of reaction.csv (new ignitions are exact per row)
  double dissipation_interval = 1e-3;   // s between rows of dissipation.csv; 0 = no dissipation accounted
  double thermal_interval = 1e-3;       // s between rows of thermal.csv (with the heat on)
  double impact_speed_threshold = 0.5;  // m/s: slower ball contacts are rests, not impacts
  double steady_state_start = 0.5;      // s: impacts after this count towards the mean
  double progress_interval = 2.0;       // s of wall time between progress lines
  double checkpoint_interval = 0.1;     // s of simulated time between checkpoints; 0 = on a signal only
};

struct RenderParams {
  bool enabled = true;             // footage from the running simulation
  bool movies = true;              // MP4 per camera where ffmpeg is on the PATH
  std::string backend = "osmesa";  // OpenGL context: "osmesa" or "egl"
  double start_time = 0.95;        // s: footage window (default: the combustion window)
  double end_time = 1e30;          // s: until the end of the run
  std::string cameras_toml;        // the [[render.camera]] array as TOML text, parsed by render/
};

struct RunConfig {
  RunParams run;
  VialParams vial;
  MotionParams motion;
  std::vector<BallParams> balls{BallParams{}};
  PowderParams powder;
  ContactParams contact;
  NeighborParams neighbors;
  SettlingParams settling;
  ReactionParams reaction;
  ThermalParams thermal;
  OutputParams output;
  RenderParams render;
  std::map<std::string, Material> materials = builtin_materials();
  std::string source;  // where the config came from
};

}  // namespace millfire
