// JMAE kinetics and ignition spreading (docs/model.md section 6, the paper's Eq. (2)):
//   alpha(t) = 1 - exp(-k ((t - t_i)/t_unit)^n),  T = T0 + alpha (T_max - T0),
// and an unreacted grain ignites when a grain at T >= T_ig lies closer than d_ig; a grain
// ignited in a step ignites others from the next step on, whatever the backend.
#include "kernels/reaction.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "engine/simulation_on.hpp"  // reaction_model_from
#include "test_support.hpp"

namespace millfire::test {
namespace {

ReactionModel paper_model() { return reaction_model_from(ReactionParams{}); }

double host_conversion(const ReactionModel& m, double since) {
  return since <= 0 ? 0.0 : 1.0 - std::exp(-m.rate_constant * std::pow(since / m.time_unit, m.avrami_exponent));
}

// Time after ignition at which T reaches T_ig: alpha_ig = (T_ig - T0)/(T_max - T0).
double time_to_ignite_others(const ReactionModel& m) {
  const double alpha_ig =
      (m.ignition_temperature - m.initial_temperature) / (m.maximum_temperature - m.initial_temperature);
  return m.time_unit * std::pow(-std::log(1 - alpha_ig) / m.rate_constant, 1 / m.avrami_exponent);
}

// Grains fixed at `positions`, their reaction state, and the list the simulation uses.
template <class ExecSpace>
struct FixedPowder {
  using memory_space = typename ExecSpace::memory_space;
  ExecSpace exec;
  BodyViews<memory_space> powder;
  ReactionViews<memory_space> reaction;
  NeighborList<memory_space> neighbors;
  ReactionModel model;

  FixedPowder(const std::vector<std::array<double, 3>>& positions, const ReactionModel& m, Vec3 half_extent)
      : model(m) {
    std::vector<BodySpec> bodies;
    for (const auto& r : positions) bodies.push_back({r, {}, 0.05e-3, 1e-9});
    powder = KernelSystem<ExecSpace>::upload("test::powder", bodies);
    reaction = ReactionViews<memory_space>(static_cast<int>(positions.size()), m.initial_temperature);
    neighbors = NeighborList<memory_space>(make_grid_shape(half_extent, m.ignition_distance + 0.1e-3),
                                           m.ignition_distance, 0.1e-3);
    neighbors.build(exec, powder.position);
  }
  void set(int i, double ignition_time, double temperature) {
    Kokkos::deep_copy(Kokkos::subview(reaction.ignition_time, i), ignition_time);
    Kokkos::deep_copy(Kokkos::subview(reaction.temperature, i), temperature);
  }
  // What SimulationOn::step does for the reaction at time t: kinetics, then the rule.
  void step(double t) {
    advance_kinetics(exec, reaction, model, t);
    spread_ignition(exec, reaction, neighbors, powder.position, model, t);
  }
  std::vector<double> ignition_times() const { return host_values(reaction.ignition_time); }
};

template <class ExecSpace>
class Reaction : public ::testing::Test {};
TYPED_TEST_SUITE(Reaction, Backends);

TYPED_TEST(Reaction, KineticsOfOneGrainFollowEquation2) {
  const ReactionModel m = paper_model();
  const double t_i = 0.0123;
  FixedPowder<TypeParam> p({{0, 0, 0}, {0.5e-2, 0, 0}}, m, {1e-2, 1e-2, 1e-2});
  p.set(0, t_i, m.initial_temperature);  // grain 1 stays unreacted
  for (double since : {-1e-3, 0.0, 1e-6, 1e-4, 1e-3, 5e-3, 8e-3, 20e-3, 0.1}) {
    p.step(t_i + since);
    const auto alpha = host_values(p.reaction.conversion);
    const auto T = host_values(p.reaction.temperature);
    const double want = host_conversion(m, since);
    EXPECT_NEAR(alpha[0], want, 1e-12) << since;
    EXPECT_NEAR(T[0], m.initial_temperature + want * (m.maximum_temperature - m.initial_temperature),
                1e-12 * m.maximum_temperature)
        << since;
    EXPECT_EQ(alpha[1], 0.0);
    EXPECT_EQ(T[1], m.initial_temperature);
  }
  // The threshold of docs/model.md section 6: T_ig at alpha = 0.899, reached about 8 ms on.
  const double t_reach = time_to_ignite_others(m);
  EXPECT_NEAR(host_conversion(m, t_reach), 0.899, 5e-4);
  EXPECT_NEAR(t_reach, 8.4e-3, 0.1e-3);
  p.step(t_i + t_reach);
  EXPECT_NEAR(host_values(p.reaction.temperature)[0], m.ignition_temperature, 1e-9);
}

// Pairs far apart from each other, each testing one side of the rule.
TYPED_TEST(Reaction, IgnitionNeedsDistanceBelowDigAndTemperatureAtLeastTig) {
  const ReactionModel m = paper_model();
  const double d = m.ignition_distance, eps = 1e-9;
  const double gap = 5e-3;  // between the pairs
  struct PairCase {
    const char* name;
    std::array<double, 3> direction;
    double distance, igniter_temperature;
    bool ignites;
  };
  const double s3 = 1 / std::sqrt(3.0);
  const PairCase cases[] = {
      {"just inside d_ig", {1, 0, 0}, d - eps, m.ignition_temperature + 10, true},
      {"just inside d_ig (diagonal)", {s3, s3, s3}, d - eps, m.maximum_temperature, true},
      {"just outside d_ig", {0, 1, 0}, d + eps, m.maximum_temperature, false},
      {"just outside d_ig (diagonal)", {s3, -s3, s3}, d + eps, m.maximum_temperature, false},
      {"igniter exactly at T_ig", {0, 0, 1}, 0.5 * d, m.ignition_temperature, true},
      {"igniter just below T_ig", {0, 0, 1}, 0.5 * d, m.ignition_temperature - 1e-6, false},
      {"igniter burning but cool", {1, 0, 0}, 0.1 * d, 1000, false},
  };
  const int n_cases = sizeof(cases) / sizeof(cases[0]);
  std::vector<std::array<double, 3>> r;
  for (int c = 0; c < n_cases; ++c) {
    const double x0 = (c - n_cases / 2) * gap;
    r.push_back({x0, 0, 0});  // igniter
    r.push_back({x0 + cases[c].distance * cases[c].direction[0], cases[c].distance * cases[c].direction[1],
                 cases[c].distance * cases[c].direction[2]});
  }
  FixedPowder<TypeParam> p(r, m, {0.5 * n_cases * gap, 2e-3, 2e-3});
  for (int c = 0; c < n_cases; ++c) p.set(2 * c, 0.0, cases[c].igniter_temperature);  // burning, T set directly
  const double t = 0.5;
  spread_ignition(p.exec, p.reaction, p.neighbors, p.powder.position, m, t);
  const auto ti = p.ignition_times();
  for (int c = 0; c < n_cases; ++c) {
    EXPECT_EQ(ti[2 * c], 0.0) << cases[c].name;
    EXPECT_EQ(ti[2 * c + 1], cases[c].ignites ? t : -1.0) << cases[c].name;
  }
  // The rule reads T, not whether a grain burns; it is the model that keeps an unreacted
  // grain from igniting others: only burning grains leave T0. Every grain the rule left
  // unreacted is still at T0, and so is every grain it has just ignited, even after the
  // kinetics of its ignition time (alpha = 0 there), so none ignites others in this step.
  advance_kinetics(p.exec, p.reaction, m, t);
  const auto T = host_values(p.reaction.temperature);
  for (int c = 0; c < n_cases; ++c) EXPECT_EQ(T[2 * c + 1], m.initial_temperature) << cases[c].name;
}

// A line of grains 0.99 d_ig apart: each ignites its successor t_reach after its own
// ignition, rounded up to the step, and not a step earlier: grain m ignites at step m P,
// P = ceil(t_reach / dt).
TYPED_TEST(Reaction, LineIgnitesOneByOneWithThePeriodOfEquation2) {
  const ReactionModel m = paper_model();
  const double dt = 1e-5;
  const double steps_to_reach = time_to_ignite_others(m) / dt;
  const double frac = steps_to_reach - std::floor(steps_to_reach);
  ASSERT_TRUE(frac > 1e-3 && frac < 1 - 1e-3) << "t_reach too close to a whole step for an exact test";
  const long period = static_cast<long>(std::ceil(steps_to_reach));
  const int n = 10;
  std::vector<std::array<double, 3>> r;
  for (int i = 0; i < n; ++i) r.push_back({(i - n / 2) * 0.99 * m.ignition_distance, 0, 0});
  FixedPowder<TypeParam> p(r, m, {0.5 * n * m.ignition_distance, 1e-3, 1e-3});
  p.set(0, 0.0, m.initial_temperature);
  for (long k = 1; k <= n * period + 10; ++k) {
    p.step(k * dt);
    if (k % 97 != 0) continue;
    // Only burning grains are ever above T0 (the rule reads T: an unreacted grain at T >= T_ig
    // would ignite its neighbours).
    const auto T = host_values(p.reaction.temperature), now = p.ignition_times();
    for (int i = 0; i < n; ++i) {
      if (now[i] >= 0) continue;
      ASSERT_EQ(T[i], m.initial_temperature) << "grain " << i << " at step " << k;
    }
  }
  const auto ti = p.ignition_times();
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(ti[i], static_cast<double>(i * period) * dt) << "grain " << i;
    EXPECT_EQ(std::lround(ti[i] / dt), i * period) << "grain " << i << " ignited at step " << ti[i] / dt;
  }
}

// A dense random pack held still: the reaction front must give the same ignition time to
// every grain on every backend, and on the same backend twice.
template <class ExecSpace>
std::vector<double> burn_random_pack() {
  const ReactionModel m = paper_model();
  const int n = 800;
  const double h = 2.5e-3;  // box half-size: ~9 grains within d_ig of each
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> u(-h, h);
  std::vector<std::array<double, 3>> r(n);
  for (auto& x : r) x = {u(rng), u(rng), u(rng)};
  FixedPowder<ExecSpace> p(r, m, {h, h, h});
  p.set(0, 0.0, m.initial_temperature);
  const double dt = 1e-5;
  for (long k = 1; k <= 12000; ++k) p.step(k * dt);
  return p.ignition_times();
}

#ifdef KOKKOS_ENABLE_OPENMP
TEST(ReactionBackends, DenseRandomPackIgnitesIdenticallyOnSerialAndOpenMP) {
  ASSERT_GE(Kokkos::OpenMP().concurrency(), 2);
  const auto serial = burn_random_pack<Kokkos::Serial>();
  const auto openmp = burn_random_pack<Kokkos::OpenMP>();
  const auto openmp_again = burn_random_pack<Kokkos::OpenMP>();
  const long ignited = std::count_if(serial.begin(), serial.end(), [](double t) { return t >= 0; });
  EXPECT_GT(ignited, 400) << "the front crossed the pack";
  EXPECT_TRUE(serial == openmp);
  EXPECT_TRUE(openmp == openmp_again);
  for (size_t i = 0; i < serial.size(); ++i) {
    ASSERT_EQ(serial[i], openmp[i]) << "grain " << i;
  }
}
#endif

}  // namespace
}  // namespace millfire::test
