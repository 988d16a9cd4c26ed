// The engine's checkpoint (engine/engine_checkpoint.hpp) on every backend: the shaken
// spex8000 case with the ball hitting the walls, a burning grain, the ignition spreading and
// the Morton renumbering on, stepped 1500 steps, checkpointed, and stepped 1500 more; a
// fresh simulation resumed from the checkpoint and stepped 1500 steps in calls of another
// length ends with the same bits in every coordinate, velocity, ignition time, temperature
// and impact, after the same list builds and renumberings; with friction on, also through
// every spin and tangential spring. A checkpoint that lacks one of the engine's fields, or
// has one the engine has not, is refused naming it; a start from a host state takes the
// spins it holds.
#include <cstring>
#include <vector>

#include "engine/simulation_on.hpp"
#include "shaken_case.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class EngineCheckpoint : public ::testing::Test {};
TYPED_TEST_SUITE(EngineCheckpoint, Backends);

template <class ExecSpace>
std::vector<ImpactEvent> step_and_drain(SimulationOn<ExecSpace>& sim, long steps, long per_call) {
  std::vector<ImpactEvent> impacts;
  for (long done = 0; done < steps; done += per_call) {
    sim.steps(std::min(per_call, steps - done));
    long lost = 0;
    for (const ImpactEvent& e : sim.drain_impacts(lost)) impacts.push_back(e);
    EXPECT_EQ(lost, 0);
  }
  return impacts;
}

template <class ExecSpace>
void expect_the_same_steps_after_resume(const RunConfig& c, bool hits_a_wall_after = true) {
  using TypeParam = ExecSpace;
  SimulationOn<TypeParam> first(c);
  first.ignite(17);
  const auto before = step_and_drain(first, 1500, 50);
  const millfire::EngineCheckpoint saved = first.checkpoint();
  const long builds_at_checkpoint = first.neighbor_list().builds();
  const auto after = step_and_drain(first, 1500, 50);

  SimulationOn<TypeParam> resumed(c);  // placed and settled differently: resume() replaces it all
  resumed.resume(saved);
  EXPECT_EQ(resumed.step_index(), 1500);
  const auto resumed_impacts = step_and_drain(resumed, 1500, 75);

  const HostState a = first.copy_state(StateParts::bodies_and_velocities);
  const HostState b = resumed.copy_state(StateParts::bodies_and_velocities);
  size_t burning = 0;
  for (double t : a.ignition_time) burning += t >= 0;
  std::printf(
      "%s: %d list builds (%ld after the checkpoint), %ld renumberings, %zu + %zu impacts, %zu grains burning\n",
      TypeParam::name(), first.neighbor_list().builds(), first.neighbor_list().builds() - builds_at_checkpoint,
      first.renumberings(), before.size(), after.size(), burning);
  EXPECT_GT(first.neighbor_list().builds() - builds_at_checkpoint, 10);
  if (hits_a_wall_after) {
    EXPECT_GT(after.size(), 0u) << "the case hits a wall after the checkpoint";
  }
  EXPECT_GT(burning, 1u);

  EXPECT_EQ(resumed.step_index(), first.step_index());
  EXPECT_EQ(resumed.neighbor_list().builds(), first.neighbor_list().builds());
  EXPECT_EQ(resumed.renumberings(), first.renumberings());
  EXPECT_EQ(differing(a.powder_position, b.powder_position), 0u);
  EXPECT_EQ(differing(a.powder_velocity, b.powder_velocity), 0u);
  EXPECT_EQ(differing(a.ball_position, b.ball_position), 0u);
  EXPECT_EQ(differing(a.ball_velocity, b.ball_velocity), 0u);
  EXPECT_EQ(differing(a.ignition_time, b.ignition_time), 0u);
  EXPECT_EQ(differing(a.temperature, b.temperature), 0u);
  ASSERT_EQ(after.size(), resumed_impacts.size());
  for (size_t k = 0; k < after.size(); ++k)
    EXPECT_EQ(std::memcmp(&after[k], &resumed_impacts[k], sizeof(ImpactEvent)), 0) << "impact " << k;
}

TYPED_TEST(EngineCheckpoint, AResumedSimulationTakesTheSameSteps) {
  expect_the_same_steps_after_resume<TypeParam>(burning_shaken_case());
}

// With friction and rolling resistance on every pair type: the spins and every contact's
// spring come back too (the positions part from the first run's within a few steps else).
TYPED_TEST(EngineCheckpoint, AResumedFrictionalSimulationTakesTheSameSteps) {
  RunConfig c = burning_shaken_case();
  for (PairParams& p : c.contact.pair) {
    p.friction = 0.4;
    p.rolling_friction = 0.01;
  }
  expect_the_same_steps_after_resume<TypeParam>(c, false);
}

// With the EPSD rolling springs: a second spring per contact comes back too.
TYPED_TEST(EngineCheckpoint, AResumedSimulationWithRollingSpringsTakesTheSameSteps) {
  RunConfig c = burning_shaken_case();
  for (PairParams& p : c.contact.pair) {
    p.friction = 0.4;
    p.rolling_friction = 0.05;
    p.rolling_model = RollingModel::epsd;
  }
  expect_the_same_steps_after_resume<TypeParam>(c, false);
}

TYPED_TEST(EngineCheckpoint, RefusesTheStateOfAnotherConfig) {
  const RunConfig c = burning_shaken_case();
  SimulationOn<TypeParam> sim(c);
  sim.steps(10);
  const millfire::EngineCheckpoint saved = sim.checkpoint();
  RunConfig other = c;
  other.powder.count = 300;
  SimulationOn<TypeParam> smaller(other);
  EXPECT_THROW(smaller.resume(saved), std::invalid_argument);
}

// The message of the invalid_argument that resuming `c` throws, or "".
template <class ExecSpace>
std::string refusal_of(const RunConfig& config, const millfire::EngineCheckpoint& c) {
  SimulationOn<ExecSpace> sim(config);
  try {
    sim.resume(c);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TYPED_TEST(EngineCheckpoint, RefusesACheckpointThatLacksAFieldOrHasAnUnknownOne) {
  const RunConfig c = burning_shaken_case();
  SimulationOn<TypeParam> sim(c);
  sim.steps(10);
  const millfire::EngineCheckpoint saved = sim.checkpoint();
  EXPECT_EQ(refusal_of<TypeParam>(c, saved), "");

  millfire::EngineCheckpoint lacking = saved;
  ASSERT_EQ(lacking.reals.erase("powder.velocity"), 1u);
  EXPECT_EQ(refusal_of<TypeParam>(c, lacking), "resume: the checkpoint has no powder.velocity");

  millfire::EngineCheckpoint unknown = saved;
  unknown.reals["powder.charge"] = std::vector<double>(c.powder.count, 1.0);
  EXPECT_EQ(refusal_of<TypeParam>(c, unknown),
            "resume: the checkpoint has a field powder.charge that this engine has not");

  millfire::EngineCheckpoint shorter = saved;
  shorter.integers.at("powder.original_id").pop_back();
  EXPECT_NE(refusal_of<TypeParam>(c, shorter).find("(powder.original_id: "), std::string::npos)
      << refusal_of<TypeParam>(c, shorter);

  millfire::EngineCheckpoint uncounted = saved;
  ASSERT_EQ(uncounted.counters.erase("renumberings"), 1u);
  EXPECT_EQ(refusal_of<TypeParam>(c, uncounted), "resume: the checkpoint has no renumberings");
}

// With friction, a start from a copied state takes its spins; without spins in the state
// the bodies start at rest.
TYPED_TEST(EngineCheckpoint, AStartFromAHostStateTakesItsSpins) {
  RunConfig c = burning_shaken_case();
  for (PairParams& p : c.contact.pair) p.friction = 0.4;
  SimulationOn<TypeParam> first(c);
  first.steps(300);
  const HostState copied = first.copy_state(StateParts::bodies_and_velocities);
  ASSERT_EQ(copied.powder_spin.size(), 3u * c.powder.count);
  size_t spinning = 0;
  for (double w : copied.powder_spin) spinning += w != 0;
  EXPECT_GT(spinning, 0u);

  SimulationOn<TypeParam> started(c);
  started.start_from(copied, 300);
  const HostState again = started.copy_state(StateParts::bodies_and_velocities);
  EXPECT_EQ(differing(copied.powder_spin, again.powder_spin), 0u);
  EXPECT_EQ(differing(copied.ball_spin, again.ball_spin), 0u);
  EXPECT_EQ(differing(copied.powder_position, again.powder_position), 0u);
  EXPECT_EQ(differing(copied.powder_velocity, again.powder_velocity), 0u);

  HostState still = copied;
  still.powder_spin.clear();
  still.ball_spin.clear();
  started.start_from(still, 300);
  for (double w : started.copy_state(StateParts::bodies_and_velocities).powder_spin) EXPECT_EQ(w, 0.0);

  HostState wrong = copied;
  wrong.powder_spin.pop_back();
  EXPECT_THROW(started.start_from(wrong, 300), std::invalid_argument);

  SimulationOn<TypeParam> frictionless(burning_shaken_case());  // no spins to take
  EXPECT_THROW(frictionless.start_from(copied, 300), std::invalid_argument);
}

}  // namespace
}  // namespace millfire::test
