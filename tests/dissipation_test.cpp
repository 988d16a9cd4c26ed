// The contacts' dissipation as the force kernels account it (kernels/dissipation.hpp,
// docs/model.md section 4, "Dissipation"), on every backend: a single impact of every pair
// type dissipates 1/2 m* (1 - e^2) v^2 with the linear law's e and with Hertz's, and with
// the clamp exactly the kinetic energy it takes; each body takes half, a wall's half going to
// the vial, in the column of its partner; and accounting changes no bit of the motion.
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "model/contact_durations.hpp"
#include "test_contact_laws.hpp"
#include "test_support.hpp"
#include "two_body_collision.hpp"

namespace millfire::test {
namespace {

constexpr double restitutions[] = {0.5, 0.6, 0.7, 0.4, 0.8};  // per pair type, all different
constexpr double durations[] = {50e-6, 40e-6, 30e-6, 60e-6, 45e-6};

ContactLaws linear_laws(bool clamp) {
  ContactParams p;
  for (int t = 0; t < 5; ++t) {
    p.pair[t].form = PairForm::restitution_duration;
    p.pair[t].restitution = restitutions[t];
    p.pair[t].contact_duration = durations[t];
  }
  p.clamp_attraction = clamp;
  return contact_laws_from(p);
}

double kinetic(const std::vector<std::array<double, 3>>& v, const std::vector<BodySpec>& bodies) {
  double e = 0;
  for (size_t i = 0; i < v.size(); ++i) e += 0.5 * bodies[i].mass * dot3(v[i], v[i]);
  return e;
}

// One impact, stepped from the approach until well after the bodies part (no gravity, the
// vial at rest): the dissipation the kernels accounted and the kinetic energy lost.
struct Impact {
  DissipationTotals shares;
  std::vector<std::array<double, 3>> powder_shares, ball_shares;  // per body, by partner
  double kinetic_lost = 0;
  double total() const {
    const auto& g = shares.grains;
    const auto& b = shares.balls;
    return g[0] + 2 * g[1] + g[2] + 2 * b[0] + b[1] + b[2];  // a wall's share twice: the vial's half
  }
};

template <class ExecSpace>
Impact impact(const Collision& c, const ContactLaws& laws, double t_c) {
  const double dt = t_c / 1000;
  KernelSystem<ExecSpace> sys(c.powder, c.balls, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  sys.account_dissipation();
  const double before =
      kinetic(host_rows(sys.state.powder.velocity), c.powder) + kinetic(host_rows(sys.state.balls.velocity), c.balls);
  const long steps = std::lround((0.02e-3 / approach_speed + 3 * t_c) / dt);
  for (long k = 0; k < steps; ++k) sys.step(FrameTerms{});
  Impact out;
  out.kinetic_lost = before - kinetic(host_rows(sys.state.powder.velocity), c.powder) -
                     kinetic(host_rows(sys.state.balls.velocity), c.balls);
  out.shares = sys.dissipated();
  out.powder_shares = host_rows(sys.dissipation.powder);
  out.ball_shares = host_rows(sys.dissipation.balls);
  return out;
}

template <class ExecSpace>
class Dissipation : public ::testing::Test {};
TYPED_TEST_SUITE(Dissipation, Backends);

TYPED_TEST(Dissipation, ALinearImpactDissipatesHalfMStarOneMinusESquaredVSquared) {
  const ContactLaws laws = linear_laws(false);  // unclamped: the ideal oscillator's e
  for (const Collision& c : all_collisions(0.02e-3)) {
    const int t = static_cast<int>(c.type);
    const double e = restitutions[t];
    const double want = 0.5 * c.reduced_mass * (1 - e * e) * approach_speed * approach_speed;
    const Impact m = impact<TypeParam>(c, laws, durations[t]);
    std::printf("%-20s dissipated %.6e J, 1/2 m* (1 - e^2) v^2 = %.6e J (%+.2e), kinetic energy lost %+.2e\n",
                c.name.c_str(), m.total(), want, m.total() / want - 1, m.kinetic_lost / m.total() - 1);
    EXPECT_NEAR(m.total(), want, 2e-3 * want) << c.name;
    EXPECT_NEAR(m.kinetic_lost, m.total(), 2e-3 * want) << c.name;
  }
}

TYPED_TEST(Dissipation, EachBodyTakesHalfInItsPartnersColumn) {
  const ContactLaws laws = linear_laws(true);
  for (const Collision& c : all_collisions(0.02e-3)) {
    const int t = static_cast<int>(c.type);
    const Impact m = impact<TypeParam>(c, laws, durations[t]);
    const double half = 0.5 * m.total(), tol = 1e-12 * m.total();
    ASSERT_GT(half, 0) << c.name;
    auto expect_row = [&](const std::array<double, 3>& row, int column, const char* who) {
      for (int p = 0; p < 3; ++p) EXPECT_NEAR(row[p], p == column ? half : 0.0, tol) << c.name << ", " << who << p;
    };
    switch (c.type) {
      case PairType::particle_vial:
        expect_row(m.powder_shares[0], static_cast<int>(GrainPartner::vial), "grain column ");
        break;
      case PairType::ball_vial:
        expect_row(m.ball_shares[0], static_cast<int>(BallPartner::vial), "ball column ");
        break;
      case PairType::particle_particle:
        expect_row(m.powder_shares[0], static_cast<int>(GrainPartner::grain), "grain 0 column ");
        expect_row(m.powder_shares[1], static_cast<int>(GrainPartner::grain), "grain 1 column ");
        break;
      case PairType::ball_particle:
        expect_row(m.powder_shares[0], static_cast<int>(GrainPartner::ball), "grain column ");
        expect_row(m.ball_shares[0], static_cast<int>(BallPartner::grain), "ball column ");
        break;
      case PairType::ball_ball:
        expect_row(m.ball_shares[0], static_cast<int>(BallPartner::ball), "ball 0 column ");
        expect_row(m.ball_shares[1], static_cast<int>(BallPartner::ball), "ball 1 column ");
        break;
      default:
        FAIL() << c.name;
    }
  }
}

TYPED_TEST(Dissipation, TheClampedDashpotDissipatesTheKineticEnergyTheImpactTakes) {
  const ContactLaws laws = linear_laws(true);
  for (const Collision& c : all_collisions(0.02e-3)) {
    const int t = static_cast<int>(c.type);
    const Impact m = impact<TypeParam>(c, laws, durations[t]);
    std::printf("%-20s clamped: dissipated %.6e J, kinetic energy lost %.6e J (%+.2e)\n", c.name.c_str(), m.total(),
                m.kinetic_lost, m.kinetic_lost / m.total() - 1);
    EXPECT_NEAR(m.kinetic_lost, m.total(), 2e-3 * m.total()) << c.name;
  }
}

TYPED_TEST(Dissipation, AHertzImpactDissipatesHalfMStarOneMinusESquaredVSquared) {
  for (const double e : {0.3, 0.8}) {
    const ContactLaws laws = hertz_laws(e);
    for (const Collision& c : all_collisions(0.02e-3)) {
      const double E = hertz_moduli[static_cast<int>(c.type)];
      const double t_c = hertz_impact(E, c.effective_radius, c.reduced_mass, approach_speed).duration;
      const double want = 0.5 * c.reduced_mass * (1 - e * e) * approach_speed * approach_speed;
      const Impact m = impact<TypeParam>(c, laws, t_c);
      std::printf("%-20s Hertz e = %.1f: dissipated %.6e J, closed form %.6e J (%+.2e)\n", c.name.c_str(), e, m.total(),
                  want, m.total() / want - 1);
      EXPECT_NEAR(m.total(), want, 1e-2 * want) << c.name << ", e = " << e;
      EXPECT_NEAR(m.kinetic_lost, m.total(), 2e-3 * want) << c.name << ", e = " << e;
    }
  }
}

// A grain resting on the +x base, pressed against it by the ball sent at it along the axis:
// every contact the grain has is its own, so by the split rule it takes half of all that is
// dissipated (half of the ball's contact, in its ball column, and half of the wall's, in its
// vial column), the ball the other half of their contact in its grain column, and the vial
// the rest; all of it is the kinetic energy the two lose. Stiff contacts (t_c = 1 us for the
// grain's masses), so that the ball's 8 g at 0.2 m/s squeezes the grain by a few per cent.
TYPED_TEST(Dissipation, AGrainPinnedBetweenBallAndWallTakesHalfOfItsContactsEnergy) {
  ContactParams p;
  for (int t = 0; t < 5; ++t) {
    p.pair[t].form = PairForm::restitution_duration;
    p.pair[t].restitution = restitutions[t];
    p.pair[t].contact_duration = 1e-6;
  }
  p.clamp_attraction = true;
  const ContactLaws laws = contact_laws_from(p);
  const double speed = 0.2, gap = 1e-6, dt = 1e-8;
  BodySpec grain{{big_vial.half_length - grain_radius, 0, 0}, {0, 0, 0}, grain_radius, grain_mass};
  BodySpec ball{
      {big_vial.half_length - 2 * grain_radius - ball_radius - gap, 0, 0}, {speed, 0, 0}, ball_radius, ball_mass};
  KernelSystem<TypeParam> sys({grain}, {ball}, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  sys.account_dissipation();
  const double before = 0.5 * ball_mass * speed * speed;
  // The approach, the squeeze (pi sqrt(m_ball / k) ~ 60 us with the two springs in series)
  // and the ball's departure.
  for (long k = 0; k < std::lround(200e-6 / dt); ++k) sys.step(FrameTerms{});
  const double after =
      kinetic(host_rows(sys.state.powder.velocity), {grain}) + kinetic(host_rows(sys.state.balls.velocity), {ball});
  const auto g = host_rows(sys.dissipation.powder)[0], b = host_rows(sys.dissipation.balls)[0];
  const double grain_dose = g[0] + g[1] + g[2];
  const double total = grain_dose + b[0] + b[1] + b[2] + g[static_cast<int>(GrainPartner::vial)];  // + the vial's half
  std::printf(
      "pinned grain: dose %.6e J (ball contact %.6e, wall %.6e), ball %.6e J, all %.6e J, kinetic lost %.6e J\n",
      grain_dose, g[static_cast<int>(GrainPartner::ball)], g[static_cast<int>(GrainPartner::vial)],
      b[static_cast<int>(BallPartner::grain)], total, before - after);
  const double rebound = host_rows(sys.state.balls.velocity)[0][0];
  EXPECT_LT(rebound, 0) << "the ball came back";
  EXPECT_GT(rebound, -speed) << "no faster than it came";
  EXPECT_GT(g[static_cast<int>(GrainPartner::vial)], 0) << "the wall's contact dissipated";
  EXPECT_GT(g[static_cast<int>(GrainPartner::ball)], 0) << "the ball's contact dissipated";
  EXPECT_EQ(g[static_cast<int>(GrainPartner::grain)], 0);
  EXPECT_EQ(b[static_cast<int>(BallPartner::vial)], 0) << "the ball never reached the wall";
  EXPECT_NEAR(b[static_cast<int>(BallPartner::grain)], g[static_cast<int>(GrainPartner::ball)], 1e-12 * grain_dose);
  EXPECT_NEAR(grain_dose, 0.5 * total, 1e-12 * total);
  EXPECT_NEAR(total, before - after, 2e-3 * total);
}

// The same bodies stepped with and without the accounting: the same bits, body by body.
TYPED_TEST(Dissipation, AccountingChangesNoBitOfTheMotion) {
  const ContactLaws laws = linear_laws(true);
  for (const Collision& c : all_collisions(0.02e-3)) {
    const double dt = durations[static_cast<int>(c.type)] / 50;
    KernelSystem<TypeParam> plain(c.powder, c.balls, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
    KernelSystem<TypeParam> accounted(c.powder, c.balls, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
    accounted.account_dissipation();
    for (int k = 0; k < 200; ++k) {
      plain.step(FrameTerms{});
      accounted.step(FrameTerms{});
    }
    EXPECT_GT(accounted.dissipated().grains[0] + accounted.dissipated().grains[1] + accounted.dissipated().grains[2] +
                  accounted.dissipated().balls[0] + accounted.dissipated().balls[1],
              0)
        << c.name;
    EXPECT_EQ(host_rows(plain.state.powder.position), host_rows(accounted.state.powder.position)) << c.name;
    EXPECT_EQ(host_rows(plain.state.powder.velocity), host_rows(accounted.state.powder.velocity)) << c.name;
    EXPECT_EQ(host_rows(plain.state.balls.position), host_rows(accounted.state.balls.position)) << c.name;
    EXPECT_EQ(host_rows(plain.state.balls.velocity), host_rows(accounted.state.balls.velocity)) << c.name;
  }
}

}  // namespace
}  // namespace millfire::test
