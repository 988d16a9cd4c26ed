// The SJKR cohesion (kernels/cohesion_law.hpp) against its analytic results, on every
// backend, through the frictionless and the frictional force kernels:
// - a grain resting on the bottom of the side wall under gravity with the linear law
//   settles at the overlap where k_n d - k pi d (2a - d) = m g (a quadratic in d);
// - a grain hanging from the top of the side wall with Hertz's law holds at the overlap
//   where k pi d (2a - d) - (4/3) E* sqrt(R*) d^1.5 = m g when its weight is 0.8 of the
//   pull-off force (the largest net attraction) and falls when it is 1.25 of it;
// - a grain bouncing in a cohesive contact without damping keeps its energy, the cohesion's
//   potential -k (integral of A) included, within the step's rounding of the orbit;
// and the contact areas and their integrals (the cohesion's potential energy) against
// their limits and a numerical quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"
#include "engine/simulation_on.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "test_paths.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class Cohesion : public ::testing::Test {};
TYPED_TEST_SUITE(Cohesion, Backends);

// One grain and the ball in the resting vial of configs/small_test.toml.
RunConfig one_grain(const std::vector<std::string>& more) {
  std::vector<std::string> sets = {"powder.count=1", "motion.stroke_amplitude_mm=0", "reaction.enabled=false",
                                   "neighbors.reorder_every_builds=0"};
  sets.insert(sets.end(), more.begin(), more.end());
  return parse_config(apply_overrides(read_text_file(source_file("configs/small_test.toml")), sets), "one grain");
}

struct Hanging {
  double overlap;     // of the grain with the side wall, at the end
  double grain_mass;  // kg
  double gravity;     // m/s^2
  double last_speed;  // m/s
  double depth;       // of the grain's centre below the axis, along gravity (m)
};

// The grain at overlap `start` with the side wall, on the line through the axis along
// gravity (`up`: against it, at the top), at rest, the ball resting far away; `steps`
// steps on.
template <class ExecSpace>
Hanging grain_at_the_side(const RunConfig& c, double start, bool up, long steps) {
  SimulationOn<ExecSpace> sim(c);
  const Vec3 g = frame_terms(sim.motion().at(0)).gravity;
  const double g_norm = std::sqrt(dot(g, g));
  EXPECT_LT(std::fabs(g.x), 1e-12 * g_norm) << "gravity across the axis";
  const Vec3 down = (1 / g_norm) * g;
  const double R = 0.5 * c.vial.diameter, a = 0.5 * c.powder.diameter, b = 0.5 * c.balls[0].diameter;
  const Vec3 at = (up ? -1.0 : 1.0) * (R - a + start) * down;
  HostState s;
  s.powder_position = {0.25 * c.vial.length, at.y, at.z};
  s.powder_velocity = {0, 0, 0};
  const Vec3 ball = (R - b) * down;
  s.ball_position = {-0.5 * c.vial.length + b + 1e-3, ball.y, ball.z};
  s.ball_velocity = {0, 0, 0};
  sim.start_from(s, 0);
  sim.steps(steps);
  const HostState h = sim.copy_state(StateParts::bodies_and_velocities);
  const double y = h.powder_position[1], z = h.powder_position[2];
  const double vy = h.powder_velocity[1], vz = h.powder_velocity[2];
  const auto mass = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sim.device_state().powder.mass);
  return {a + std::sqrt(y * y + z * z) - R, mass(0), g_norm, std::sqrt(vy * vy + vz * vz), y * down.y + z * down.z};
}

constexpr double pi = 3.14159265358979323846;

// Resting on the bottom: k_n d - k pi d (2a - d) = m g.
template <class ExecSpace>
void expect_the_resting_overlap(const std::vector<std::string>& friction) {
  std::vector<std::string> sets = {"contact.particle_vial={ restitution = 0.1, contact_duration_us = 100 }"};
  sets.insert(sets.end(), friction.begin(), friction.end());
  RunConfig c = one_grain(sets);
  const double a = 0.5 * c.powder.diameter;
  const PairLaw law = contact_laws_from(c.contact)[PairType::particle_vial];
  // k such that the cohesion's stiffness 2 pi a k is half the spring's.
  const Hanging probe = grain_at_the_side<ExecSpace>(c, 0, false, 1);
  const double k_n = law.normal.linear.k_n(probe.grain_mass);
  const double k = 0.25 * k_n / (pi * a);
  c.contact.pair[static_cast<int>(PairType::particle_vial)].cohesion_energy_density = k;
  const double mg = probe.grain_mass * probe.gravity;
  const double B = k_n - 2 * pi * a * k;
  const double expected = (-B + std::sqrt(B * B + 4 * pi * k * mg)) / (2 * pi * k);
  const Hanging h = grain_at_the_side<ExecSpace>(c, 0, false, 20000);
  std::printf("%s: resting overlap %.9e m, expected %.9e m (without cohesion %.3e m), speed %.1e m/s\n",
              ExecSpace::name(), h.overlap, expected, mg / k_n, h.last_speed);
  EXPECT_NEAR(h.overlap, expected, 1e-7 * expected);
  EXPECT_GT(h.overlap, 1.9 * mg / k_n) << "cohesion draws the grain in";
  EXPECT_LT(h.last_speed, 1e-9);
}

TYPED_TEST(Cohesion, AGrainRestsAtTheOverlapOfItsForceBalance) { expect_the_resting_overlap<TypeParam>({}); }
TYPED_TEST(Cohesion, AGrainRestsAtTheOverlapOfItsForceBalanceWithFriction) {
  expect_the_resting_overlap<TypeParam>({"contact.particle_vial.friction=0.3"});
}

// e = 1: the grain dropped into the cohesive contact from three times the resting overlap
// oscillates; kinetic + gravitational + elastic + cohesive energy stays within 1 % of the
// oscillation's energy, where the cohesive potential alone is twice that.
TYPED_TEST(Cohesion, AnUndampedCohesiveContactKeepsItsEnergy) {
  RunConfig c = one_grain({"contact.particle_vial={ restitution = 1, contact_duration_us = 100 }",
                           "contact.ball_vial={ restitution = 1, contact_duration_us = 100 }"});
  const double a = 0.5 * c.powder.diameter, R = 0.5 * c.vial.diameter;
  const Hanging probe = grain_at_the_side<TypeParam>(c, 0, false, 1);
  const ContactLaws laws = contact_laws_from(c.contact);
  const double k_n = laws[PairType::particle_vial].normal.linear.k_n(probe.grain_mass);
  const double k = 0.25 * k_n / (pi * a);
  c.contact.pair[static_cast<int>(PairType::particle_vial)].cohesion_energy_density = k;
  const double mg = probe.grain_mass * probe.gravity, B = k_n - 2 * pi * a * k;
  const double resting = (-B + std::sqrt(B * B + 4 * pi * k * mg)) / (2 * pi * k);

  SimulationOn<TypeParam> sim(c);
  const Vec3 g = frame_terms(sim.motion().at(0)).gravity;
  const Vec3 down = (1 / std::sqrt(dot(g, g))) * g;
  HostState s = sim.copy_state(StateParts::bodies_and_velocities);
  const Vec3 at = (R - a + 3 * resting) * down;
  s.powder_position = {0.25 * c.vial.length, at.y, at.z};
  s.powder_velocity = {0, 0, 0};
  // The ball at rest where its weight and its spring balance: its energy stays as it is.
  const double b = 0.5 * c.balls[0].diameter, ball_mass = c.balls[0].mass;
  const Vec3 ball = (R - b + ball_mass * probe.gravity / laws[PairType::ball_vial].normal.linear.k_n(ball_mass)) * down;
  s.ball_position = {-0.5 * c.vial.length + b + 1e-3, ball.y, ball.z};
  s.ball_velocity = {0, 0, 0};
  sim.start_from(s, 0);
  auto grain_energy = [&] {
    return energy(TypeParam(), sim.device_state(), sim.neighbor_list(), sim.contact_model(), g);
  };
  const EnergyTally start = grain_energy();
  const double oscillation = 0.5 * (k_n - 2 * pi * a * k) * std::pow(2 * resting, 2);
  const double cohesive = k * PlaneContactArea::area_integral(a, 3 * resting);
  double drift = 0;
  for (int n = 0; n < 200; ++n) {
    sim.steps(10);
    drift = std::max(drift, std::fabs(grain_energy().total() - start.total()));
  }
  std::printf("%s: energy drift %.3e J, oscillation %.3e J, cohesive potential at the start %.3e J\n",
              TypeParam::name(), drift, oscillation, cohesive);
  EXPECT_LT(drift, 0.01 * oscillation);
  EXPECT_GT(cohesive, 2 * oscillation) << "the cohesive term is no rounding";
}

// Hertz's law at the side: the net attraction h(d) = k pi d (2a - d) - S sqrt(R* d) d,
// S = (4/3) E*, R* the side's.
struct HertzCohesion {
  double k, S, R_star, a;
  double attraction(double d) const { return k * pi * d * (2 * a - d) - S * std::sqrt(R_star * d) * d; }
  // h'(d) = 0: with x = sqrt(d), 2 pi k x^2 + 1.5 S sqrt(R*) x - 2 pi k a = 0.
  double strongest_overlap() const {
    const double p = 1.5 * S * std::sqrt(R_star);
    const double x = (-p + std::sqrt(p * p + 16 * pi * pi * k * k * a)) / (4 * pi * k);
    return x * x;
  }
  double pull_off() const { return attraction(strongest_overlap()); }
  // The overlap beyond the strongest where h = f (it falls from pull_off() to 0 there).
  double holding_overlap(double f) const {
    double lo = strongest_overlap(), hi = 2 * a;
    while (attraction(hi) > 0) hi *= 0.5;  // hi: past the zero of h
    for (int n = 0; n < 200; ++n) {
      const double mid = 0.5 * (lo + hi);
      (attraction(mid) > f ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

template <class ExecSpace>
void expect_a_pull_off(const std::vector<std::string>& friction) {
  std::vector<std::string> sets = {"materials.soft={ youngs_modulus_GPa = 0.02, poisson_ratio = 0.3 }",
                                   "powder.material=soft",
                                   "contact.particle_vial={ model = \"hertz\", restitution = 0.2 }"};
  sets.insert(sets.end(), friction.begin(), friction.end());
  RunConfig c = one_grain(sets);
  const double a = 0.5 * c.powder.diameter, R = 0.5 * c.vial.diameter;
  const PairLaw law = contact_laws_from(c.contact)[PairType::particle_vial];
  const Hanging probe = grain_at_the_side<ExecSpace>(c, 0, false, 1);
  const double mg = probe.grain_mass * probe.gravity;
  HertzCohesion hc{0, law.normal.hertz.stiffness, a / std::sqrt(1 - a / R), a};
  for (const double weight_over_pull_off : {0.8, 1.25}) {
    // k for a pull-off of mg / weight_over_pull_off (it grows with k).
    double lo = 1, hi = 1e12;
    for (int n = 0; n < 200; ++n) {
      hc.k = std::sqrt(lo * hi);
      (hc.pull_off() * weight_over_pull_off < mg ? lo : hi) = hc.k;
    }
    c.contact.pair[static_cast<int>(PairType::particle_vial)].cohesion_energy_density = hc.k;
    const double start = 1.2 * hc.strongest_overlap();
    const Hanging h = grain_at_the_side<ExecSpace>(c, start, true, 20000);
    std::printf("%s: weight %.2f x pull-off (k = %.4g J/m^3): overlap %.6e m from %.6e m\n", ExecSpace::name(),
                weight_over_pull_off, hc.k, h.overlap, start);
    if (weight_over_pull_off < 1) {
      const double expected = hc.holding_overlap(mg);
      EXPECT_NEAR(h.overlap, expected, 1e-6 * expected);
      EXPECT_LT(h.depth, 0) << "it hangs at the top";
      EXPECT_LT(h.last_speed, 1e-9);
    } else {
      EXPECT_GT(h.depth, 0) << "it fell to the bottom";
    }
  }
}

TYPED_TEST(Cohesion, AHangingGrainHoldsBelowThePullOffForceAndFallsAboveIt) { expect_a_pull_off<TypeParam>({}); }
TYPED_TEST(Cohesion, AHangingGrainHoldsBelowThePullOffForceAndFallsAboveItWithFriction) {
  expect_a_pull_off<TypeParam>({"contact.particle_vial.friction=0.3"});
}

// The areas: a sphere pair's tends to the plane's as one radius grows, and its integral is
// the area's (Simpson's rule on 2000 panels).
TEST(CohesionAreas, TheSpherePairsAreaAndItsIntegral) {
  const double a = 3e-4;
  for (const double d : {1e-7, 1e-5, 1e-4}) {
    const SphereContactShape flat{a, 1e6 * a, a + 1e6 * a};
    EXPECT_NEAR(flat.area(d), PlaneContactArea::area(a, d), 1e-5 * PlaneContactArea::area(a, d));
    EXPECT_NEAR(flat.area_integral(d), PlaneContactArea::area_integral(a, d),
                1e-4 * PlaneContactArea::area_integral(a, d));
    for (const double a2 : {a, 0.5 * a, 3 * a}) {
      const SphereContactShape shape{a, a2, a + a2};
      const int n = 2000;
      double sum = shape.area(0) + shape.area(d);
      for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * shape.area(d * k / n);
      const double simpson = sum * d / (3 * n);
      EXPECT_NEAR(shape.area_integral(d), simpson, 1e-8 * simpson) << "a2 " << a2 << ", d " << d;
    }
  }
  // The plane's: pi d (2a - d), and its integral pi d^2 (a - d/3).
  EXPECT_DOUBLE_EQ(PlaneContactArea::area(1, 0.5), pi * 0.75);
  EXPECT_DOUBLE_EQ(PlaneContactArea::area_integral(1, 0.5), pi * 0.25 * (1 - 0.5 / 3));
}

}  // namespace
}  // namespace millfire::test
