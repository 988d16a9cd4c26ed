// A run that leaves the physical stops (kernels/health.hpp, engine/divergence.hpp): a state
// with a NaN velocity, a grain outside the vial or a ball faster than any contact can throw
// it is refused when started from, and contacts far too stiff and damped for the time step (a
// config the validator refuses, given here to the engine directly) end the run within the
// check interval; RunDiverged's one line names the step and the pair type, and the run
// directory's summary says "complete": false while the streams stay .partial.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "engine/divergence.hpp"
#include "engine/simulation_on.hpp"
#include "model/config.hpp"
#include "run/run.hpp"
#include "small_gas.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class RunDivergence : public ::testing::Test {};
TYPED_TEST_SUITE(RunDivergence, Backends);

HostState gas_state(const RunConfig& c) {
  const SmallGasBodies bodies = small_gas_bodies(c);
  HostState s;
  for (const BodySpec& b : bodies.powder) {
    s.powder_position.insert(s.powder_position.end(), b.position.begin(), b.position.end());
    s.powder_velocity.insert(s.powder_velocity.end(), b.velocity.begin(), b.velocity.end());
  }
  for (const BodySpec& b : bodies.balls) {
    s.ball_position.insert(s.ball_position.end(), b.position.begin(), b.position.end());
    s.ball_velocity.insert(s.ball_velocity.end(), b.velocity.begin(), b.velocity.end());
  }
  return s;
}

RunConfig gas_config() {
  RunConfig c = small_gas_config();
  c.contact = small_gas_contacts(0.5, true);
  c.reaction.enabled = false;
  return c;
}

// The message of the RunDiverged that restoring `start` or the `steps` steps after it
// throw, or "" if none.
template <class ExecSpace>
std::string divergence_after(const RunConfig& c, const HostState& start, long steps) {
  SimulationOn<ExecSpace> sim(c);
  try {
    sim.start_from(start, 0);
    sim.steps(steps);
  } catch (const RunDiverged& e) {
    EXPECT_LE(e.step(), 100) << "caught within the check interval";
    return e.what();
  }
  return "";
}

TYPED_TEST(RunDivergence, ASoundGasRunsOn) {
  const RunConfig c = gas_config();
  EXPECT_EQ(divergence_after<TypeParam>(c, gas_state(c), 1000), "");
}

TYPED_TEST(RunDivergence, ANanVelocityStopsTheRun) {
  const RunConfig c = gas_config();
  HostState s = gas_state(c);
  s.powder_velocity[3 * 17 + 1] = NAN;
  const std::string message = divergence_after<TypeParam>(c, s, 1000);
  EXPECT_NE(message.find("run diverged at step"), std::string::npos) << message;
  EXPECT_NE(message.find("NaN or infinite"), std::string::npos) << message;
  EXPECT_NE(message.find("contact.particle_"), std::string::npos) << message;
}

TYPED_TEST(RunDivergence, AGrainOutsideTheVialStopsTheRun) {
  const RunConfig c = gas_config();
  HostState s = gas_state(c);
  s.powder_position[3 * 5 + 0] = 0.5 * c.vial.length + 2e-3;  // 2 mm beyond a base, radius 0.3 mm
  const std::string message = divergence_after<TypeParam>(c, s, 1000);
  EXPECT_NE(message.find("1 grain(s) left the vial by more than their radius"), std::string::npos) << message;
}

TYPED_TEST(RunDivergence, ABallFasterThanAnyContactStopsTheRun) {
  const RunConfig c = gas_config();
  HostState s = gas_state(c);
  s.ball_velocity[2] = 2 * speed_limit_of(*make_vial_motion(c.motion), c.vial);
  const std::string message = divergence_after<TypeParam>(c, s, 1000);
  EXPECT_NE(message.find("1 ball(s) moved faster"), std::string::npos) << message;
  EXPECT_NE(message.find("contact.ball_"), std::string::npos) << message;
}

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The reproducer: k = 5e3 N/m, g = 1 kg/s between grains of 0.7 mg, dt = 5 us
// (dt g/m* = 14). The validator refuses it; the engine, given it anyway, stops.
TEST(RunDivergenceDirectory, ExplosiveContactsEndTheRunWithCompleteFalse) {
  RunConfig c = load_config_file(source_file("configs/small_test.toml"));
  PairParams& grains = c.contact.pair[3];
  ASSERT_STREQ(pair_names[3], "particle_particle");
  grains.form = PairForm::stiffness_damping;
  grains.stiffness = 5e3;
  grains.damping = 1;
  c.render.enabled = false;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "millfire_run_divergence_test";
  std::filesystem::remove_all(dir);
  RunOptions options;
  options.out_dir = dir;
  options.until = 0.005;
  options.progress = false;
  options.backend = "serial";
  std::string message;
  try {
    run_case(c, options);
  } catch (const RunDiverged& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("run diverged"), std::string::npos) << message;
  EXPECT_NE(message.find("contact.particle_particle is nearest its limits"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
  const std::string json = read_file(dir / "summary.json");
  EXPECT_NE(json.find("\"complete\": false"), std::string::npos) << json;
  EXPECT_NE(json.find("\"stopped\": \"run diverged"), std::string::npos) << json;
  EXPECT_NE(read_file(dir / "summary.txt").find("RUN STOPPED"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "trajectory.csv"));
  EXPECT_TRUE(std::filesystem::exists(dir / "trajectory.csv.partial"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace millfire::test
