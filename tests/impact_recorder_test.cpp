// The ball impact recorder (kernels/ball_impacts.hpp) at the production time step (dt = 5 us,
// t_c = 50 us: ten steps a contact): a free ball sent at a base of the resting vial records
// its true approach speed, and the restitution its trajectory has, which the velocity-Verlet
// step keeps within a few per cent of the clamped oscillator's exact one; two balls sent at
// each other record their impact once, with their relative speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "engine/contact_calibration.hpp"
#include "engine/simulation.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

constexpr double speed = 4.9;  // m/s, the paper's mean impact speed
constexpr double dt = 5e-6;

// The clamped oscillator x'' = -max(0, w0^2 x + 2 beta w0 x') from x = 0, x' = v0 until x
// returns to 0, integrated with RK4 at t_c/1e5: -x'/v0 at release.
double exact_clamped_restitution(const PairLaw& law) {
  const double k = law.normal.linear.stiffness_per_mass, g = law.normal.linear.damping_per_mass;
  const double h = 1e-5 * M_PI / std::sqrt(k);
  auto acc = [&](double x, double v) { return x > 0 ? -std::max(0.0, k * x + g * v) : 0.0; };
  double x = 0, v = speed;
  for (long n = 0;; ++n) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (n > 10 && x <= 0) return -v / speed;
  }
}

RunConfig resting_vial() {
  return parse_config(
      apply_overrides(read_text_file(source_file("configs/small_test.toml")),
                      {"powder.count=1", "motion.stroke_amplitude_mm=0", "reaction.enabled=false",
                       "run.time_step_s=5e-6", "contact.ball_vial={ restitution = 0.4, contact_duration_us = 50 }"}),
      "resting vial");
}

// The ball on the axis, `gap` from the -x base, at `speed` towards it; the one grain at rest
// at the other end. Returns the recorded events.
std::vector<ImpactEvent> ball_sent_at_the_base(const RunConfig& c, double gap) {
  auto sim = make_simulation(c, "serial");
  HostState s = sim->copy_state(StateParts::bodies_and_velocities);
  const double half_length = 0.5 * c.vial.length, radius = 0.5 * c.balls[0].diameter;
  s.powder_position = {half_length - c.powder.diameter, 0, -0.5 * c.vial.diameter + c.powder.diameter};
  s.powder_velocity = {0, 0, 0};
  s.ball_position = {-half_length + radius + gap, 0, 0};
  s.ball_velocity = {-speed, 0, 0};
  sim->start_from(s, 0);
  sim->steps(100);  // 0.5 ms: the approach and the contact
  long lost = 0;
  return sim->drain_impacts(lost);
}

TEST(ImpactRecorder, RecordsTheTrueApproachSpeedAndTheTrajectorysRestitution) {
  const RunConfig c = resting_vial();
  const double exact = exact_clamped_restitution(contact_laws_from(c.contact)[PairType::ball_vial]);
  EXPECT_NEAR(exact, 0.4720, 5e-4) << "the clamped oscillator of e = 0.4 restitutes more than 0.4";
  // Sixteen contact phases: the touch falls anywhere inside a step.
  double sum = 0;
  const int phases = 16;
  for (int p = 0; p < phases; ++p) {
    const double gap = (3.0 + p / static_cast<double>(phases)) * speed * dt;
    const auto events = ball_sent_at_the_base(c, gap);
    ASSERT_EQ(events.size(), 1u) << "phase " << p;
    const ImpactEvent& e = events[0];
    EXPECT_EQ(e.wall, static_cast<int>(Wall::base_minus_x));
    EXPECT_NEAR(e.normal_speed_in, speed, 0.01 * speed) << "phase " << p << ": the approach speed of free flight";
    const double restitution = e.normal_speed_out / e.normal_speed_in;
    // One contact of ten steps: the touch's place inside a step moves e by up to 11 %.
    EXPECT_NEAR(restitution, exact, 0.12 * exact) << "phase " << p;
    EXPECT_NEAR(e.time_out - e.time_in, 50e-6, 15e-6) << "phase " << p << ": about t_c";
    sum += restitution;
  }
  // Over the phases the step's restitution is 2.3 % below the exact one (docs/model.md).
  EXPECT_NEAR(sum / phases / exact, 1.0, 0.035);
}

// The ball 3.3 production steps of flight from the -x base, sent at it at `speed` (and at
// `along` in y), stepped 0.5 ms at c's time step: its one impact, and the state after.
ImpactEvent one_impact_at_the_base(const RunConfig& c, double along, HostState& after) {
  auto sim = make_simulation(c, "serial");
  HostState s = sim->copy_state(StateParts::bodies_and_velocities);
  const double half_length = 0.5 * c.vial.length, radius = 0.5 * c.balls[0].diameter;
  s.powder_position = {half_length - c.powder.diameter, 0, -0.5 * c.vial.diameter + c.powder.diameter};
  s.powder_velocity = {0, 0, 0};
  s.ball_position = {-half_length + radius + 3.3 * speed * dt, 0, 0};
  s.ball_velocity = {-speed, along, 0};
  sim->start_from(s, 0);
  sim->steps(std::lround(0.5e-3 / c.run.time_step));
  long lost_events = 0;
  const auto events = sim->drain_impacts(lost_events);
  after = sim->copy_state(StateParts::bodies_and_velocities);
  EXPECT_EQ(events.size(), 1u);
  return events.empty() ? ImpactEvent{} : events[0];
}

// The energy an impact dissipated, as the recorder gives it from the ball's shares of the
// accounted dissipation (kernels/dissipation.hpp), against the kinetic energy the ball lost
// between its free-flight speeds on either side (the vial rests and takes none): first order
// in dt, as the accounting is: 1.0 % at t_c/100 (asserted 3 %) and half of it at t_c/200.
TEST(ImpactRecorder, AnImpactsDissipatedEnergyIsTheKineticEnergyTheBallLoses) {
  double error[2];
  for (int k = 0; k < 2; ++k) {
    RunConfig c = resting_vial();
    c.run.time_step = (k == 0 ? 0.5e-6 : 0.25e-6);
    HostState after;
    const ImpactEvent e = one_impact_at_the_base(c, 0, after);
    const double lost =
        0.5 * c.balls[0].mass * (e.normal_speed_in * e.normal_speed_in - e.normal_speed_out * e.normal_speed_out);
    error[k] = e.dissipated / lost - 1;
    std::printf("dt = t_c/%.0f: dissipated %.6e J, kinetic energy lost %.6e J (%+.2e)\n", 50e-6 / c.run.time_step,
                e.dissipated, lost, error[k]);
    EXPECT_NEAR(e.dissipated, lost, 3e-2 * lost);
    EXPECT_EQ(e.powder_dissipated, 0) << "no grain near";
    EXPECT_EQ(e.trapped_grains, 0) << "no grain near";
  }
  EXPECT_LT(std::fabs(error[1]), 0.6 * std::fabs(error[0]));
}

// A ball sent obliquely at the base with friction (mu = 0.3, no spin before): the impact's
// energy is the kinetic energy of translation and spin that the ball loses, and its
// tangential part what the tangential motion loses less the spin gained (the normal force
// acts through the centre: it does no work on either). First order in dt, as the accounting
// is: within 5 % at t_c/100, the error halving at t_c/200.
TEST(ImpactRecorder, AnObliqueImpactsTangentialPartIsWhatTheSlidingAndTheSpinTake) {
  double error[2];
  for (int k = 0; k < 2; ++k) {
    RunConfig c = parse_config(
        apply_overrides(read_text_file(source_file("configs/small_test.toml")),
                        {"powder.count=1", "motion.stroke_amplitude_mm=0", "reaction.enabled=false",
                         "contact.ball_vial={ restitution = 0.4, contact_duration_us = 50, friction = 0.3 }"}),
        "resting vial, friction");
    c.run.time_step = (k == 0 ? 0.5e-6 : 0.25e-6);
    const double radius = 0.5 * c.balls[0].diameter, m = c.balls[0].mass, tangential_speed = 2.0;
    HostState after;
    const ImpactEvent e = one_impact_at_the_base(c, tangential_speed, after);
    ASSERT_EQ(after.ball_spin.size(), 3u);
    const double vy = after.ball_velocity[1];
    double spin_sq = 0;
    for (int d = 0; d < 3; ++d) spin_sq += after.ball_spin[d] * after.ball_spin[d];
    const double inertia = 0.4 * m * radius * radius;
    const double normal_lost =
        0.5 * m * (e.normal_speed_in * e.normal_speed_in - e.normal_speed_out * e.normal_speed_out);
    const double tangential_lost = 0.5 * m * (tangential_speed * tangential_speed - vy * vy) - 0.5 * inertia * spin_sq;
    error[k] = e.tangential_dissipated / tangential_lost - 1;
    std::printf(
        "dt = t_c/%.0f: dissipated %.6e J (tangential %.6e J); lost: normal %.6e J, tangential and spin %.6e J "
        "(%+.2e)\n",
        50e-6 / c.run.time_step, e.dissipated, e.tangential_dissipated, normal_lost, tangential_lost, error[k]);
    EXPECT_LT(vy, tangential_speed) << "the friction slowed the sliding";
    EXPECT_GT(tangential_lost, 0.05 * normal_lost) << "a tangential loss worth the name";
    EXPECT_NEAR(e.tangential_dissipated, tangential_lost, 5e-2 * tangential_lost);
    EXPECT_NEAR(e.dissipated - e.tangential_dissipated, normal_lost, 3e-2 * normal_lost);
  }
  EXPECT_LT(std::fabs(error[1]), 0.6 * std::fabs(error[0]));
}

// Two balls on the axis of a vial too large to touch, sent at each other at `speed` each,
// the touch `gap` away; returns the recorded events.
RunConfig two_balls() {
  return parse_config(
      "[run]\ntime_step_s = 5e-6\n[vial]\nlength_mm = 400\ndiameter_mm = 200\n"
      "[motion]\nmodel = \"harmonic\"\nstroke_amplitude_mm = 0\n"
      "[[ball]]\nmass_g = 8\ndiameter_mm = 12.4\nposition_mm = [-20, 0, 0]\n"
      "[[ball]]\nmass_g = 8\ndiameter_mm = 12.4\nposition_mm = [20, 0, 0]\n"
      "[contact.ball_ball]\nrestitution = 0.4\ncontact_duration_us = 50\n"
      "[powder]\ncount = 0\n[reaction]\nenabled = false\n[render]\nenabled = false\n",
      "two balls");
}
// `resume_at` > 0: the run is checkpointed after that many steps and goes on in another
// simulation.
std::vector<ImpactEvent> two_balls_sent_at_each_other(const RunConfig& c, const std::string& backend, double gap,
                                                      int resume_at = 0) {
  auto sim = make_simulation(c, backend);
  HostState s = sim->copy_state(StateParts::bodies_and_velocities);
  const double radius = 0.5 * c.balls[0].diameter, half_gap = 0.5 * gap;
  s.ball_position = {-radius - half_gap, 0, 0, radius + half_gap, 0, 0};
  s.ball_velocity = {speed, 0, 0, -speed, 0, 0};
  sim->start_from(s, 0);
  if (resume_at > 0) {
    sim->steps(resume_at);
    const EngineCheckpoint saved = sim->checkpoint();
    sim = make_simulation(c, backend);
    sim->resume(saved);
  }
  sim->steps(100 - resume_at);
  long lost = 0;
  return sim->drain_impacts(lost);
}

// Grains resting on the -x base at (y, z) `spots`, the ball sent down the axis at them and the
// base; stepped one step at a time for 0.5 ms (a checkpoint and a resume after `resume_at`
// steps, if > 0). Returns the recorded events and sets `peak` to the most grains a host
// watching each step saw touching the ball while it touched the base, `at_touch` to those
// at the first such step.
std::vector<ImpactEvent> ball_sent_into_grains(const RunConfig& c, const std::string& backend,
                                               const std::vector<std::array<double, 2>>& spots, int& peak,
                                               int& at_touch, int resume_at = 0) {
  auto sim = make_simulation(c, backend);
  HostState s = sim->copy_state(StateParts::bodies_and_velocities);
  const double half_length = 0.5 * c.vial.length, radius = 0.5 * c.balls[0].diameter;
  const double a = 0.5 * c.powder.diameter;
  const int n = static_cast<int>(spots.size());
  s.powder_position.clear();
  for (const auto& yz : spots) s.powder_position.insert(s.powder_position.end(), {-half_length + a, yz[0], yz[1]});
  s.powder_velocity.assign(3 * spots.size(), 0.0);
  s.ball_position = {-half_length + radius + 3.3 * speed * dt, 0, 0};
  s.ball_velocity = {-speed, 0, 0};
  sim->start_from(s, 0);
  peak = 0, at_touch = -1;
  for (int k = 0; k < 100; ++k) {
    if (resume_at > 0 && k == resume_at) {
      const EngineCheckpoint saved = sim->checkpoint();
      sim = make_simulation(c, backend);
      sim->resume(saved);
    }
    sim->steps(1);
    const HostState now = sim->copy_state(StateParts::bodies);
    const double* b = now.ball_position.data();
    if (b[0] - radius >= -half_length) continue;  // the ball off the base
    int touching = 0;
    for (int i = 0; i < n; ++i) {
      const double* r = now.powder_position.data() + 3 * i;
      const double d2 = (r[0] - b[0]) * (r[0] - b[0]) + (r[1] - b[1]) * (r[1] - b[1]) + (r[2] - b[2]) * (r[2] - b[2]);
      if (d2 < (radius + a) * (radius + a)) ++touching;
    }
    peak = std::max(peak, touching);
    if (at_touch < 0) at_touch = touching;
  }
  long lost = 0;
  return sim->drain_impacts(lost);
}

// The grains an impact traps are the most that touch the ball at once while it touches the
// wall: as a host watching the steps counts them, on every backend, without and with
// friction. The ball's cap reaches a grain on the base before the ball touches the base out
// to 2 sqrt(R a) = 1.9 mm from the axis, a little further as it presses into the base, and
// none at 3 mm. A checkpoint late in the impact, when fewer grains touch than did, carries
// the most so far (the contact spans steps 3 to 11, six grains at most; after the resume
// after step 9 four or none).
TEST(ImpactRecorder, AnImpactCountsTheGrainsItTraps) {
  const double inner = 1.85e-3, outer = 1.95e-3 / std::sqrt(2.0), far = 3e-3;
  const std::vector<std::array<double, 2>> caught = {{inner, 0},  {-inner, 0},    {0, inner},
                                                     {0, -inner}, {outer, outer}, {-outer, -outer}};
  const std::vector<std::array<double, 2>> apart = {{far, 0}, {0, far}, {-far, 0}};
  for (const double friction : {0.0, 0.3}) {
    const std::string mu = std::to_string(friction);
    for (const auto* spots : {&caught, &apart}) {
      RunConfig c =
          parse_config(apply_overrides(read_text_file(source_file("configs/small_test.toml")),
                                       {"powder.count=" + std::to_string(spots->size()), "motion.stroke_amplitude_mm=0",
                                        "reaction.enabled=false", "contact.ball_particle.friction=" + mu,
                                        "contact.particle_vial.friction=" + mu}),
                       "resting vial, grains on the base");
      for (const std::string& backend : available_backends()) {
        int peak = 0, at_touch = 0, resumed_peak = 0, resumed_touch = 0;
        const auto events = ball_sent_into_grains(c, backend, *spots, peak, at_touch);
        const std::string where =
            backend + ", friction " + mu + (spots == &caught ? ", grains under the ball" : ", grains apart");
        ASSERT_EQ(events.size(), 1u) << where;
        std::printf("%s: %d grains trapped (the host saw %d, %d at the touch), the powder took %.4e J\n", where.c_str(),
                    events[0].trapped_grains, peak, at_touch, events[0].powder_dissipated);
        EXPECT_EQ(events[0].trapped_grains, peak) << where;
        if (spots == &caught) {
          EXPECT_GT(peak, at_touch) << where << ": more grains caught as the ball presses in";
        } else {
          EXPECT_EQ(peak, 0) << where;
        }
        const auto resumed = ball_sent_into_grains(c, backend, *spots, resumed_peak, resumed_touch, 9);
        ASSERT_EQ(resumed.size(), 1u) << where;
        EXPECT_EQ(resumed[0].trapped_grains, events[0].trapped_grains) << where << ", resumed";
        EXPECT_EQ(resumed[0].powder_dissipated, events[0].powder_dissipated) << where << ", resumed";
      }
    }
  }
}

// Between two balls the recorder logs one event for the pair, in the lower ball's name, with
// the relative approach speed and the restitution of the pair's law (the relative motion is
// the same clamped oscillator, with the reduced mass).
TEST(ImpactRecorder, RecordsAnImpactBetweenTwoBallsOnceWithTheirRelativeSpeed) {
  const RunConfig c = two_balls();
  const double exact = exact_clamped_restitution(contact_laws_from(c.contact)[PairType::ball_ball]);
  for (const std::string& backend : available_backends()) {
    for (int p = 0; p < 4; ++p) {
      const double gap = (3.0 + p / 4.0) * 2 * speed * dt;
      const auto events = two_balls_sent_at_each_other(c, backend, gap);
      ASSERT_EQ(events.size(), 1u) << backend << ", phase " << p;
      const ImpactEvent& e = events[0];
      EXPECT_TRUE(e.between_balls());
      EXPECT_EQ(e.ball, 0);
      EXPECT_EQ(e.other_ball, 1);
      EXPECT_NEAR(e.normal_speed_in, 2 * speed, 0.01 * 2 * speed) << backend << ", phase " << p;
      EXPECT_NEAR(e.normal_speed_out / e.normal_speed_in, exact, 0.12 * exact) << backend << ", phase " << p;
      EXPECT_NEAR(e.time_out - e.time_in, 50e-6, 15e-6) << backend << ", phase " << p;
    }
  }
}

// A checkpoint taken while the two balls touch carries the open contact: the resumed run
// records the same impact, to the bit.
TEST(ImpactRecorder, AnImpactBetweenBallsOpenAtACheckpointGoesOnAfterTheResume) {
  const RunConfig c = two_balls();
  const double gap = 3.5 * 2 * speed * dt;  // the touch in the 4th step, the release about ten later
  for (const std::string& backend : available_backends()) {
    const auto straight = two_balls_sent_at_each_other(c, backend, gap);
    const auto resumed = two_balls_sent_at_each_other(c, backend, gap, 8);
    ASSERT_EQ(straight.size(), 1u) << backend;
    ASSERT_EQ(resumed.size(), 1u) << backend;
    EXPECT_EQ(resumed[0].other_ball, 1) << backend;
    EXPECT_EQ(resumed[0].time_in, straight[0].time_in) << backend;
    EXPECT_EQ(resumed[0].time_out, straight[0].time_out) << backend;
    EXPECT_EQ(resumed[0].normal_speed_in, straight[0].normal_speed_in) << backend;
    EXPECT_EQ(resumed[0].normal_speed_out, straight[0].normal_speed_out) << backend;
  }
}

}  // namespace
}  // namespace millfire::test
