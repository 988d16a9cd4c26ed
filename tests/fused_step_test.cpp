// The step's production form (kernels/step.hpp) gives the bits of one kernel per stage
// (tests/plain_step.hpp): the simulation stepped with the fused kernels (one launch per kind of pass on a GPU; on the
// host the closing kick with Eq. (2) or the impacts, and inside steps(n) a step's closing kick with the next
// kick-drift) against the same simulation stepped with the plain ones (one kernel per stage
// and kind of body). The shaken spex8000 case with the ball, a burning grain, the ignition
// spreading, the impact bookkeeping and the Morton renumbering on, 3000 steps in calls of
// 50: every coordinate, velocity, ignition time and temperature, and every impact, equal
// to the bit; with friction also every spin and contact spring (the spins' kicks ride in
// the fused passes).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <vector>

#include "engine/simulation_on_impl.hpp"
#include "plain_step.hpp"
#include "shaken_case.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class StepForms : public ::testing::Test {};
TYPED_TEST_SUITE(StepForms, Backends);

struct Stepped {
  HostState state;
  std::vector<ImpactEvent> impacts;
  long builds = 0, renumberings = 0;
  std::set<std::string> step_kernels;  // the millfire::step:: and millfire::spin:: kernels launched
  EngineCheckpoint engine;             // with the spins and the contacts' springs
};

// The names of the kernels launched while it is alive (Kokkos' tool callbacks).
class KernelNames {
 public:
  KernelNames() {
    namespace tools = Kokkos::Tools::Experimental;
    seen().clear();
    tools::set_begin_parallel_for_callback(record);
    tools::set_begin_parallel_reduce_callback(record);
  }
  ~KernelNames() {
    namespace tools = Kokkos::Tools::Experimental;
    tools::set_begin_parallel_for_callback(nullptr);
    tools::set_begin_parallel_reduce_callback(nullptr);
  }
  static std::set<std::string>& seen() {
    static std::set<std::string> names;
    return names;
  }

 private:
  static void record(const char* name, std::uint32_t, std::uint64_t*) {
    if (std::strncmp(name, "millfire::step::", 16) == 0 || std::strncmp(name, "millfire::spin::", 16) == 0)
      seen().insert(name);
  }
};

template <class ExecSpace, class Form>
Stepped step_in_form(const RunConfig& c) {
  SimulationOn<ExecSpace, Form> sim(c);
  sim.ignite(17);
  Stepped out;
  KernelNames names;
  for (int call = 0; call < 60; ++call) {
    sim.steps(50);
    long lost = 0;
    for (const ImpactEvent& e : sim.drain_impacts(lost)) out.impacts.push_back(e);
    EXPECT_EQ(lost, 0);
  }
  out.state = sim.copy_state(StateParts::bodies_and_velocities);
  out.builds = sim.neighbor_list().builds();
  out.renumberings = sim.renumberings();
  out.step_kernels = KernelNames::seen();
  out.engine = sim.checkpoint();
  return out;
}

// Returns whether the bodies spun.
template <class ExecSpace>
bool expect_the_same_bits_in_both_forms(const RunConfig& c) {
  const Stepped fused = step_in_form<ExecSpace, FusedLaunches>(c);
  const Stepped plain = step_in_form<ExecSpace, PlainLaunches>(c);

  const HostState &f = fused.state, &p = plain.state;
  size_t burning = 0;
  for (double t : f.ignition_time) burning += t >= 0;
  std::printf("%s: %ld list builds, %ld renumberings, %zu impacts, %zu of %zu grains burning\n", ExecSpace::name(),
              fused.builds, fused.renumberings, fused.impacts.size(), burning, f.ignition_time.size());
  // Each form ran its own kernels, and the case exercises what the fused one fuses.
  auto launched = [](const Stepped& s, const std::string& name) { return s.step_kernels.count(name) > 0; };
  auto plain_kernel = [](const std::string& k) {
    return k.rfind("millfire::step::plain::", 0) == 0 || k.rfind("millfire::spin::", 0) == 0;
  };
  for (const std::string& k : plain.step_kernels) EXPECT_TRUE(plain_kernel(k)) << k;
  for (const std::string& k : fused.step_kernels) EXPECT_FALSE(plain_kernel(k)) << k;
  const bool spinning = !fused.engine.real("powder.spin").empty();
  EXPECT_EQ(launched(plain, "millfire::spin::half_kick"), spinning);
  EXPECT_TRUE(launched(plain, "millfire::step::plain::kinetics_powder"));
  EXPECT_TRUE(launched(plain, "millfire::step::plain::impacts_balls"));
  if (can_defer_powder_kick<ExecSpace>)  // with friction, the partners' contacts ride in the deferred kick
    EXPECT_TRUE(launched(fused, spinning ? "millfire::step::partners_close_kick_drift_powder"
                                         : "millfire::step::close_kick_drift_powder"));
  else
    EXPECT_TRUE(launched(fused, "millfire::step::kick_kinetics_impacts"));
  EXPECT_GT(fused.builds, 10);
  EXPECT_GT(fused.renumberings, 3);
  if (!spinning) {
    EXPECT_GT(fused.impacts.size(), 0u);  // with friction the ball meets no wall in these steps
  }
  EXPECT_GT(burning, 1u) << "the ignition spread";

  EXPECT_EQ(fused.builds, plain.builds);
  EXPECT_EQ(fused.renumberings, plain.renumberings);
  EXPECT_EQ(differing(f.powder_position, p.powder_position), 0u);
  EXPECT_EQ(differing(f.powder_velocity, p.powder_velocity), 0u);
  EXPECT_EQ(differing(f.ball_position, p.ball_position), 0u);
  EXPECT_EQ(differing(f.ball_velocity, p.ball_velocity), 0u);
  EXPECT_EQ(differing(f.ignition_time, p.ignition_time), 0u);
  EXPECT_EQ(differing(f.temperature, p.temperature), 0u);
  EXPECT_EQ(fused.impacts.size(), plain.impacts.size());
  for (size_t k = 0; k < std::min(fused.impacts.size(), plain.impacts.size()); ++k)
    EXPECT_EQ(std::memcmp(&fused.impacts[k], &plain.impacts[k], sizeof(ImpactEvent)), 0) << "impact " << k;
  const EngineCheckpoint &fe = fused.engine, &pe = plain.engine;
  EXPECT_EQ(fe.reals.size(), pe.reals.size());
  for (const auto& [field, values] : fe.reals) EXPECT_EQ(differing(values, pe.real(field)), 0u) << field;
  EXPECT_EQ(fe.integers, pe.integers);
  return spinning;
}

TYPED_TEST(StepForms, FusedAndPlainGiveTheSameBits) {
  EXPECT_FALSE(expect_the_same_bits_in_both_forms<TypeParam>(burning_shaken_case()));
}

// With friction and rolling resistance: the spins' kicks ride in the fused passes.
TYPED_TEST(StepForms, FusedAndPlainGiveTheSameBitsWithFriction) {
  RunConfig c = burning_shaken_case();
  for (PairParams& p : c.contact.pair) {
    p.friction = 0.4;
    p.rolling_friction = 0.01;
  }
  EXPECT_TRUE(expect_the_same_bits_in_both_forms<TypeParam>(c));
}

}  // namespace
}  // namespace millfire::test
