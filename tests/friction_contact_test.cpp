// Friction, rotation and rolling resistance (kernels/tangential_law.hpp, kernels/spin.hpp)
// on every backend, against the rigid-body impulse theory and its elastic refinement:
//  - an oblique impact on a wall in gross slip (psi = v_t / v_n well above 7/2 mu (1 + e))
//    loses mu (1 + e) v_n of its tangential speed and spins up to a w = 5/2 mu (1 + e) v_n,
//    whatever the normal and tangential laws (linear and Hertz-Mindlin);
//  - in stick (psi below 7/2 mu, e = 1, k_t = 2/7 k_n: the tangential spring's period is
//    the normal one) the contact point's tangential velocity is returned reversed, so the
//    sphere leaves with 3/7 v_t and a w = 10/7 v_t (Maw, Barber and Fawcett's regimes),
//    its kinetic energy kept;
//  - a sphere thrown sliding along a floor rolls at 5/7 of its speed after the transition,
//    and with a rolling friction mu_r then slows at 5/7 mu_r g (constant torque, or the
//    EPSD spring fully mobilised);
//  - below that limit the EPSD rolling spring rocks a resting sphere at the period of its
//    normal modes (with the stick tangential spring), its dashpot damping the rocking at
//    its ratio;
//  - two free spheres meeting obliquely keep their momentum and angular momentum.
// And the springs follow their contacts through a list build and a renumbering.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "engine/contact_calibration.hpp"
#include "model/contact_durations.hpp"
#include "test_contact_laws.hpp"
#include "test_support.hpp"
#include "two_body_collision.hpp"

namespace millfire::test {
namespace {

constexpr double contact_time = 50e-6;  // t_c of the linear laws, s

// Every pair type linear with restitution e, friction mu, k_t = 2/7 k_n, g_t = g_n / 2.
ContactParams linear_friction_params(double restitution, double mu) {
  ContactParams p;
  for (PairParams& q : p.pair) {
    q.restitution = restitution;
    q.contact_duration = contact_time;
    q.friction = mu;
  }
  return p;
}
// The same with the constant rolling resistance mu_r.
ContactLaws linear_friction_laws(double restitution, double mu, double rolling = 0) {
  ContactParams p = linear_friction_params(restitution, mu);
  for (PairParams& q : p.pair) q.rolling_friction = rolling;
  return contact_laws_from(p);
}

struct Rebound {
  std::array<double, 3> velocity, spin;
};

// A grain thrown at the +x base with normal speed v_n and tangential speed v_t along y,
// without spin, stepped until it has left the wall.
template <class ExecSpace>
Rebound wall_impact(const ContactLaws& laws, double dt, double v_n, double v_t) {
  BodySpec grain{{}, {v_n, v_t, 0}, grain_radius, grain_mass};
  grain.position[0] = big_vial.half_length - grain_radius - 0.005e-3;
  KernelSystem<ExecSpace> sys({grain}, {}, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  bool touched = false;
  for (long k = 0; k < 200000; ++k) {
    sys.step(FrameTerms{});
    const double x = host_rows(sys.state.powder.position)[0][0];
    const bool touching = x + grain_radius > big_vial.half_length;
    if (touching) touched = true;
    if (touched && !touching) break;
  }
  EXPECT_TRUE(touched);
  return {host_rows(sys.state.powder.velocity)[0], host_rows(sys.state.powder.spin)[0]};
}

template <class ExecSpace>
class FrictionContact : public ::testing::Test {};
TYPED_TEST_SUITE(FrictionContact, Backends);

TYPED_TEST(FrictionContact, GrossSlipImpactLosesMuOnePlusETimesTheNormalSpeed) {
  const double mu = 0.3, v_n = 1.0, v_t = 5.0;  // psi = 5 > 7/2 mu (1 + e)
  for (const double e : {1.0, 0.5}) {
    for (const bool hertz : {false, true}) {
      const ContactLaws laws = hertz ? hertz_mindlin_laws(e, mu) : linear_friction_laws(e, mu);
      const double t_c = hertz ? hertz_impact(1e8, grain_radius, grain_mass, v_n).duration : contact_time;
      const Rebound r = wall_impact<TypeParam>(laws, t_c / 400, v_n, v_t);
      // The normal impulse m (1 + e') v_n from the measured rebound e' (the clamped dashpot
      // returns a little more than e: docs/model.md section 4), mu of it tangential.
      const double e_out = -r.velocity[0] / v_n;
      const double want_v = v_t - mu * (1 + e_out) * v_n, want_spin = 2.5 * mu * (1 + e_out) * v_n;
      std::printf("%s e = %.1f: v_t %.6f (theory %.6f), a w %.6f (theory %.6f), v_n out %.6f\n",
                  hertz ? "Hertz-Mindlin" : "linear", e, r.velocity[1], want_v, -grain_radius * r.spin[2], want_spin,
                  -r.velocity[0]);
      EXPECT_NEAR(r.velocity[1], want_v, 1e-4 * v_t);
      EXPECT_NEAR(-grain_radius * r.spin[2], want_spin, 1e-4 * want_spin);  // spins against the slip
      EXPECT_NEAR(e_out, e, e == 1 ? 1e-3 : 0.06);
      EXPECT_NEAR(r.spin[0], 0, 1e-9);
      EXPECT_NEAR(r.spin[1], 0, 1e-9);
    }
  }
}

TYPED_TEST(FrictionContact, StickingImpactReversesTheContactPointsTangentialVelocity) {
  const double mu = 0.3, v_n = 1.0, v_t = 0.5;  // psi = 0.5 < 7/2 mu: F_t / F_n = 2/7 psi < mu
  ContactParams p = linear_friction_params(1, mu);
  for (PairParams& q : p.pair) q.tangential_damping_ratio = 0;
  const Rebound r = wall_impact<TypeParam>(contact_laws_from(p), contact_time / 400, v_n, v_t);
  const double a_w = -grain_radius * r.spin[2];
  std::printf("stick: v_t %.6f (theory %.6f), a w %.6f (theory %.6f)\n", r.velocity[1], 3.0 / 7 * v_t, a_w,
              10.0 / 7 * v_t);
  EXPECT_NEAR(r.velocity[1], 3.0 / 7 * v_t, 2e-4 * v_t);
  EXPECT_NEAR(a_w, 10.0 / 7 * v_t, 2e-4 * v_t);
  EXPECT_NEAR(-r.velocity[0], v_n, 1e-3 * v_n);
  // Without damping and without slip the impact keeps the energy: 3/7 of v_t and a w = 10/7
  // v_t carry (9/49 + 2/5 100/49) = 1 of the tangential energy, as translation and spin.
  const double before = 0.5 * grain_mass * (v_n * v_n + v_t * v_t);
  const double inertia = 0.4 * grain_mass * grain_radius * grain_radius;
  double after = 0;
  for (int c = 0; c < 3; ++c)
    after += 0.5 * grain_mass * r.velocity[c] * r.velocity[c] + 0.5 * inertia * r.spin[c] * r.spin[c];
  std::printf("stick: kinetic energy after / before %.9f\n", after / before);
  EXPECT_NEAR(after / before, 1.0, 1e-4);
}

// A grain resting on the +x base under gravity g (along +x), thrown along y at v0.
template <class ExecSpace>
std::vector<std::array<double, 3>> slide_on_floor(const ContactLaws& laws, double v0, double seconds,
                                                  double sample_every, std::vector<std::array<double, 3>>* spins) {
  const double g = 9.81, dt = contact_time / 10;
  const double k_n = laws[PairType::particle_vial].k_n(grain_mass);
  BodySpec grain{{}, {0, v0, 0}, grain_radius, grain_mass};
  grain.position[0] = big_vial.half_length - grain_radius + grain_mass * g / k_n;  // at rest in the normal
  KernelSystem<ExecSpace> sys({grain}, {}, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  FrameTerms frame;
  frame.gravity = {g, 0, 0};
  std::vector<std::array<double, 3>> velocities;
  const long steps = std::lround(seconds / dt), every = std::lround(sample_every / dt);
  for (long k = 1; k <= steps; ++k) {
    sys.step(frame);
    if (k % every == 0) {
      velocities.push_back(host_rows(sys.state.powder.velocity)[0]);
      if (spins) spins->push_back(host_rows(sys.state.powder.spin)[0]);
    }
  }
  return velocities;
}

TYPED_TEST(FrictionContact, ASlidingSphereRollsAtFiveSeventhsOfItsSpeed) {
  const double mu = 0.3, v0 = 0.1, g = 9.81;
  const double sliding_time = 2 * v0 / (7 * mu * g);  // 9.7 ms
  std::vector<std::array<double, 3>> spins;
  const auto v =
      slide_on_floor<TypeParam>(linear_friction_laws(0.5, mu), v0, 3 * sliding_time, sliding_time / 4, &spins);
  const double v_end = v.back()[1], a_w = -grain_radius * spins.back()[2];
  std::printf("rolling: v %.6f m/s (5/7 v0 = %.6f), a w %.6f m/s\n", v_end, 5.0 / 7 * v0, a_w);
  EXPECT_NEAR(v_end, 5.0 / 7 * v0, 1e-4 * v0);
  EXPECT_NEAR(a_w, v_end, 1e-4 * v0);  // rolls without slipping
  // Halfway through the sliding phase the speed is v0 - mu g t (kinetic friction).
  EXPECT_NEAR(v[1][1], v0 - mu * g * 2 * sliding_time / 4, 5e-3 * v0);
}

TYPED_TEST(FrictionContact, RollingFrictionSlowsARollingSphereAtFiveSeventhsMuRG) {
  const double mu = 0.3, mu_r = 0.02, v0 = 0.1, g = 9.81;
  const double sliding_time = 2 * v0 / (7 * mu * g);
  const double sample = 2e-3;
  // The constant torque, and the EPSD spring fully mobilised while the sphere rolls on.
  ContactLaws epsd = linear_friction_laws(0.5, mu, mu_r);
  for (PairLaw& p : epsd.law)
    if (p.rolling.kind != RollingLawKind::none) {
      p.rolling.kind = RollingLawKind::epsd;
      p.rolling.stiffness_factor = 2.25 * mu_r * mu_r;
    }
  for (const ContactLaws& laws : {linear_friction_laws(0.5, mu, mu_r), epsd}) {
    const auto v = slide_on_floor<TypeParam>(laws, v0, 0.08, sample, nullptr);
    // Well after the transition: the slope of v over 30 ms.
    const size_t from = static_cast<size_t>(std::ceil(3 * sliding_time / sample)), to = from + 15;
    ASSERT_LT(to, v.size());
    const double deceleration = (v[from][1] - v[to][1]) / ((to - from) * sample);
    const bool spring = laws[PairType::particle_vial].rolling.kind == RollingLawKind::epsd;
    std::printf("rolling friction (%s): deceleration %.5f m/s^2 (5/7 mu_r g = %.5f)\n", spring ? "epsd" : "constant",
                deceleration, 5.0 / 7 * mu_r * g);
    EXPECT_NEAR(deceleration, 5.0 / 7 * mu_r * g, 5e-3 * 5.0 / 7 * mu_r * g) << (spring ? "epsd" : "constant");
  }
  // Rolled to a stop and stays there: the torque never turns it back.
  const auto rest = slide_on_floor<TypeParam>(linear_friction_laws(0.5, mu, mu_r), 0.005, 0.06, 0.01, nullptr);
  EXPECT_GE(rest.back()[1], -1e-6);
  EXPECT_LT(rest.back()[1], 1e-4);
}

// Every pair type linear, friction mu without a tangential dashpot, and the EPSD rolling
// resistance mu_r with its dashpot eta_r.
ContactLaws epsd_laws(double mu, double mu_r, double eta_r) {
  ContactParams p = linear_friction_params(0.5, mu);
  for (PairParams& q : p.pair) {
    q.tangential_damping_ratio = 0;
    q.rolling_friction = mu_r;
    q.rolling_model = RollingModel::epsd;
    q.rolling_damping_ratio = eta_r;
  }
  return contact_laws_from(p);
}

// Hertz-Mindlin's EPSD twin of epsd_laws: E* such that the secant stiffness at the grain's
// resting overlap under g equals the linear law's k_n (the same time scales), G* = E* / 5
// (Poisson's ratio 0.3: (1 - nu) / (2 (2 - nu)) = 0.21).
ContactLaws epsd_hertz_laws(double mu, double mu_r, double eta_r, double g) {
  const double k_n = epsd_laws(mu, mu_r, eta_r)[PairType::particle_vial].k_n(grain_mass);
  const double rest = grain_mass * g / k_n, modulus = 0.75 * k_n / std::sqrt(grain_radius * rest);
  ContactParams p = linear_friction_params(0.5, mu);
  for (PairParams& q : p.pair) {
    q.form = PairForm::hertz;
    q.effective_modulus = modulus;
    q.effective_shear_modulus = 0.2 * modulus;
    q.rolling_friction = mu_r;
    q.rolling_model = RollingModel::epsd;
    q.rolling_damping_ratio = eta_r;
  }
  return contact_laws_from(p);
}

// A grain resting on the +x base under gravity with the given overlap, set rolling at v0
// (spin z = -v0 / a), its spin sampled every step for `steps` steps.
template <class ExecSpace>
std::vector<double> rocking_spin(const ContactLaws& laws, double overlap, double v0, long steps) {
  const double g = 9.81, dt = contact_time / 10;
  BodySpec grain{{}, {0, v0, 0}, grain_radius, grain_mass};
  grain.position[0] = big_vial.half_length - grain_radius + overlap;
  KernelSystem<ExecSpace> sys({grain}, {}, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  auto spin = Kokkos::create_mirror_view(sys.state.powder.spin);
  spin(0, 2) = -v0 / grain_radius;
  Kokkos::deep_copy(sys.state.powder.spin, spin);
  FrameTerms frame;
  frame.gravity = {g, 0, 0};
  std::vector<double> out;
  for (long k = 0; k < steps; ++k) {
    sys.step(frame);
    out.push_back(host_rows(sys.state.powder.spin)[0][2]);
  }
  return out;
}

// The steps at which a sampled signal crosses zero upwards (linearly interpolated).
std::vector<double> upward_zero_crossings(const std::vector<double>& x) {
  std::vector<double> at;
  for (size_t k = 1; k < x.size(); ++k)
    if (x[k - 1] < 0 && x[k] >= 0) at.push_back(k - 1 + x[k - 1] / (x[k - 1] - x[k]));
  return at;
}

// The rocking of a sphere resting on a plane held by a stick tangential spring k_t and the
// EPSD rolling spring k_r: centre y and rotation theta with m y'' = -k_t (y + a theta),
// I theta'' = -a k_t (y + a theta) - k_r theta; the slow mode's angular frequency.
double rocking_frequency(double m, double a, double k_t, double k_r) {
  const double inertia = 0.4 * m * a * a;
  const double b = m * (a * a * k_t + k_r) + inertia * k_t;
  return std::sqrt((b - std::sqrt(b * b - 4 * m * inertia * k_t * k_r)) / (2 * m * inertia));
}

// The rocking of a grain on the floor with EPSD (mu_r = 0.1, eta_r), set rolling at a speed
// whose rocking loads the spring to a fifth of its limit mu_r a m g, over `periods` periods
// of the undamped normal mode; linear laws, or Hertz-Mindlin (k_n the secant stiffness
// (4/3) E* sqrt(a d), k_t = 8 G* sqrt(a d) at the resting overlap d).
struct Rocking {
  double k_r = 0, period = 0, dt = contact_time / 10;
  std::vector<double> spin;
};
enum class NormalLaw { linear, hertz };
template <class ExecSpace>
Rocking rock(double eta_r, double periods, NormalLaw law = NormalLaw::linear) {
  const double mu_r = 0.1, g = 9.81, a = grain_radius;
  const bool hertz = law == NormalLaw::hertz;
  const ContactLaws laws = hertz ? epsd_hertz_laws(0.5, mu_r, eta_r, g) : epsd_laws(0.5, mu_r, eta_r);
  const PairLaw& p = laws[PairType::particle_vial];
  double k_n = p.k_n(grain_mass), k_t = 2.0 / 7 * k_n, overlap = grain_mass * g / k_n;
  if (hertz) {  // (4/3) E* sqrt(a) d^(3/2) = m g
    overlap = std::cbrt(std::pow(grain_mass * g / (p.normal.hertz.stiffness * std::sqrt(a)), 2));
    k_n = p.normal.hertz.stiffness * std::sqrt(a * overlap);
    k_t = p.tangential.mindlin.stiffness * std::sqrt(a * overlap);
  }
  Rocking r;
  r.k_r = 2.25 * mu_r * mu_r * k_n * a * a;
  const double omega = rocking_frequency(grain_mass, a, k_t, r.k_r);
  r.period = 2 * M_PI / omega;
  const double theta_max = 0.2 * mu_r * a * grain_mass * g / r.k_r, v0 = a * theta_max * omega;
  r.spin = rocking_spin<ExecSpace>(laws, overlap, v0, std::lround(periods * r.period / r.dt));
  return r;
}

TYPED_TEST(FrictionContact, EpsdRollingSpringRocksARestingSphereAtItsNormalModesPeriod) {
  const Rocking r = rock<TypeParam>(0, 6.5);
  const auto& spin = r.spin;
  const double dt = r.dt, period = r.period, k_r = r.k_r, a = grain_radius;
  const auto up = upward_zero_crossings(spin);
  ASSERT_GE(up.size(), 5u);
  const double measured = (up[4] - up[0]) / 4 * dt;
  std::printf("EPSD rocking: period %.4f us (normal modes: %.4f us; k_r / (7/2 I) alone: %.4f us)\n", measured * 1e6,
              period * 1e6, 2 * M_PI / std::sqrt(k_r / (3.5 * 0.4 * grain_mass * a * a)) * 1e6);
  EXPECT_NEAR(measured, period, 5e-3 * period);
  // Undamped and below the limit: the rocking keeps its amplitude.
  const double first = *std::max_element(spin.begin(), spin.begin() + spin.size() / 3);
  const double last = *std::max_element(spin.end() - spin.size() / 3, spin.end());
  EXPECT_NEAR(last, first, 0.02 * first);
}

// With Hertz-Mindlin the rolling spring takes the normal law's secant stiffness at the
// contact's overlap, and the tangential spring Mindlin's: the same normal modes, with those.
TYPED_TEST(FrictionContact, EpsdWithHertzMindlinRocksAtTheNormalModesPeriodOfItsSecantStiffness) {
  const Rocking r = rock<TypeParam>(0, 6.5, NormalLaw::hertz);
  const auto up = upward_zero_crossings(r.spin);
  ASSERT_GE(up.size(), 5u);
  const double measured = (up[4] - up[0]) / 4 * r.dt;
  std::printf("EPSD rocking with Hertz-Mindlin: period %.4f us (normal modes: %.4f us)\n", measured * 1e6,
              r.period * 1e6);
  EXPECT_NEAR(measured, r.period, 5e-3 * r.period);
  const double first = *std::max_element(r.spin.begin(), r.spin.begin() + r.spin.size() / 3);
  const double last = *std::max_element(r.spin.end() - r.spin.size() / 3, r.spin.end());
  EXPECT_NEAR(last, first, 0.02 * first);
}

TYPED_TEST(FrictionContact, EpsdRollingDashpotDampsTheRockingAtItsDampingRatio) {
  const double eta_r = 0.2;
  const Rocking r = rock<TypeParam>(eta_r, 3);
  const auto& spin = r.spin;
  const double dt = r.dt, period = r.period;
  // Successive maxima of the spin, one period apart: a ratio exp(-2 pi eta / sqrt(1 - eta^2))
  // for a mode of inertia 7/2 I and stiffness k_r (the tangential spring shifts both by a
  // few per cent).
  // (Each period's largest spin: the fast tangential mode ripples on the slow one.)
  const size_t per_period = static_cast<size_t>(std::lround(period / dt));
  std::vector<double> peaks;
  for (size_t from = 0; from + per_period <= spin.size(); from += per_period)
    peaks.push_back(*std::max_element(spin.begin() + from, spin.begin() + from + per_period));
  ASSERT_GE(peaks.size(), 2u);
  const double ratio = peaks[1] / peaks[0], expected = std::exp(-2 * M_PI * eta_r / std::sqrt(1 - eta_r * eta_r));
  std::printf("EPSD damping: successive maxima ratio %.4f (single mode: %.4f)\n", ratio, expected);
  EXPECT_NEAR(ratio, expected, 0.1 * expected);
}

// Angular momentum about the origin: r x m v + I (w) (the vial frame is at rest here).
struct Momenta {
  std::array<double, 3> linear{}, angular{};
};
template <class Bodies>
void add_momenta(const Bodies& b, Momenta& m) {
  const auto r = host_rows(b.position), v = host_rows(b.velocity), w = host_rows(b.spin);
  const auto mass = host_values(b.mass), a = host_values(b.radius);
  for (size_t i = 0; i < r.size(); ++i) {
    const std::array<double, 3> p{mass[i] * v[i][0], mass[i] * v[i][1], mass[i] * v[i][2]};
    const double inertia = 0.4 * mass[i] * a[i] * a[i];
    for (int d = 0; d < 3; ++d) m.linear[d] += p[d];
    m.angular[0] += r[i][1] * p[2] - r[i][2] * p[1] + inertia * w[i][0];
    m.angular[1] += r[i][2] * p[0] - r[i][0] * p[2] + inertia * w[i][1];
    m.angular[2] += r[i][0] * p[1] - r[i][1] * p[0] + inertia * w[i][2];
  }
}

TYPED_TEST(FrictionContact, ObliqueSphereImpactsKeepMomentumAndAngularMomentum) {
  const BodySpec ball{{}, {}, ball_radius, ball_mass}, small_ball{{}, {}, 5e-3, 4e-3};
  const BodySpec grain{{}, {}, grain_radius, grain_mass}, small_grain{{}, {}, 0.2e-3, 3.5e-7};
  struct Case {
    const char* name;
    BodySpec a, b;
    bool a_ball, b_ball;
  } cases[] = {{"particle_particle", grain, small_grain, false, false},
               {"ball_particle", grain, ball, false, true},
               {"ball_ball", ball, small_ball, true, true}};
  const ContactLaws laws = linear_friction_laws(0.5, 0.4, 0.01);
  for (Case c : cases) {
    // b at the origin, a above it along z, approaching at 1 m/s with 0.8 m/s sideways and
    // both spinning: gross slip first, then stick.
    c.a.position = {0.1e-3, 0, c.a.radius + c.b.radius + 0.01e-3};
    c.a.velocity = {0.8, 0.1, -1.0};
    std::vector<BodySpec> powder, balls;
    (c.a_ball ? balls : powder).push_back(c.a);
    (c.b_ball ? balls : powder).push_back(c.b);
    KernelSystem<TypeParam> sys(powder, balls, big_vial, laws, contact_time / 200, 2 * grain_radius, 0.1e-3);
    const double spin_a[3] = {30, -50, 10};
    auto set_spin = [&](const auto& bodies, int i) {
      auto w = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), bodies.spin);
      for (int d = 0; d < 3; ++d) w(i, d) = spin_a[d];
      Kokkos::deep_copy(bodies.spin, w);
    };
    set_spin(c.a_ball ? sys.state.balls : sys.state.powder, 0);
    Momenta before, after;
    add_momenta(sys.state.powder, before);
    add_momenta(sys.state.balls, before);
    for (int k = 0; k < 2000; ++k) sys.step(FrameTerms{});
    add_momenta(sys.state.powder, after);
    add_momenta(sys.state.balls, after);
    const auto w_b = host_rows((c.b_ball ? sys.state.balls : sys.state.powder).spin)[c.a_ball == c.b_ball ? 1 : 0];
    // Each body's tangential force acts at its undeformed surface, a_k from its centre (as in
    // LAMMPS' granular pair styles): the two points lie the overlap d apart, so L changes by
    // the integral of d n x F_t, at most d_max mu (1 + e) m* v (d_max < v t_c / pi).
    const double speed = 1.3, m_star = c.a.mass * c.b.mass / (c.a.mass + c.b.mass);
    const double lever_bound = speed * contact_time / M_PI * 0.4 * 1.5 * m_star * speed;
    std::printf("%-18s spin of b after: (%.3f, %.3f, %.3f) rad/s, L changed by (%.2e, %.2e, %.2e) (bound %.2e)\n",
                c.name, w_b[0], w_b[1], w_b[2], after.angular[0] - before.angular[0],
                after.angular[1] - before.angular[1], after.angular[2] - before.angular[2], lever_bound);
    // Of the order of mu m* v a_b / I_b: the tangential impulse's spin.
    const double spin_scale = 0.4 * m_star * 1.0 * c.b.radius / (0.4 * c.b.mass * c.b.radius * c.b.radius);
    EXPECT_GT(std::hypot(w_b[0], w_b[1]), 0.3 * spin_scale) << c.name << ": the impact spins the other body";
    EXPECT_LT(std::hypot(w_b[0], w_b[1]), 3 * spin_scale) << c.name;
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(after.linear[d], before.linear[d], 1e-12 * c.a.mass) << c.name << " p" << d;
      EXPECT_NEAR(after.angular[d], before.angular[d], lever_bound) << c.name << " L" << d;
    }
  }
}

// The springs of a dense, sheared cluster by (grain, partner) as each grain sees them,
// through the list's rows: the owning place's spring, negated where the partner owns it
// (whose place must hold zero).
template <class MemorySpace>
std::map<std::pair<int, int>, std::array<double, 3>> springs_by_pair(const ContactHistory<MemorySpace>& h,
                                                                     const std::vector<int>& id) {
  auto ints = [](const auto& v) {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    return std::vector<int>(host.data(), host.data() + host.extent(0));
  };
  const auto start = ints(h.start), count = ints(h.count), partner = ints(h.partner), other = ints(h.other_place);
  const auto xi = host_rows(h.pair);
  // The partners' result slots: each row's, in row order, one per place not owning its
  // pair, each named by the owner's place.
  const auto first = ints(h.results.first), slot = ints(h.results.slot);
  EXPECT_EQ(first.size(), count.size() + 1);
  EXPECT_EQ(first.front(), 0);
  for (size_t i = 0; i < count.size(); ++i) {
    int next = first[i];
    for (int k = 0; k < count[i]; ++k) {
      const int place = start[i] + k, j = partner[place];
      if (j > static_cast<int>(i) || other[place] < 0) continue;  // owned here
      EXPECT_EQ(slot[other[place]], next++) << "the slot of grain " << i << "'s place " << k;
    }
    EXPECT_EQ(next, first[i + 1]) << "row " << i;
  }
  for (size_t i = 0; i < count.size(); ++i)
    for (int k = 0; k < count[i]; ++k) {
      const int place = start[i] + k;
      if (partner[place] > static_cast<int>(i) && other[place] < 0) {
        EXPECT_EQ(slot[place], -1) << "an owned pair without a partner's place has no slot";
      }
    }
  std::map<std::pair<int, int>, std::array<double, 3>> out;
  for (size_t i = 0; i < count.size(); ++i)
    for (int k = 0; k < count[i]; ++k) {
      const int place = start[i] + k, j = partner[place];
      std::array<double, 3> seen = xi[place];
      EXPECT_GE(other[place], 0) << "each pair of the cluster is listed in both rows";
      if (other[place] >= 0) {
        EXPECT_EQ(partner[other[place]], static_cast<int>(i));
      }
      if (other[place] >= 0 && j < static_cast<int>(i)) {  // owned by j's place
        EXPECT_EQ(seen, (std::array<double, 3>{0, 0, 0})) << "a place that does not own its pair holds a spring";
        for (int d = 0; d < 3; ++d) seen[d] = -xi[other[place]][d];
      }
      out[{id[i], id[partner[place]]}] = seen;
    }
  return out;
}

TYPED_TEST(FrictionContact, SpringsFollowTheirContactsThroughABuildAndARenumbering) {
  using memory_space = typename TypeParam::memory_space;
  // 27 grains in a squeezed 3 x 3 x 3 lattice pressed on the +x base, sheared: every
  // neighbour pair and the last layer's base contacts in contact.
  std::vector<BodySpec> powder;
  const double s = 0.59e-3, x0 = big_vial.half_length - grain_radius - 2 * s + 0.005e-3;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        powder.push_back({{x0 + x * s, y * s, z * s}, {0.01 * z, -0.02 * x, 0.015 * y}, grain_radius, grain_mass});
  KernelSystem<TypeParam> sys(powder, {}, big_vial, linear_friction_laws(0.5, 0.5), contact_time / 50, 2 * grain_radius,
                              0.1e-3);
  for (int k = 0; k < 20; ++k) sys.step(FrameTerms{});
  std::vector<int> same(powder.size());
  for (size_t i = 0; i < same.size(); ++i) same[i] = static_cast<int>(i);
  const auto before = springs_by_pair(sys.history, same);
  size_t stretched = 0;
  for (const auto& [pair, xi] : before) stretched += xi[0] != 0 || xi[1] != 0 || xi[2] != 0;
  EXPECT_GT(stretched, 50u);

  sys.neighbors.build(sys.exec, sys.state.powder.position);
  sys.history.follow_rebuild(sys.exec, sys.neighbors.rows());
  EXPECT_EQ(springs_by_pair(sys.history, same), before);

  // Renumbered backwards: new index k holds grain n - 1 - k.
  const int n = static_cast<int>(powder.size());
  Kokkos::View<int*, memory_space> order("order", n);
  auto host_order = Kokkos::create_mirror_view(order);
  std::vector<int> id(n);
  for (int k = 0; k < n; ++k) host_order(k) = id[k] = n - 1 - k;
  Kokkos::deep_copy(order, host_order);
  auto side_x = [&] {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sys.history.wall);
    std::vector<double> out(host.extent(0));
    for (size_t i = 0; i < out.size(); ++i) out[i] = host(i, 4) + 2 * host(i, 5);  // the base spring's y and z
    return out;
  };
  const auto wall_before = side_x();
  EXPECT_EQ(std::count_if(wall_before.begin(), wall_before.end(), [](double x) { return x != 0; }), 9);
  const auto& p = sys.state.powder;
  sys.compute_forces();
  const auto force_before = host_rows(p.force), torque_before = host_rows(p.torque);
  gather_rows(sys.exec, order, p.position, p.velocity, p.radius, p.mass, p.spin, sys.history.wall,
              sys.history.ball_particle, sys.history.touching);
  sys.neighbors.build(sys.exec, p.position);
  sys.history.follow_renumbering(sys.exec, sys.neighbors.rows(), order);
  EXPECT_EQ(springs_by_pair(sys.history, id), before);
  const auto wall_after = side_x();
  for (int k = 0; k < n; ++k) EXPECT_EQ(wall_after[k], wall_before[id[k]]);
  // The same forces and torques on each grain, springs and their marks carried along (the
  // sums over a row may add in another order).
  sys.compute_forces();
  const auto force_after = host_rows(p.force), torque_after = host_rows(p.torque);
  double largest_force = 0, largest_torque = 0;
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      largest_force = std::max(largest_force, std::fabs(force_before[k][d]));
      largest_torque = std::max(largest_torque, std::fabs(torque_before[k][d]));
    }
  ASSERT_GT(largest_torque, 0);
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < 3; ++d) {
      EXPECT_NEAR(force_after[k][d], force_before[id[k]][d], 1e-12 * largest_force) << k;
      EXPECT_NEAR(torque_after[k][d], torque_before[id[k]][d], 1e-12 * largest_torque) << k;
    }
}

// Each grain-grain contact is evaluated once, by the place that owns it, and handed to both
// grains: every grain of a squeezed, sheared and spinning cluster away from the walls gets
// the sum over its row of each contact evaluated as that grain sees it (its spring the
// owner's, negated where the partner owns the pair), and the cluster's forces sum to zero.
TYPED_TEST(FrictionContact, EachGrainGetsEveryContactOfItsRowEvaluatedOnce) {
  std::vector<BodySpec> powder;
  const double s = 0.59e-3;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z)
        powder.push_back(
            {{x * s, y * s, z * s}, {0.01 * z - 0.02 * y, -0.02 * x, 0.015 * y + 0.01 * x}, grain_radius, grain_mass});
  const ContactLaws laws = linear_friction_laws(0.5, 0.5, 0.05);
  KernelSystem<TypeParam> sys(powder, {}, big_vial, laws, contact_time / 50, 2 * grain_radius, 0.1e-3);
  for (int k = 0; k < 20; ++k) sys.step(FrameTerms{});
  sys.compute_forces();
  const auto& p = sys.state.powder;
  const auto r = host_rows(p.position), v = host_rows(p.velocity), w = host_rows(p.spin);
  const auto force = host_rows(p.force), torque = host_rows(p.torque);
  const int n = static_cast<int>(powder.size());
  std::vector<int> same(n);
  for (int i = 0; i < n; ++i) same[i] = i;
  const auto springs = springs_by_pair(sys.history, same);
  auto vec = [](const std::array<double, 3>& a) { return Vec3{a[0], a[1], a[2]}; };
  double largest = 0, largest_torque = 0;
  Vec3 total;
  int contacts = 0;
  std::vector<Vec3> f_ref(n), t_ref(n);
  for (const auto& [pair, seen] : springs) {
    const auto [i, j] = pair;
    const Vec3 d = vec(r[i]) - vec(r[j]);
    if (dot(d, d) >= 4 * grain_radius * grain_radius) continue;
    ++contacts;
    Vec3 xi = vec(seen), rolling;
    ContactDissipation none;
    const FrictionalForce out = detail::sphere_contact<LawSet::linear>(
        laws, PairType::particle_particle, d, dot(d, d), grain_mass, grain_radius, vec(v[i]), vec(w[i]),
        sphere_inertia(grain_mass, grain_radius), grain_mass, grain_radius, vec(v[j]), vec(w[j]), xi, rolling, sys.dt,
        false, none);
    f_ref[i] = f_ref[i] + out.force;
    t_ref[i] = t_ref[i] + out.rolling_torque - grain_radius * out.n_cross_ft;
  }
  for (int i = 0; i < n; ++i) {
    largest = std::max(largest, std::sqrt(dot(f_ref[i], f_ref[i])));
    largest_torque = std::max(largest_torque, std::sqrt(dot(t_ref[i], t_ref[i])));
    total = total + vec(force[i]);
  }
  EXPECT_EQ(contacts, 2 * 144);  // both sides of the lattice's 144 nearest pairs
  ASSERT_GT(largest_torque, 0);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(force[i][c], (&f_ref[i].x)[c], 1e-12 * largest) << i;
      EXPECT_NEAR(torque[i][c], (&t_ref[i].x)[c], 1e-12 * largest_torque) << i;
    }
  EXPECT_LT(std::sqrt(dot(total, total)), 1e-13 * largest * n);
}

}  // namespace
}  // namespace millfire::test
