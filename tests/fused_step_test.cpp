// The simulation's step (SimulationOn: the fused kick-drift with its displacement bound,
// the closing kick left to the next step's pass inside steps(n), the list kept or rebuilt
// on that bound) against the plain sequence of kernels it stands in for (KernelSystem:
// kick_drift, the list's own update, forces, kick; tests/test_support.hpp), on the small gas
// in the rotating spex8000 frame for 400 steps: as many list builds, and
// the same state but for the last bits that the compiler's fused multiply-adds round
// otherwise in the two inlined forms (with -march=native a velocity first differs by one
// ulp after 31 steps; after 400, 54 of 900 velocity components differ, by at most 1.1e-14
// m/s of 1.02 m/s, and 11 coordinates by 3.5e-18 m): below 1e-13 of the largest velocity and
// 1e-16 m.
// (The Morton renumbering is off here: it changes the summation order, so it is compared
// with tolerances in tests/pinned_reference_test.cpp instead.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "engine/contact_calibration.hpp"
#include "engine/simulation_impl.hpp"
#include "small_gas.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class FusedStep : public ::testing::Test {};
TYPED_TEST_SUITE(FusedStep, Backends);

std::vector<double> flat(const std::vector<std::array<double, 3>>& rows) {
  std::vector<double> out;
  for (const auto& r : rows) out.insert(out.end(), r.begin(), r.end());
  return out;
}


size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return a.size() + b.size();
  size_t n = 0;
  for (size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return n;
}

TYPED_TEST(FusedStep, TheSimulationsStepFollowsThePlainKernelsToTheLastBits) {
  RunConfig c = small_gas_config();
  c.motion.model = "spex8000";
  c.motion.stroke_amplitude = 10e-3;
  c.contact = small_gas_contacts(0.5, true);
  c.reaction.enabled = false;
  c.neighbors.reorder_every_builds = 0;
  const SmallGasBodies bodies = small_gas_bodies(c);
  const long start = 2200;  // t = 11 ms
  const long steps = 400;

  SimulationOn<TypeParam> sim(c);
  HostState s;
  for (const auto* set : {&bodies.powder, &bodies.balls})
    for (const BodySpec& b : *set) {
      auto& pos = set == &bodies.powder ? s.powder_position : s.ball_position;
      auto& vel = set == &bodies.powder ? s.powder_velocity : s.ball_velocity;
      pos.insert(pos.end(), b.position.begin(), b.position.end());
      vel.insert(vel.end(), b.velocity.begin(), b.velocity.end());
    }
  sim.restore(s, start);
  sim.steps(steps);
  const HostState fused = sim.host_state(true);

  const double dt = c.run.time_step;
  KernelSystem<TypeParam> plain(bodies.powder, bodies.balls, {0.5 * c.vial.diameter, 0.5 * c.vial.length},
                                contact_laws_from(c.contact), dt, interaction_radius_of(c), c.neighbors.skin);
  const auto motion = make_vial_motion(c.motion);
  // The frames as the simulation forms them: the next one at (start + n) dt + dt, and it
  // becomes the current one of the step after.
  FrameTerms now = frame_terms(motion->at(start * dt));
  for (long n = 0; n < steps; ++n) {
    const FrameTerms next = frame_terms(motion->at((start + n) * dt + dt));
    plain.step(now, next);
    now = next;
  }

  // The simulation built its list once more: at construction, before the restart.
  EXPECT_GT(plain.neighbors.builds(), 3) << "the list was rebuilt along the way";
  EXPECT_EQ(sim.neighbor_list().builds(), plain.neighbors.builds() + 1);
  const auto r = flat(host_rows(plain.state.powder.position)), v = flat(host_rows(plain.state.powder.velocity));
  const auto rb = flat(host_rows(plain.state.balls.position)), vb = flat(host_rows(plain.state.balls.velocity));
  double v_scale = 0;
  for (double x : v) v_scale = std::max(v_scale, std::fabs(x));
  const double dr = std::max(max_difference(fused.powder_position, r), max_difference(fused.ball_position, rb));
  const double dv = std::max(max_difference(fused.powder_velocity, v), max_difference(fused.ball_velocity, vb));
  std::printf("fused vs plain step: %zu of %zu coordinates and %zu of %zu velocity components differ; max %.1e m, "
              "%.1e m/s of %.2f m/s\n",
              differing(fused.powder_position, r), r.size(), differing(fused.powder_velocity, v), v.size(), dr, dv,
              v_scale);
  EXPECT_LE(dr, 1e-16);
  EXPECT_LE(dv, 1e-13 * v_scale);
}

}  // namespace
}  // namespace millfire::test
