// Eq. (1) on two bodies (docs/model.md section 4): head-on collisions for every pair type, in
// the (e, t_c) form and the raw (k_n, g_n) form, and a sphere dropped on a wall under
// gravity. The measured restitution (separation / approach speed) and contact duration
// (time with overlap > 0, from linearly interpolated zero crossings) must match the ideal
// damped oscillator of the pair's reduced mass. dt = t_c / 1000, so that the Verlet error
// (and the dashpot's half-step lag, O(w0 dt)) is far below the 1 % tolerance.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"
#include "test_support.hpp"
#include "two_body_collision.hpp"

namespace millfire::test {
namespace {

// (e, t_c) of each pair type, all different, so that a pair type using another's law fails.
struct Target {
  double e, t_c;
};
constexpr Target targets[] = {{0.5, 50e-6}, {0.6, 40e-6}, {0.7, 30e-6}, {0.4, 60e-6}, {0.8, 45e-6}};

ContactParams restitution_params(bool clamp) {
  ContactParams p;
  for (int t = 0; t < 5; ++t) {
    p.pair[t].form = PairForm::restitution_duration;
    p.pair[t].restitution = targets[t].e;
    p.pair[t].contact_duration = targets[t].t_c;
  }
  p.clamp_attraction = clamp;
  return p;
}

template <class ExecSpace>
class ContactCollision : public ::testing::Test {};
TYPED_TEST_SUITE(ContactCollision, Backends);

TYPED_TEST(ContactCollision, RestitutionAndDurationMatchTheOscillatorForEveryPairType) {
  const ContactLaws laws = contact_laws_from(restitution_params(false));  // unclamped: the ideal oscillator
  for (const Collision& c : all_collisions(0.02e-3)) {
    const Target want = targets[static_cast<int>(c.type)];
    const Measured m = collide<TypeParam>(c, laws, want.t_c / 1000, FrameTerms{});
    ASSERT_TRUE(m.complete) << c.name;
    std::printf("%-20s e %.6f (want %.3f)  t_c %.6e s (want %.3e)\n", c.name.c_str(), m.restitution, want.e,
                m.contact_duration, want.t_c);
    EXPECT_NEAR(m.restitution, want.e, 1e-2 * want.e) << c.name;
    EXPECT_NEAR(m.contact_duration, want.t_c, 1e-2 * want.t_c) << c.name;
  }
}

TYPED_TEST(ContactCollision, RawStiffnessAndDampingGiveThePredictedRestitutionAndDuration) {
  ContactParams p;
  p.clamp_attraction = false;
  // k_n, g_n per pair type (N/m, kg/s): under-damped for the masses of all_collisions.
  const double k[5] = {3e7, 2e3, 2.5e3, 1e3, 2e7}, g[5] = {300, 1.5e-2, 1e-2, 5e-3, 50};
  for (int t = 0; t < 5; ++t) {
    p.pair[t].form = PairForm::stiffness_damping;
    p.pair[t].stiffness = k[t];
    p.pair[t].damping = g[t];
  }
  const ContactLaws laws = contact_laws_from(p);
  for (const Collision& c : all_collisions(0.02e-3)) {
    const int t = static_cast<int>(c.type);
    const double e = restitution_of(k[t], g[t], c.reduced_mass);
    const double t_c = contact_duration_of(k[t], g[t], c.reduced_mass);
    ASSERT_GT(e, 0.05) << c.name;  // the case is under-damped, as intended
    ASSERT_LT(e, 0.95) << c.name;
    const Measured m = collide<TypeParam>(c, laws, t_c / 1000, FrameTerms{});
    ASSERT_TRUE(m.complete) << c.name;
    EXPECT_NEAR(m.restitution, e, 1e-2 * e) << c.name;
    EXPECT_NEAR(m.contact_duration, t_c, 1e-2 * t_c) << c.name;
  }
}

// With the clamp (the default) the dashpot cannot pull. Unclamped, the overlap is
// x(t) = (v0 / wd) exp(-beta w0 t) sin(wd t), and the force m (w0^2 x + 2 beta w0 x') falls
// to zero at wd t* = pi - 2 asin(beta), while the surfaces still overlap and separate at
// -x'(t*) = v0 exp(-beta w0 t*). From there on the clamped force stays zero (x falls, x'
// stays): free flight over the overlap x(t*) left, which takes sin(2 asin beta) / wd. So
//   e' = exp(-beta (pi - 2 asin beta) / sqrt(1 - beta^2)) = e^(1 - 2 asin(beta) / pi),
//   t_c' = t_c (pi - 2 asin beta + sin(2 asin beta)) / pi,
// e' = 0.5503 and t_c' = 0.9957 t_c for e = 0.5.
struct ClampedOscillator {
  double restitution, contact_duration;
};
ClampedOscillator clamped_oscillator(double e, double t_c) {
  const double log_e = std::log(e);
  const double beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e), a = std::asin(beta);
  return {std::pow(e, 1 - 2 * a / M_PI), t_c * (M_PI - 2 * a + std::sin(2 * a)) / M_PI};
}

// The closed form against the clamped oscillator integrated by RK4 at 1e5 steps a contact
// (x'' = -max(0, w0^2 x + 2 beta w0 x'), in units of w0 = 1 and v0 = 1).
TEST(ContactCalibration, ClampedOscillatorClosedFormMatchesItsIntegration) {
  const ClampedOscillator c = clamped_oscillator(0.5, 50e-6);
  EXPECT_NEAR(c.restitution, 0.5503, 5e-5);
  EXPECT_NEAR(c.contact_duration / 50e-6, 0.9957, 5e-5);
  for (const Target& want : targets) {
    const double log_e = std::log(want.e), beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
    auto acc = [&](double x, double v) { return -std::max(0.0, x + 2 * beta * v); };
    const double h = M_PI * 1e-5;
    double x = 0, v = 1, t = 0;
    while (true) {
      const double k1x = v, k1v = acc(x, v);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
      const double x_new = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
      if (t > 0 && x_new <= 0) {  // free flight at v over the last part of the step
        t += x / -v;
        break;
      }
      x = x_new;
      v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
      t += h;
    }
    const ClampedOscillator exact = clamped_oscillator(want.e, want.t_c);
    EXPECT_NEAR(-v, exact.restitution, 1e-8) << want.e;
    // t_c = pi / wd with w0 = 1.
    EXPECT_NEAR(t / (M_PI / std::sqrt(1 - beta * beta)), exact.contact_duration / want.t_c, 1e-8) << want.e;
  }
}

// The integration against that closed form. The step's error is first order in w0 dt: the
// dashpot reads the half-step velocity, a lag of dt / 2 that raises beta by about
// beta w0 dt / 2 and so moves e' by a relative (pi / 2) beta^2 w0 dt, 2e-5 to 4e-4 here;
// the zero crossings are interpolated linearly, an error of order (w0 dt)^2. With
// dt = t_c / 1000 (w0 dt = 3.1e-3 to 3.3e-3), w0 dt / 2 bounds e' and t_c' with a factor of
// about four to spare, and is a sixth or less of the clamp's own effect, e' - e.
TYPED_TEST(ContactCollision, ClampedDashpotGivesTheClampedOscillatorsRestitutionAndDuration) {
  const ContactLaws laws = contact_laws_from(restitution_params(true));
  for (const Collision& c : all_collisions(0.02e-3)) {
    const Target want = targets[static_cast<int>(c.type)];
    const ClampedOscillator exact = clamped_oscillator(want.e, want.t_c);
    const double dt = want.t_c / 1000;
    const double log_e = std::log(want.e), beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
    const double w0_dt = M_PI / (want.t_c * std::sqrt(1 - beta * beta)) * dt;
    const double tolerance = 0.5 * w0_dt * exact.restitution;
    // The tolerance tells the clamped law from the unclamped one (e' - e = 0.008 for e = 0.8).
    ASSERT_GT(exact.restitution - want.e, 2 * tolerance) << c.name;
    const Measured m = collide<TypeParam>(c, laws, dt, FrameTerms{});
    ASSERT_TRUE(m.complete) << c.name;
    std::printf("%-20s clamped e %.6f (exact %.6f, input %.3f)  t_c %.6e s (exact %.6e)\n", c.name.c_str(),
                m.restitution, exact.restitution, want.e, m.contact_duration, exact.contact_duration);
    EXPECT_NEAR(m.restitution, exact.restitution, tolerance) << c.name;
    EXPECT_NEAR(m.contact_duration, exact.contact_duration, 0.5 * w0_dt * exact.contact_duration) << c.name;
  }
}

// A sphere dropped at 1 m/s on a wall of a vial at rest, gravity on: gravity's impulse
// over t_c (g t_c ~ 5e-4 m/s) and its static overlap (g / w0^2 ~ 2e-9 m) are negligible,
// so the rebound ratio is e.
TYPED_TEST(ContactCollision, SphereDroppedOnAWallReboundsWithRatioE) {
  const ContactLaws laws = contact_laws_from(restitution_params(false));
  const RigidKinematics lying = make_resting_motion(RigidKinematics{})->at(0);  // vial axis horizontal
  RigidKinematics standing;                                                     // vial axis up: +x = lab z
  standing.orientation << 0, 0, -1, 0, 1, 0, 1, 0, 0;
  ASSERT_NEAR(standing.orientation.determinant(), 1.0, 1e-15);

  {  // ball on the lower base of the standing vial (vial-frame gravity along -x)
    const FrameTerms f = frame_terms(standing);
    ASSERT_NEAR(f.gravity.x, -9.81, 1e-12);
    BodySpec ball{
        {-big_vial.half_length + ball_radius + 0.02e-3, 0, 0}, {-approach_speed, 0, 0}, ball_radius, ball_mass};
    Collision c{"ball_on_base", PairType::ball_vial, ball_mass, {}, {ball}, {}, {}, {}, 0};
    c.overlap = [](const HostBodies& h) { return ball_radius - (big_vial.half_length - std::fabs(h.ball_r[0][0])); };
    c.approach = [](const HostBodies& h) { return -h.ball_v[0][0]; };
    const Target want = targets[static_cast<int>(PairType::ball_vial)];
    const Measured m = collide<TypeParam>(c, laws, want.t_c / 1000, f);
    ASSERT_TRUE(m.complete);
    std::printf("%s: rebound ratio %.6f (e = %.3f)\n", c.name.c_str(), m.restitution, want.e);
    EXPECT_NEAR(m.restitution, want.e, 1e-2 * want.e);
  }
  {  // grain on the side wall of the lying vial (gravity along -z)
    const FrameTerms f = frame_terms(lying);
    ASSERT_NEAR(f.gravity.z, -9.81, 1e-12);
    BodySpec grain{
        {0, 0, -big_vial.radius + grain_radius + 0.02e-3}, {0, 0, -approach_speed}, grain_radius, grain_mass};
    Collision c{"grain_on_side", PairType::particle_vial, grain_mass, {grain}, {}, {}, {}, {}, 0};
    c.overlap = [](const HostBodies& h) {
      return grain_radius - (big_vial.radius - std::hypot(h.powder_r[0][1], h.powder_r[0][2]));
    };
    c.approach = [](const HostBodies& h) { return -h.powder_v[0][2]; };
    const Target want = targets[static_cast<int>(PairType::particle_vial)];
    const Measured m = collide<TypeParam>(c, laws, want.t_c / 1000, f);
    ASSERT_TRUE(m.complete);
    std::printf("%s: rebound ratio %.6f (e = %.3f)\n", c.name.c_str(), m.restitution, want.e);
    EXPECT_NEAR(m.restitution, want.e, 1e-2 * want.e);
  }
}

// The calibration of docs/model.md section 4 in numbers: the defaults (e = 0.5, t_c = 50 us)
// with the paper's masses give the stiffnesses and dampings the model quotes.
TEST(ContactCalibration, DefaultsGiveModelMdStiffnessesForThePapersMasses) {
  const ContactLaws laws = contact_laws_from(ContactParams{});
  struct Row {
    PairType type;
    double m_star, k_n, g_n;
  };
  const double ball_grain = reduced_mass(grain_mass, ball_mass);
  const Row rows[] = {{PairType::ball_vial, ball_mass, 3.31e7, 222},
                      {PairType::particle_vial, grain_mass, 2.90e3, 1.94e-2},
                      {PairType::ball_particle, ball_grain, 2.90e3, 1.94e-2},
                      {PairType::particle_particle, grain_mass / 2, 1.45e3, 9.70e-3}};
  for (const Row& r : rows) {
    EXPECT_NEAR(laws[r.type].k_n(r.m_star), r.k_n, 5e-3 * r.k_n) << pair_names[static_cast<int>(r.type)];
    EXPECT_NEAR(laws[r.type].g_n(r.m_star), r.g_n, 5e-3 * r.g_n) << pair_names[static_cast<int>(r.type)];
  }
}

// (e, t_c) -> (k_n, g_n) -> (e, t_c) is the identity for any reduced mass.
TEST(ContactCalibration, RestitutionAndDurationRoundTripThroughStiffnessAndDamping) {
  for (double e : {0.05, 0.3, 0.5, 0.9, 1.0})
    for (double t_c : {1e-6, 50e-6, 1e-3})
      for (double m : {1e-9, 7e-7, 8e-3, 10.0}) {
        PairParams p;
        p.restitution = e;
        p.contact_duration = t_c;
        const PairLaw law = pair_law_from(p);
        EXPECT_NEAR(restitution_of(law.k_n(m), law.g_n(m), m), e, 1e-12);
        EXPECT_NEAR(contact_duration_of(law.k_n(m), law.g_n(m), m), t_c, 1e-12 * t_c);
      }
}

}  // namespace
}  // namespace millfire::test
