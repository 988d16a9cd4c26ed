// Serial and OpenMP run the same step (model.md section 5; style.md: "Serial equal to
// OpenMP"): every kernel gathers per particle in a fixed order, so the trajectories agree
// to the last bit, reaction included.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>

#include "config.hpp"
#include "simulation.hpp"

namespace millfire::test {
namespace {

double max_abs_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double m = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) m = std::max(m, std::fabs(a[i] - b[i]));
  return m;
}

HostState run_small_case(const std::string& backend) {
  const RunConfig config = load_config_file(MILLFIRE_SOURCE_DIR "/configs/small_test.toml");
  auto sim = make_simulation(config, backend);
  sim->settle();
  sim->steps(500);
  sim->ignite(0);  // the reaction too: ignition times must agree (T_ig is reached 8.4 ms on)
  sim->steps(2000);
  return sim->host_state(true);
}

// steps(n) leaves each step's closing kick of the powder to the next kick-drift on the host
// (kernels/fused_step.hpp); one step at a time does every kick apart. Same bits, reaction
// included.
TEST(BackendEquivalence, StepsInOneCallGiveTheBitsOfOneStepAtATime) {
  const RunConfig config = load_config_file(MILLFIRE_SOURCE_DIR "/configs/small_test.toml");
  auto batched = make_simulation(config, "serial");
  auto single = make_simulation(config, "serial");
  for (auto* sim : {batched.get(), single.get()}) {
    sim->settle();
    sim->steps(300);
    sim->ignite(0);
  }
  batched->steps(1500);
  for (int k = 0; k < 1500; ++k) single->step();
  const HostState b = batched->host_state(true), s = single->host_state(true);
  EXPECT_TRUE(b.powder_position == s.powder_position);
  EXPECT_TRUE(b.powder_velocity == s.powder_velocity);
  EXPECT_TRUE(b.ball_velocity == s.ball_velocity);
  EXPECT_TRUE(b.temperature == s.temperature);
}

#ifdef KOKKOS_ENABLE_OPENMP
TEST(BackendEquivalence, SerialAndOpenMPGiveTheSameTrajectory) {
  ASSERT_GE(Kokkos::OpenMP::concurrency(), 2) << "run with OMP_NUM_THREADS >= 2 to exercise threads";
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
    auto sim = make_simulation(load_config_file(MILLFIRE_SOURCE_DIR "/configs/small_test.toml"), "serial");
    return sim->host_state(true);
  }();
  EXPECT_GT(max_abs_difference(start.ball_position, s.ball_position), 1e-4);
}
#endif

}  // namespace
}  // namespace millfire::test
