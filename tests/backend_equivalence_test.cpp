// Serial and OpenMP run the same step (docs/model.md section 5): every kernel gathers per
// particle in a fixed order, so the trajectories agree to the last bit, reaction included.
// CUDA gathers in the same order but rounds otherwise (nvcc fuses multiply-adds, and its exp
// and pow differ from glibc's in the last bits):
// it must give the same bits run after run, and follow Serial within a stated tolerance.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/simulation.hpp"
#include "engine/simulation_on.hpp"
#include "engine/stirred_gas.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "model/default_config.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

HostState run_small_case(const std::string& backend) {
  const RunConfig config = load_config_file(source_file("configs/small_test.toml"));
  auto sim = make_simulation(config, backend);
  sim->set_host_threads(HostThreads::fixed);  // every step on every thread
  sim->settle();
  sim->steps(500);
  sim->ignite(0);  // the reaction too: ignition times must agree (T_ig is reached 8.4 ms on)
  sim->steps(2000);
  return sim->copy_state(StateParts::bodies_and_velocities);
}

// steps(n) leaves each step's closing kick of the powder to the next kick-drift on the host
// (kernels/fused_step.hpp); one step at a time does every kick apart. Same bits, reaction
// included.
TEST(BackendEquivalence, StepsInOneCallGiveTheBitsOfOneStepAtATime) {
  const RunConfig config = load_config_file(source_file("configs/small_test.toml"));
  auto batched = make_simulation(config, "serial");
  auto single = make_simulation(config, "serial");
  for (auto* sim : {batched.get(), single.get()}) {
    sim->settle();
    sim->steps(300);
    sim->ignite(0);
  }
  batched->steps(1500);
  for (int k = 0; k < 1500; ++k) single->step();
  const HostState b = batched->copy_state(StateParts::bodies_and_velocities),
                  s = single->copy_state(StateParts::bodies_and_velocities);
  EXPECT_TRUE(b.powder_position == s.powder_position);
  EXPECT_TRUE(b.powder_velocity == s.powder_velocity);
  EXPECT_TRUE(b.ball_velocity == s.ball_velocity);
  EXPECT_TRUE(b.temperature == s.temperature);
}

#ifdef KOKKOS_ENABLE_OPENMP
TEST(BackendEquivalence, SerialAndOpenMPGiveTheSameTrajectory) {
  ASSERT_GE(Kokkos::OpenMP().concurrency(), 2) << "run with OMP_NUM_THREADS >= 2 to exercise threads";
  const HostState s = run_small_case("serial");
  const HostState o = run_small_case("openmp");
  EXPECT_EQ(s.time, o.time);
  EXPECT_LE(max_abs_difference(s.powder_position, o.powder_position), 1e-12);
  EXPECT_LE(max_abs_difference(s.ball_position, o.ball_position), 1e-12);
  EXPECT_LE(max_abs_difference(s.powder_velocity, o.powder_velocity), 1e-12);
  EXPECT_LE(max_abs_difference(s.ball_velocity, o.ball_velocity), 1e-12);
  EXPECT_EQ(s.ignition_time, o.ignition_time);
  EXPECT_GT(std::count_if(s.ignition_time.begin(), s.ignition_time.end(), [](double t) { return t >= 0; }), 1)
      << "the reaction spread";
  // The claim of the code is bitwise equality (fixed summation order).
  EXPECT_TRUE(s.powder_position == o.powder_position) << "not bitwise identical";
  EXPECT_TRUE(s.ball_position == o.ball_position) << "not bitwise identical";
  // Not a trivial case: the vial moved and the ball with it.
  const HostState start = [] {
    auto sim = make_simulation(load_config_file(source_file("configs/small_test.toml")), "serial");
    return sim->copy_state(StateParts::bodies_and_velocities);
  }();
  EXPECT_GT(max_abs_difference(start.ball_position, s.ball_position), 1e-4);
}
#endif

#ifdef KOKKOS_ENABLE_OPENMP
// The OpenMP backend's steps on one thread go through the Serial backend
// (engine/thread_governor.hpp): a governor that changes team every step or two, settling
// and shaking, reaction and rebuilds included, gives the bits of Serial's run.
TEST(BackendEquivalence, OpenMPStepsThatChangeTeamEveryStepGiveTheBitsOfSerial) {
  ASSERT_GE(Kokkos::OpenMP().concurrency(), 2) << "run with OMP_NUM_THREADS >= 2 to exercise threads";
  const RunConfig config = load_config_file(source_file("configs/small_test.toml"));
  SimulationOn<Kokkos::OpenMP> sim(config);
  GovernorTiming every_step;
  every_step.window_s = 0;              // each step a window
  every_step.longest_wait_windows = 1;  // a probe after every window
  every_step.switch_margin = 1e300;     // that always wins
  sim.set_governor_timing(every_step);
  sim.settle();
  sim.steps(500);
  sim.ignite(0);
  sim.steps(2000);
  const HostState changing = sim.copy_state(StateParts::bodies_and_velocities);
  const long steps = sim.governor().steps(), alone = sim.governor().steps_on_one_thread();
  EXPECT_GT(alone, steps / 3) << "the steps ran on one thread too";
  EXPECT_LT(alone, 2 * steps / 3) << "and on the team";
  const HostState serial = run_small_case("serial");
  EXPECT_TRUE(changing.powder_position == serial.powder_position) << "not bitwise identical";
  EXPECT_TRUE(changing.powder_velocity == serial.powder_velocity);
  EXPECT_TRUE(changing.ball_position == serial.ball_position);
  EXPECT_TRUE(changing.ball_velocity == serial.ball_velocity);
  EXPECT_EQ(changing.ignition_time, serial.ignition_time);
  EXPECT_EQ(changing.temperature, serial.temperature);
}
#endif

// Moves every coordinate of the bodies by `ulps` units in the last place: a stand-in for
// another backend's rounding.
void nudge(HostState& s, int ulps) {
  for (auto* values : {&s.powder_position, &s.ball_position})
    for (double& x : *values)
      for (int k = 0; k < ulps; ++k) x = std::nextafter(x, x < 0 ? -1.0 : 1.0);
}

struct Outcome {
  HostState state;
  std::vector<ImpactEvent> impacts;  // the ball's wall contacts closed, in order
  long ignited = 0;
};
Outcome outcome_of(Simulation& sim, std::vector<ImpactEvent> impacts) {
  Outcome r;
  r.state = sim.copy_state(StateParts::bodies_and_velocities);
  r.impacts = std::move(impacts);
  r.ignited =
      std::count_if(r.state.ignition_time.begin(), r.state.ignition_time.end(), [](double t) { return t >= 0; });
  return r;
}
void steps_draining_impacts(Simulation& sim, long steps, std::vector<ImpactEvent>& impacts) {
  for (long done = 0; done < steps; done += 200) {
    sim.steps(std::min(200L, steps - done));
    long lost = 0;
    for (const auto& e : sim.drain_impacts(lost)) impacts.push_back(e);
    EXPECT_EQ(lost, 0);
  }
}

// The stirred gas of the step benchmark on the paper's case (5000 grains at 1 m/s RMS,
// burning from grain 0), 200 steps: contacts and rebuilds, but in 1 ms neither a second
// ignition nor a ball impact.
Outcome stirred_gas_after_200_steps(const std::string& backend, int ulps = 0) {
  const RunConfig c = parse_config(
      apply_overrides(embedded_paper_case, {"reaction.ignition_start_time_s=0", "render.enabled=false"}), "gas");
  auto sim = make_simulation(c, backend);
  HostState s = sim->copy_state(StateParts::bodies_and_velocities);
  nudge(s, ulps);
  sim->start_from(s, 0);
  start_stirred(*sim, stirred_velocities(c, 1.0));
  std::vector<ImpactEvent> impacts;
  steps_draining_impacts(*sim, 200, impacts);
  return outcome_of(*sim, impacts);
}

// The small shaken case (configs/small_test.toml) from a bed settled once on Serial: the
// vial starts to move, grain 0 is ignited 500 steps on, and 1200 steps later the ball has
// hit the walls and the reaction has spread (its time unit cut to 0.1 ms so that it spreads
// within the window). Not longer: in this bed the last bits grow 30-500x every 200 steps.
Outcome shaken_small_case(const std::string& backend, int ulps = 0) {
  const RunConfig config = parse_config(
      apply_overrides(read_text_file(source_file("configs/small_test.toml")), {"reaction.time_unit_s=1e-4"}), "small");
  static const HostState settled = [&] {
    auto serial = make_simulation(config, "serial");
    serial->settle();
    return serial->copy_state(StateParts::bodies_and_velocities);
  }();
  auto sim = make_simulation(config, backend);
  HostState s = settled;
  nudge(s, ulps);
  sim->start_from(s, 0);
  std::vector<ImpactEvent> impacts;
  steps_draining_impacts(*sim, 500, impacts);
  sim->ignite(0);
  steps_draining_impacts(*sim, 1200, impacts);
  return outcome_of(*sim, impacts);
}

void expect_same_events(const Outcome& a, const Outcome& b) {
  EXPECT_EQ(a.ignited, b.ignited);
  ASSERT_EQ(a.impacts.size(), b.impacts.size());
  for (size_t k = 0; k < a.impacts.size(); ++k) {
    EXPECT_EQ(a.impacts[k].wall, b.impacts[k].wall) << "impact " << k;
    EXPECT_EQ(a.impacts[k].time_in, b.impacts[k].time_in) << "impact " << k;
    // 1e-9 m/s and 1e-5 of the speed: rounding alone moves a slow contact's speed (a ball
    // meeting a wall at 0.6 mm/s) by 1.4e-9 m/s in the -O1 build's trajectory.
    const double speed = a.impacts[k].normal_speed_in;
    EXPECT_NEAR(speed, b.impacts[k].normal_speed_in, 1e-9 + 1e-5 * std::abs(speed)) << "impact " << k;
  }
}

// What rounding alone does on the CPU, the yardstick of the CUDA tolerances below: every
// coordinate moved by one unit in the last place.
TEST(BackendEquivalence, OneUlpOnTheCpuStaysWithinTheCudaTolerance) {
  const Outcome gas = stirred_gas_after_200_steps("serial"), gas_nudged = stirred_gas_after_200_steps("serial", 1);
  const double moved = max_abs_difference(gas.state.powder_position, gas_nudged.state.powder_position);
  RecordProperty("gas_moved_m", std::to_string(moved));
  std::printf("stirred gas, 200 steps: one ulp moved the grains by up to %.3g m\n", moved);
  EXPECT_GT(moved, 0.0) << "the nudge changed nothing: the comparison would not see rounding";
  EXPECT_LE(moved, 1e-13) << "rounding grows faster than the CUDA tolerance allows";
  const Outcome shaken = shaken_small_case("serial"), shaken_nudged = shaken_small_case("serial", 1);
  const double shaken_moved = max_abs_difference(shaken.state.powder_position, shaken_nudged.state.powder_position);
  RecordProperty("shaken_moved_m", std::to_string(shaken_moved));
  std::printf("small shaken case: one ulp moved the grains by up to %.3g m; %zu impacts, %ld grains burning\n",
              shaken_moved, shaken.impacts.size(), shaken.ignited);
  EXPECT_GT(shaken.impacts.size(), 0u) << "no impact: the events below would compare nothing";
  EXPECT_GT(shaken.ignited, 1) << "no spread: the events below would compare nothing";
  expect_same_events(shaken, shaken_nudged);
}

#ifdef KOKKOS_ENABLE_CUDA
// A race (two threads writing one place, a sum in the order the threads came) would show
// as different bits from one run to the next.
TEST(BackendEquivalence, CudaRunTwiceGivesTheSameBits) {
  for (auto run : {stirred_gas_after_200_steps, shaken_small_case}) {
    const Outcome a = run("cuda", 0), b = run("cuda", 0);
    EXPECT_TRUE(a.state.powder_position == b.state.powder_position);
    EXPECT_TRUE(a.state.powder_velocity == b.state.powder_velocity);
    EXPECT_TRUE(a.state.ball_position == b.state.ball_position);
    EXPECT_TRUE(a.state.temperature == b.state.temperature);
    EXPECT_EQ(a.state.ignition_time, b.state.ignition_time);
    expect_same_events(a, b);
  }
}

// CUDA against Serial: the stirred gas within 1e-11 m after 200 steps (one ulp on the CPU
// gives below 1e-16 m, a grain's radius is 1e-4 m), and the shaken small case with the same
// impacts and the same grains burning.
TEST(BackendEquivalence, CudaFollowsSerialWithinTolerance) {
  const Outcome s = stirred_gas_after_200_steps("serial"), g = stirred_gas_after_200_steps("cuda");
  const double moved = max_abs_difference(s.state.powder_position, g.state.powder_position);
  RecordProperty("gas_cuda_vs_serial_m", std::to_string(moved));
  std::printf("stirred gas, 200 steps: CUDA differs from Serial by up to %.3g m\n", moved);
  EXPECT_LE(moved, 1e-11);
  EXPECT_LE(max_abs_difference(s.state.ball_position, g.state.ball_position), 1e-11);
  EXPECT_LE(max_abs_difference(s.state.powder_velocity, g.state.powder_velocity), 1e-8);
  EXPECT_EQ(s.ignited, g.ignited);
  const Outcome shaken = shaken_small_case("serial"), shaken_cuda = shaken_small_case("cuda");
  std::printf("small shaken case: CUDA differs from Serial by up to %.3g m\n",
              max_abs_difference(shaken.state.powder_position, shaken_cuda.state.powder_position));
  expect_same_events(shaken, shaken_cuda);
}
#endif

}  // namespace
}  // namespace millfire::test
