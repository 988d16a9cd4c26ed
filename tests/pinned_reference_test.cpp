// Pinned references per backend, in the manner of LAMMPS' force-style unit tests: for each
// contact form ((e, t_c) with the clamp, raw (k_n, g_n) without it) and each vial motion
// (spex8000, harmonic, table), a small fixed configuration (48 grains packed against each
// other, a wall and a ball that presses into them and heads for a base) is restarted from
// a stored state at a stored step; its forces and energies there and its state 100 steps
// later are compared with tests/reference/<case>.toml on every compiled backend, through
// the simulation's own restart and step (SimulationOn: list, renumbering, fused kernels).
//
// Tolerances, per quantity (CUDA contracts multiply-adds, so its last bits may differ):
//   forces      max |F - F_ref| <= 1e-11 max |F_ref|
//   energies    |E - E_ref|     <= 1e-11 (|E_kin| + |E_grav| + |E_el|)_ref
//   positions   max |r - r_ref| <= 1e-13 m   (1e-10 of the vial's 8 mm, after 100 steps)
//   velocities  max |v - v_ref| <= 1e-10 max |v_ref|
// The references were made on Serial and validated by an independent host implementation of
// the step (tests/host_reference_step.hpp), a check rerun here on every test run:
//   forces and energies to 1e-12 relative, positions after 100 steps to 1e-14 m, velocities
//   to 1e-11 relative (measured: 3e-15, 2e-17 m and 4e-14).
//
// Regenerate (after a change of the model that is meant to change results; say why in the
// commit) with:
//   MILLFIRE_WRITE_REFERENCES=tests/reference build/tests/millfire_tests
//   --gtest_filter=PinnedReferenceFiles.WriteWhenAsked
#include <unistd.h>

#include <Kokkos_Core.hpp>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"
#include "engine/simulation_on.hpp"
#include "host_reference_step.hpp"
#include "model/config.hpp"
#include "pinned_reference_io.hpp"
#include "test_paths.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

namespace fs = std::filesystem;

const char* const case_names[] = {"etc_clamped_spex8000",   "etc_clamped_harmonic",   "etc_clamped_table",
                                  "raw_unclamped_spex8000", "raw_unclamped_harmonic", "raw_unclamped_table"};

fs::path reference_dir() { return source_file("tests/reference"); }

// The config's table (motion_table.csv) written beside a copy of the config in a scratch
// directory, so that relative table_file resolves as for a user's config.
struct CaseFiles {
  fs::path dir;
  RunConfig config;
  explicit CaseFiles(const PinnedReference& r) {
    dir = fs::temp_directory_path() / ("millfire_pinned_" + r.name + "_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    if (!r.table_csv.empty()) std::ofstream(dir / "motion_table.csv") << r.table_csv;
    std::ofstream(dir / (r.name + ".toml")) << r.config_toml;
    config = load_config_file((dir / (r.name + ".toml")).string());
  }
  ~CaseFiles() {
    std::error_code ignored;
    fs::remove_all(dir, ignored);
  }
};

// ---- The cases, as made when the references are written --------------------------------

// A uniform double in [lo, hi) from the 64-bit Mersenne twister's raw output (whose sequence
// the standard fixes), so the stored start state does not depend on a library's distributions.
double uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

std::string motion_table_csv() {
  std::string csv = "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad\n";
  const double f = 14.58, w = 2 * M_PI * f;
  char line[256];
  for (int i = 0; i < 64; ++i) {
    const double t = i / (64 * f);
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", t, 20e-3 * std::sin(w * t),
                  4e-3 * std::cos(w * t), 3e-3 * std::sin(2 * w * t + 0.3), 0.10 * std::sin(w * t),
                  0.05 * std::sin(2 * w * t), 0.20 * std::cos(w * t) + 0.1);
    csv += line;
  }
  return csv;
}

PinnedReference make_case(const std::string& name) {
  const bool raw = name.rfind("raw", 0) == 0;
  const std::string motion = name.substr(name.rfind('_') + 1);
  PinnedReference r;
  r.name = name;
  r.start_step = 2345;  // t = 11.725 ms: the vial well into its stroke
  r.steps = 100;
  std::string contact = raw ? "clamp_attraction = false\n"
                              "ball_vial = { stiffness_N_per_m = 4e6, damping_kg_per_s = 20 }\n"
                              "particle_vial = { stiffness_N_per_m = 3000, damping_kg_per_s = 0.01 }\n"
                              "ball_particle = { stiffness_N_per_m = 3000, damping_kg_per_s = 0.01 }\n"
                              "particle_particle = { stiffness_N_per_m = 1500, damping_kg_per_s = 0.005 }\n"
                              "ball_ball = { stiffness_N_per_m = 4e6, damping_kg_per_s = 20 }\n"
                            : "clamp_attraction = true\n"
                              "ball_vial = { restitution = 0.4, contact_duration_us = 50 }\n"
                              "particle_vial = { restitution = 0.5, contact_duration_us = 50 }\n"
                              "ball_particle = { restitution = 0.5, contact_duration_us = 50 }\n"
                              "particle_particle = { restitution = 0.6, contact_duration_us = 50 }\n"
                              "ball_ball = { restitution = 0.5, contact_duration_us = 50 }\n";
  std::string motion_keys = "model = \"" + motion + "\"\n";
  if (motion == "table") {
    motion_keys += "table_file = \"motion_table.csv\"\n";
    r.table_csv = motion_table_csv();
  }
  r.config_toml = "[run]\ntime_step_s = 5e-6\nseed = 1\n[vial]\nlength_mm = 8\ndiameter_mm = 8\n[motion]\n" +
                  motion_keys + "[[ball]]\nmass_g = 1\ndiameter_mm = 4\n[powder]\ncount = 48\nmass_g = 7e-4\n" +
                  "diameter_mm = 0.6\n[contact]\n" + contact +
                  "[neighbors]\nreorder_every_builds = 2\n[reaction]\nenabled = false\n[render]\nenabled = false\n";
  // 45 grains on a jittered 5 x 3 x 3 lattice 0.56 mm apart (each overlaps its neighbours by
  // about 40 um), one against the -x base, one against the side, one free; the ball presses
  // into the lattice's +x face and moves towards the +x base, 0.15 mm away.
  std::mt19937_64 rng(20261215);
  auto& p = r.start.powder_position;
  auto& v = r.start.powder_velocity;
  for (int i = 0; i < 5; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k) {
        p.insert(p.end(), {-1.5e-3 + (i - 2) * 0.56e-3 + uniform(rng, -20e-6, 20e-6),
                           j * 0.56e-3 + uniform(rng, -20e-6, 20e-6), k * 0.56e-3 + uniform(rng, -20e-6, 20e-6)});
      }
  p.insert(p.end(), {-3.75e-3, 0.5e-3, 0.2e-3, 0.3e-3, 3.72e-3, 0.1e-3, 1.0e-3, -2.0e-3, 2.0e-3});
  for (size_t k = 0; k < p.size(); ++k) v.push_back(uniform(rng, -0.2, 0.2));
  r.start.ball_position = {1.85e-3, 0.2e-3, -0.1e-3};
  r.start.ball_velocity = {0.8, -0.05, 0.02};
  return r;
}

// ---- Running a case ------------------------------------------------------------------------

struct Outcome {
  std::vector<double> powder_force, ball_force;
  EnergyTally start, end;
  PinnedState end_state;
};

// The grains' rows of an (n, 3) device view back in their own numbering.
template <class View, class Ids>
std::vector<double> in_own_order(const View& v, const Ids& ids) {
  const auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), ids);
  std::vector<double> out(3 * h.extent(0));
  for (size_t k = 0; k < h.extent(0); ++k)
    for (int d = 0; d < 3; ++d) out[3 * static_cast<size_t>(id(k)) + d] = h(k, d);
  return out;
}

template <class ExecSpace>
Outcome run_case(const PinnedReference& r) {
  CaseFiles files(r);
  SimulationOn<ExecSpace> sim(files.config);
  HostState s;
  s.powder_position = r.start.powder_position;
  s.powder_velocity = r.start.powder_velocity;
  s.ball_position = r.start.ball_position;
  s.ball_velocity = r.start.ball_velocity;
  sim.start_from(s, r.start_step);
  auto energy_now = [&] {
    const Vec3 g = frame_terms(sim.motion().at(sim.time())).gravity;
    return energy(ExecSpace(), sim.device_state(), sim.neighbor_list(), sim.contact_model(), g);
  };
  Outcome o;
  const auto& state = sim.device_state();
  o.powder_force = in_own_order(state.powder.force, sim.original_id());
  for (const auto& row : host_rows(state.balls.force)) o.ball_force.insert(o.ball_force.end(), row.begin(), row.end());
  o.start = energy_now();
  sim.steps(r.steps);
  o.end = energy_now();
  const HostState h = sim.copy_state(StateParts::bodies_and_velocities);
  o.end_state = {h.powder_position, h.powder_velocity, h.ball_position, h.ball_velocity};
  return o;
}

// The same case on the host reference step.
Outcome run_on_host(const PinnedReference& r) {
  CaseFiles files(r);
  const RunConfig& c = files.config;
  auto bodies = [](const std::vector<double>& pos, const std::vector<double>& vel, auto radius, auto mass) {
    std::vector<HostBody> out(pos.size() / 3);
    for (size_t i = 0; i < out.size(); ++i) {
      out[i].r = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
      out[i].v = {vel[3 * i], vel[3 * i + 1], vel[3 * i + 2]};
      out[i].radius = radius(i);
      out[i].mass = mass(i);
    }
    return out;
  };
  HostReferenceStep host(
      bodies(
          r.start.powder_position, r.start.powder_velocity, [&](size_t) { return 0.5 * c.powder.diameter; },
          [&](size_t) { return c.powder.mass; }),
      bodies(
          r.start.ball_position, r.start.ball_velocity, [&](size_t i) { return 0.5 * c.balls[i].diameter; },
          [&](size_t i) { return c.balls[i].mass; }),
      {0.5 * c.vial.diameter, 0.5 * c.vial.length}, contact_laws_from(c.contact));
  const auto motion = make_vial_motion(c.motion);
  const double dt = c.run.time_step;
  auto tally = [](const HostEnergy& e) { return EnergyTally{e.kinetic, e.gravitational, e.elastic}; };
  auto flat = [](const std::vector<HostBody>& b, bool velocity, bool force = false) {
    std::vector<double> out;
    for (const auto& x : b) {
      const Eigen::Vector3d& q = force ? x.f : velocity ? x.v : x.r;
      out.insert(out.end(), {q.x(), q.y(), q.z()});
    }
    return out;
  };
  Outcome o;
  o.powder_force = flat(host.powder(), false, true);
  o.ball_force = flat(host.balls(), false, true);
  FrameTerms now = frame_terms(motion->at(r.start_step * dt));
  o.start = tally(host.energy(now.gravity));
  for (long n = 1; n <= r.steps; ++n) {
    const FrameTerms next = frame_terms(motion->at((r.start_step + n) * dt));
    host.step(now, next, dt);
    now = next;
  }
  o.end = tally(host.energy(now.gravity));
  o.end_state = {flat(host.powder(), false), flat(host.powder(), true), flat(host.balls(), false),
                 flat(host.balls(), true)};
  return o;
}

// ---- Comparing -----------------------------------------------------------------------------

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}
std::vector<double> joined(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out = a;
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

struct Tolerances {
  double force, energy, position, velocity;  // relative, relative, m, relative
};
constexpr Tolerances backend_tolerances{1e-11, 1e-11, 1e-13, 1e-10};
constexpr Tolerances host_check_tolerances{1e-12, 1e-12, 1e-14, 1e-11};

void expect_matches(const PinnedReference& r, const Outcome& o, const Tolerances& tol, const std::string& who) {
  const double f_scale = max_abs(joined(r.powder_force, r.ball_force));
  const double df = max_difference(joined(o.powder_force, o.ball_force), joined(r.powder_force, r.ball_force));
  EXPECT_LE(df, tol.force * f_scale) << who << " " << r.name << ": forces (scale " << f_scale << " N)";
  auto energy_check = [&](const EnergyTally& e, double k, double g, double el, const char* when) {
    const double scale = std::fabs(k) + std::fabs(g) + std::fabs(el);
    EXPECT_LE(std::fabs(e.kinetic - k), tol.energy * scale) << who << " " << r.name << ": kinetic energy " << when;
    EXPECT_LE(std::fabs(e.gravitational - g), tol.energy * scale) << who << " " << r.name << ": gravity " << when;
    EXPECT_LE(std::fabs(e.elastic - el), tol.energy * scale) << who << " " << r.name << ": elastic " << when;
  };
  energy_check(o.start, r.kinetic, r.gravitational, r.elastic, "at the start");
  energy_check(o.end, r.end_kinetic, r.end_gravitational, r.end_elastic, "at the end");
  const double dr = max_difference(joined(o.end_state.powder_position, o.end_state.ball_position),
                                   joined(r.end.powder_position, r.end.ball_position));
  const std::vector<double> v_ref = joined(r.end.powder_velocity, r.end.ball_velocity);
  const double dv = max_difference(joined(o.end_state.powder_velocity, o.end_state.ball_velocity), v_ref);
  EXPECT_LE(dr, tol.position) << who << " " << r.name << ": positions after " << r.steps << " steps";
  EXPECT_LE(dv, tol.velocity * max_abs(v_ref)) << who << " " << r.name << ": velocities after " << r.steps << " steps";
  std::printf("%s %-24s |dF| %.1e of %.2e N, |dr| %.1e m, |dv| %.1e of %.2e m/s\n", who.c_str(), r.name.c_str(), df,
              f_scale, dr, dv, max_abs(v_ref));
}

template <class ExecSpace>
class PinnedReferences : public ::testing::Test {};
TYPED_TEST_SUITE(PinnedReferences, Backends);

TYPED_TEST(PinnedReferences, EveryCaseMatchesItsStoredForcesEnergiesAndState) {
  for (const char* name : case_names) {
    const PinnedReference r = read_pinned_reference(reference_dir() / (std::string(name) + ".toml"));
    expect_matches(r, run_case<TypeParam>(r), backend_tolerances, TypeParam::name());
  }
}

// The independent check: the host's own step reproduces every stored reference, and the
// cases are not trivial (contacts of every kind at the start, the state moved).
TEST(PinnedReferenceFiles, TheHostReferenceStepReproducesThemAndTheyAreNotTrivial) {
  for (const char* name : case_names) {
    const PinnedReference r = read_pinned_reference(reference_dir() / (std::string(name) + ".toml"));
    expect_matches(r, run_on_host(r), host_check_tolerances, "host");
    EXPECT_GT(r.elastic, 0) << name;
    EXPECT_GT(max_abs(r.ball_force), 1e-3) << name << ": the ball touches something";
    EXPECT_GT(max_difference(r.end.ball_position, r.start.ball_position), 10e-6) << name;
  }
}

// Writes the references when MILLFIRE_WRITE_REFERENCES names a directory (see the top).
TEST(PinnedReferenceFiles, WriteWhenAsked) {
  const char* dir = std::getenv("MILLFIRE_WRITE_REFERENCES");
  if (!dir) GTEST_SKIP() << "set MILLFIRE_WRITE_REFERENCES=DIR to write the references";
  for (const char* name : case_names) {
    PinnedReference r = make_case(name);
    const Outcome o = run_case<Kokkos::Serial>(r);
    r.powder_force = o.powder_force;
    r.ball_force = o.ball_force;
    r.kinetic = o.start.kinetic;
    r.gravitational = o.start.gravitational;
    r.elastic = o.start.elastic;
    r.end = o.end_state;
    r.end_kinetic = o.end.kinetic;
    r.end_gravitational = o.end.gravitational;
    r.end_elastic = o.end.elastic;
    expect_matches(r, run_on_host(r), host_check_tolerances, "host");
    if (::testing::Test::HasFailure()) FAIL() << name << ": the host reference step disagrees; nothing written";
    write_pinned_reference(fs::path(dir) / (std::string(name) + ".toml"), r,
                           {"millfire pinned reference: " + std::string(name) + " (tests/pinned_reference_test.cpp).",
                            "Made on Serial, validated by the host reference step (tests/host_reference_step.hpp).",
                            "Regenerate: MILLFIRE_WRITE_REFERENCES=tests/reference build/tests/millfire_tests "
                            "--gtest_filter=PinnedReferenceFiles.WriteWhenAsked"});
  }
}

}  // namespace
}  // namespace millfire::test
