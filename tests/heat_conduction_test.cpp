// Heat conduction through the contacts (docs/model.md section 12): H = 2 k_eff sqrt(R* delta),
// the explicit update T += dt sum_j H_ij (T_j - T_i) / (m_i c_p), on bodies held in place.
//   two grains in contact relax to their heat-capacity-weighted mean, their difference by
//   the factor 1 - dt H (1/C_1 + 1/C_2) a step, towards exp(-H (1/C_1 + 1/C_2) t) as dt -> 0;
//   a grain on the vial's base relaxes to the vial's temperature at H_w / C;
//   a grain on a ball: the heat one loses the other gains, to round-off;
//   a line of touching grains carries a front as the same chain computed on the host does;
//   Serial and OpenMP give the same bits.
#include "kernels/heat_conduction.hpp"

#include <cmath>
#include <vector>

#include "engine/simulation_on.hpp"  // reaction_model_from, thermal_model_from
#include "test_contact_laws.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

constexpr double grain_radius = 0.15e-3, grain_mass = 6.4e-11;  // a titanium grain of 0.3 mm
constexpr double k_titanium = 21.9, c_titanium = 523, k_steel = 46.6, c_steel = 475;
constexpr double initial = 298;  // T0 of the reaction's map, K
const VialGeometry vial{10e-3, 20e-3};

// The default config's heat: titanium grains, a steel vial at T0, the dissipation's heat
// off (these tests hold the bodies and account nothing unless they say so).
ThermalModel titanium_in_steel() {
  RunConfig config;
  config.thermal.enabled = true;
  config.thermal.dissipation_heats = false;
  return thermal_model_from(config);
}

// Bodies held where they are given, their temperatures set, the heat's two stages stepped.
template <class ExecSpace>
struct HeldBodies {
  using memory_space = typename ExecSpace::memory_space;
  KernelSystem<ExecSpace> sys;
  ThermalState<memory_space> thermal;
  ReactionModel reaction = reaction_model_from(ReactionParams{});

  HeldBodies(const std::vector<BodySpec>& powder, const std::vector<BodySpec>& balls, double dt,
             const ThermalModel& model = titanium_in_steel())
      : sys(powder, balls, vial, hertz_laws(0.9), dt, 2 * grain_radius, 0.1e-3),
        thermal(static_cast<int>(powder.size()), static_cast<int>(balls.size()), model) {
    Kokkos::deep_copy(thermal.balls_conductivity, k_steel);
    Kokkos::deep_copy(thermal.balls_heat_capacity, c_steel);
  }
  void set_grain(int i, double temperature) {
    Kokkos::deep_copy(Kokkos::subview(sys.state.reaction.temperature, i), temperature);
    Kokkos::deep_copy(Kokkos::subview(thermal.powder_rise, i), temperature - initial);
  }
  void set_ball(int b, double temperature) {
    Kokkos::deep_copy(Kokkos::subview(thermal.balls_temperature, b), temperature);
    Kokkos::deep_copy(Kokkos::subview(thermal.balls_rise, b), temperature - initial);
  }
  void steps(int count) {
    for (int s = 0; s < count; ++s) {
      conduct_heat(sys.exec, sys.state, sys.neighbors.rows(), sys.model.vial, thermal);
      warm_bodies(sys.exec, sys.state, thermal, reaction, sys.dissipation, sys.dt);
    }
  }
  std::vector<double> grains() const { return host_values(sys.state.reaction.temperature); }
  std::vector<double> balls() const { return host_values(thermal.balls_temperature); }
  double vial_temperature() const { return host_values(thermal.vial)[1]; }
};

BodySpec grain_at(double x, double y = 0, double z = 0) { return {{x, y, z}, {}, grain_radius, grain_mass}; }

// H of two spheres at overlap delta, and of a sphere on a plane.
double sphere_conductance(double k1, double k2, double a1, double a2, double delta) {
  return 2 * (2 * k1 * k2 / (k1 + k2)) * std::sqrt(a1 * a2 / (a1 + a2) * delta);
}

template <class ExecSpace>
class HeatConduction : public ::testing::Test {};
TYPED_TEST_SUITE(HeatConduction, Backends);

TYPED_TEST(HeatConduction, TwoGrainsInContactRelaxToTheirMeanAtTheAnalyticRate) {
  const double delta = 1e-6, t_end = 200e-6;
  const double h = sphere_conductance(k_titanium, k_titanium, grain_radius, grain_radius, delta);
  const double capacity = grain_mass * c_titanium, rate = 2 * h / capacity;
  const double t1 = 1000, t2 = 300, mean = 0.5 * (t1 + t2);
  std::vector<double> deviation;  // from the exponential, at each dt
  for (double dt : {1e-6, 0.5e-6}) {
    HeldBodies<TypeParam> b({grain_at(0), grain_at(2 * grain_radius - delta)}, {}, dt);
    b.set_grain(0, t1);
    b.set_grain(1, t2);
    const int n = static_cast<int>(std::lround(t_end / dt));
    b.steps(n);
    const auto t = b.grains();
    // The mean is kept to round-off; the difference shrinks by the explicit factor a step.
    EXPECT_NEAR(0.5 * (t[0] + t[1]), mean, 1e-12 * mean);
    const double explicit_difference = (t1 - t2) * std::pow(1 - dt * rate, n);
    EXPECT_NEAR(t[0] - t[1], explicit_difference, 1e-11 * (t1 - t2));
    deviation.push_back(std::fabs((t[0] - t[1]) - (t1 - t2) * std::exp(-rate * t_end)));
  }
  // The explicit update converges to the exponential at first order in dt.
  EXPECT_GT(deviation[0], 0);
  EXPECT_NEAR(deviation[0] / deviation[1], 2.0, 0.05);
}

TYPED_TEST(HeatConduction, AGrainOnTheBaseRelaxesToTheVialsTemperature) {
  const double delta = 2e-6, dt = 1e-6;
  HeldBodies<TypeParam> b({grain_at(-vial.half_length + grain_radius - delta)}, {}, dt);
  b.set_grain(0, 1500);
  b.steps(300);
  // On a plane R* = a; k_eff of titanium and steel in series.
  const double h = 2 * (2 * k_titanium * k_steel / (k_titanium + k_steel)) * std::sqrt(grain_radius * delta);
  const double expected = initial + (1500 - initial) * std::pow(1 - dt * h / (grain_mass * c_titanium), 300);
  EXPECT_NEAR(b.grains()[0], expected, 1e-10 * 1500);
  EXPECT_LT(b.grains()[0], 1500 - 100);  // it has cooled, not stood still
  // A grain clear of every wall and grain keeps its temperature exactly.
  HeldBodies<TypeParam> alone({grain_at(0)}, {}, dt);
  alone.set_grain(0, 1500);
  alone.steps(10);
  EXPECT_EQ(alone.grains()[0], 1500);
}

TYPED_TEST(HeatConduction, WhatAGrainLosesToABallTheBallGains) {
  const double ball_radius = 6.2e-3, ball_mass = 8e-3, delta = 1e-6, dt = 1e-6;
  const BodySpec ball{{0, 0, 0}, {}, ball_radius, ball_mass};
  HeldBodies<TypeParam> b({grain_at(ball_radius + grain_radius - delta), grain_at(0, 5e-3 + 0.5e-3, 5e-3)}, {ball}, dt);
  b.set_grain(0, 2000);
  b.set_ball(0, 400);
  b.steps(100);
  const auto g = b.grains();
  const auto t = b.balls();
  const double grain_capacity = grain_mass * c_titanium, ball_capacity = ball_mass * c_steel;
  const double lost = grain_capacity * (2000 - g[0]), gained = ball_capacity * (t[0] - 400);
  EXPECT_GT(lost, 0);
  // To the round-off of the ball's temperature (400 K held to 1e-13 K, against a rise of 1e-5 K).
  EXPECT_NEAR(gained, lost, 1e-6 * lost);
  const double h = sphere_conductance(k_titanium, k_steel, grain_radius, ball_radius, delta);
  EXPECT_NEAR(g[0] - t[0], 1600 * std::pow(1 - dt * h * (1 / grain_capacity + 1 / ball_capacity), 100), 1e-9 * 1600);
  EXPECT_EQ(g[1], initial);  // the grain touching nothing
}

// Grains on a line along y, each overlapping the next by delta; the first held hot by its
// own start, the front computed on the host by the same explicit chain.
template <class ExecSpace>
std::vector<double> front_along_a_line(int grains, int steps, double dt, double delta) {
  std::vector<BodySpec> line;
  for (int i = 0; i < grains; ++i) line.push_back(grain_at(0, -5e-3 + i * (2 * grain_radius - delta)));
  HeldBodies<ExecSpace> b(line, {}, dt);
  b.set_grain(0, 2000);
  b.steps(steps);
  return b.grains();
}

TYPED_TEST(HeatConduction, ALineOfGrainsCarriesTheFrontTheExplicitChainGives) {
  const int grains = 20, steps = 400;
  const double dt = 1e-6, delta = 1e-6;
  const auto t = front_along_a_line<TypeParam>(grains, steps, dt, delta);
  const double h = sphere_conductance(k_titanium, k_titanium, grain_radius, grain_radius, delta);
  const double capacity = grain_mass * c_titanium;
  std::vector<double> host(grains, initial);
  host[0] = 2000;
  for (int s = 0; s < steps; ++s) {
    std::vector<double> next = host;
    for (int i = 0; i < grains; ++i) {
      double flow = 0;
      if (i > 0) flow += h * (host[i - 1] - host[i]);
      if (i + 1 < grains) flow += h * (host[i + 1] - host[i]);
      next[i] = host[i] + dt * flow / capacity;
    }
    host = next;
  }
  for (int i = 0; i < grains; ++i) EXPECT_NEAR(t[i], host[i], 1e-9 * 2000) << "grain " << i;
  EXPECT_GT(t[5], initial + 1);  // the front has travelled
  double heat = 0;
  for (double x : t) heat += x - initial;
  EXPECT_NEAR(heat, 2000 - initial, 1e-10 * 2000);
}

TYPED_TEST(HeatConduction, ACollisionsDissipatedEnergyHeatsItsTwoGrainsHalfEach) {
  // Two of the paper's grains (0.6 mm, 0.7 mg) meet head-on at 1 m/s in a vial far away.
  const double a = 0.3e-3, m = 7e-7, dt = 1e-7;
  const VialGeometry far{50e-3, 100e-3};
  KernelSystem<TypeParam> sys({{{-a - 1e-6, 0, 0}, {0.5, 0, 0}, a, m}, {{a + 1e-6, 0, 0}, {-0.5, 0, 0}, a, m}}, {}, far,
                              hertz_laws(0.5), dt, 2 * a, 0.1e-3);
  ThermalModel heat = titanium_in_steel();
  heat.dissipation_heats = true;
  sys.thermal = ThermalState<typename TypeParam::memory_space>(2, 0, heat);
  sys.account_dissipation();
  const FrameTerms rest{};
  for (int s = 0; s < 4000; ++s) sys.step(rest);
  const auto v = host_rows(sys.state.powder.velocity);
  ASSERT_LT(v[0][0], 0) << "the grains have not parted";
  const DissipationTotals d = sys.dissipated();
  const double dissipated = d.grains[0] + d.grains[1] + d.grains[2];
  const auto t = host_values(sys.state.reaction.temperature);
  const double capacity = m * c_titanium;
  EXPECT_GT(dissipated, 1e-9);
  // Half each (the same bits: the same contact's halves), all of it in the grains' heat.
  EXPECT_EQ(t[0], t[1]);
  EXPECT_NEAR(capacity * ((t[0] - initial) + (t[1] - initial)), dissipated, 1e-9 * dissipated);
  // A restitution of 0.5 takes 3/4 of the relative motion's 1/2 m* v^2.
  EXPECT_NEAR(dissipated, 0.75 * 0.5 * (m / 2) * 1.0, 0.05 * dissipated);
}

TYPED_TEST(HeatConduction, ALumpedVialTakesWhatItsWallsConductToRoundOff) {
  // A grain on the base at 1500 K, one on the side at 298 K, a 2 mm steel ball on the base
  // at 500 K; the vial a lumped body of 1e-4 J/K at 298 K.
  const double delta = 1e-6, dt = 1e-6, ball_radius = 1e-3, ball_mass = 3.27e-5, vial_capacity = 1e-4;
  ThermalModel model = titanium_in_steel();
  model.vial_heat_capacity = vial_capacity;
  const BodySpec ball{{-vial.half_length + ball_radius - delta, 3e-3, 0}, {}, ball_radius, ball_mass};
  HeldBodies<TypeParam> b(
      {grain_at(-vial.half_length + grain_radius - delta), grain_at(0, vial.radius - grain_radius + delta)}, {ball}, dt,
      model);
  b.set_grain(0, 1500);
  b.set_grain(1, initial);
  b.set_ball(0, 500);
  const double grain_capacity = grain_mass * c_titanium, ball_capacity = ball_mass * c_steel;
  auto heat = [&] {
    const auto g = b.grains();
    return grain_capacity * ((g[0] - initial) + (g[1] - initial)) + ball_capacity * (b.balls()[0] - initial) +
           vial_capacity * (b.vial_temperature() - initial);
  };
  const double before = heat();
  b.steps(200);
  EXPECT_GT(b.vial_temperature(), initial + 0.5);  // the vial has warmed
  EXPECT_GT(b.grains()[1], initial);               // and warms the grain on its side
  const double exchanged = vial_capacity * (b.vial_temperature() - initial);
  EXPECT_NEAR(heat(), before, 1e-9 * exchanged);
}

// The adiabatic limit: a burning grain that touches nothing, with no dose, is at the
// reaction's map exactly, whatever its conversion.
TYPED_TEST(HeatConduction, AGrainThatNothingHeatsFollowsTheReactionsMapExactly) {
  HeldBodies<TypeParam> b({grain_at(0), grain_at(0, 3e-3)}, {}, 1e-6);
  for (double alpha : {0.0, 0.25, 0.899, 1.0}) {
    Kokkos::deep_copy(Kokkos::subview(b.sys.state.reaction.conversion, 0), alpha);
    b.steps(3);
    EXPECT_EQ(b.grains()[0], b.reaction.temperature(alpha)) << "alpha " << alpha;
    EXPECT_EQ(b.grains()[1], initial);
  }
}

TYPED_TEST(HeatConduction, TheThermalSpreadIgnitesAGrainAtItsOwnTemperatureAlone) {
  // Grain 0 burns at 2100 K; grain 1 touches it at 1990 K, below T_ig = 1993 K; grain 2,
  // far from both, is at 1995 K.
  auto ignited = [](bool thermal_spread) {
    HeldBodies<TypeParam> b({grain_at(0), grain_at(2 * grain_radius - 1e-6), grain_at(0, 5e-3)}, {}, 1e-6);
    b.set_grain(0, 2100);
    b.set_grain(1, 1990);
    b.set_grain(2, 1995);
    Kokkos::deep_copy(Kokkos::subview(b.sys.state.reaction.ignition_time, 0), 0.1);
    ReactionModel m = reaction_model_from(ReactionParams{});
    m.thermal_spread = thermal_spread;
    spread_ignition(b.sys.exec, b.sys.state.reaction, b.sys.neighbors, b.sys.state.powder.position, m, 0.5);
    return host_values(b.sys.state.reaction.ignition_time);
  };
  const auto thermal = ignited(true), distance = ignited(false);
  EXPECT_EQ(thermal[1], -1);  // a hot neighbour alone does not ignite it
  EXPECT_EQ(thermal[2], 0.5);
  EXPECT_EQ(distance[1], 0.5);  // the paper's rule: within d_ig of a grain at T_ig
  EXPECT_EQ(distance[2], -1);
}

#if defined(KOKKOS_ENABLE_OPENMP) && defined(KOKKOS_ENABLE_SERIAL)
TEST(HeatConductionBackends, SerialAndOpenMPGiveTheSameBits) {
  const auto serial = front_along_a_line<Kokkos::Serial>(40, 300, 1e-6, 2e-6);
  const auto openmp = front_along_a_line<Kokkos::OpenMP>(40, 300, 1e-6, 2e-6);
  ASSERT_EQ(serial.size(), openmp.size());
  for (size_t i = 0; i < serial.size(); ++i) EXPECT_EQ(serial[i], openmp[i]) << "grain " << i;
}
#endif

}  // namespace
}  // namespace millfire::test
