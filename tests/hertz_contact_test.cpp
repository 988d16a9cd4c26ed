// Hertz's law on two bodies (docs/model.md section 4), every pair type, on every backend:
// an elastic impact lasts, and presses as hard as, Hertz's solution for F = (4/3) E* sqrt(R*) d^(3/2)
// says (the time in contact 2.9432 d_max / v, the peak force K d_max^(3/2)), and gives all its
// speed back; with the dashpot c sqrt(S_n m*) the restitution is e at any speed.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "model/contact_durations.hpp"
#include "test_contact_laws.hpp"
#include "test_support.hpp"
#include "two_body_collision.hpp"

namespace millfire::test {
namespace {

template <class ExecSpace>
class HertzContact : public ::testing::Test {};
TYPED_TEST_SUITE(HertzContact, Backends);

// dt = t_c / 1000: Verlet's error and the peak's sampling, (pi dt / t_c)^2 ~ 1e-5, are far
// below the tolerance.
TYPED_TEST(HertzContact, ElasticImpactsMatchHertzsDurationAndPeakForce) {
  const ContactLaws laws = hertz_laws(1.0);
  for (const Collision& c : all_collisions(0.02e-3)) {
    const double E = hertz_moduli[static_cast<int>(c.type)];
    const HertzImpact want = hertz_impact(E, c.effective_radius, c.reduced_mass, approach_speed);
    const Measured m = collide<TypeParam>(c, laws, want.duration / 1000, FrameTerms{});
    ASSERT_TRUE(m.complete) << c.name;
    std::printf("%-20s t_c %.6e s (Hertz %.6e, %+.2e)  peak %.6e N (Hertz %.6e, %+.2e)  e %.6f\n", c.name.c_str(),
                m.contact_duration, want.duration, m.contact_duration / want.duration - 1, m.peak_force,
                want.peak_force, m.peak_force / want.peak_force - 1, m.restitution);
    EXPECT_NEAR(m.contact_duration, want.duration, 2e-3 * want.duration) << c.name;
    EXPECT_NEAR(m.peak_force, want.peak_force, 2e-3 * want.peak_force) << c.name;
    EXPECT_NEAR(m.restitution, 1.0, 1e-3) << c.name;
  }
}

// Balls of other materials than ball[0]'s take their own laws: the collisions' balls get
// materials 1 and 2 (ball_vial and ball_particle with material 1, ball_ball between 1 and
// 2), whose variants have moduli no other law has; with and without friction (head-on, so
// no tangential force), on the frictionless kernels and the frictional ones.
TYPED_TEST(HertzContact, BallsOfOtherMaterialsTakeTheirOwnLaws) {
  for (const double friction : {0.0, 0.3}) {
    ContactLaws laws = hertz_laws(1.0);
    auto variant = [&](double modulus) {
      PairParams p;
      p.form = PairForm::hertz;
      p.restitution = 1.0;
      p.friction = friction;
      p.effective_modulus = modulus;
      p.effective_shear_modulus = 0.4 * modulus;
      return pair_law_from(p);
    };
    for (PairLaw& law : laws.law) {
      law.tangential.friction = friction;
      law.tangential.kind = friction > 0 ? TangentialLawKind::mindlin : TangentialLawKind::none;
    }
    laws[ContactLaws::ball_slot(PairType::ball_vial, 1)] = variant(4e9);
    laws[ContactLaws::ball_slot(PairType::ball_particle, 1)] = variant(7e8);
    laws[ContactLaws::ball_pair_slot(1, 2)] = variant(3e9);
    laws.ball_material[0] = 1;
    laws.ball_material[1] = 2;
    for (const Collision& c : all_collisions(0.02e-3)) {
      double E = hertz_moduli[static_cast<int>(c.type)];
      if (c.type == PairType::ball_vial) E = 4e9;
      if (c.type == PairType::ball_particle) E = 7e8;
      if (c.type == PairType::ball_ball) E = 3e9;
      const HertzImpact want = hertz_impact(E, c.effective_radius, c.reduced_mass, approach_speed);
      const Measured m = collide<TypeParam>(c, laws, want.duration / 1000, FrameTerms{});
      ASSERT_TRUE(m.complete) << c.name;
      std::printf("%-20s mu %.1f: t_c %.6e s (Hertz %.6e, %+.2e)  peak %.6e N (%+.2e)\n", c.name.c_str(), friction,
                  m.contact_duration, want.duration, m.contact_duration / want.duration - 1, m.peak_force,
                  m.peak_force / want.peak_force - 1);
      EXPECT_NEAR(m.contact_duration, want.duration, 2e-3 * want.duration) << c.name << " mu " << friction;
      EXPECT_NEAR(m.peak_force, want.peak_force, 2e-3 * want.peak_force) << c.name << " mu " << friction;
    }
  }
}

// The energy tally takes a ball's own law too: (2/5) K d^(5/2) with its material's E*, for a
// ball pressed into the base and into a second ball of a third material.
TYPED_TEST(HertzContact, BallsOfOtherMaterialsStoreTheirOwnElasticEnergy) {
  ContactLaws laws = hertz_laws(1.0);
  auto variant = [](double modulus) {
    PairParams p;
    p.form = PairForm::hertz;
    p.restitution = 1.0;
    p.effective_modulus = modulus;
    return pair_law_from(p);
  };
  laws[ContactLaws::ball_slot(PairType::ball_vial, 1)] = variant(4e9);
  laws[ContactLaws::ball_pair_slot(1, 2)] = variant(3e9);
  laws.ball_material[0] = 1;
  laws.ball_material[1] = 2;
  const double d_wall = 2e-6, d_balls = 3e-6, small = 5e-3;
  const double x = big_vial.half_length - ball_radius + d_wall;
  const BodySpec ball{{x, 0, 0}, {}, ball_radius, ball_mass};
  const BodySpec other{{x - ball_radius - small + d_balls, 0, 0}, {}, small, 4e-3};
  const BodySpec grain{{0, 0, 0}, {}, grain_radius, grain_mass};
  KernelSystem<TypeParam> sys({grain}, {ball, other}, big_vial, laws, 1e-7, 2 * grain_radius, 0.1e-3);
  auto stored = [](double modulus, double r_star, double d) {
    return 0.4 * (4.0 / 3.0 * modulus) * std::sqrt(r_star * d) * d * d;
  };
  const double want =
      stored(4e9, ball_radius, d_wall) + stored(3e9, ball_radius * small / (ball_radius + small), d_balls);
  const double got = sys.energy_now(Vec3{}).elastic;
  std::printf("elastic energy %.9e J (want %.9e)\n", got, want);
  EXPECT_NEAR(got, want, 1e-6 * want);
}

// The dashpot grows with the contact's stiffness S_n = 2 E* sqrt(R* d), which makes the
// restitution independent of the impact speed (Tsuji's form), and the factor
// 2 sqrt(5/6) |beta(e)| makes it the input e.
TYPED_TEST(HertzContact, DampedImpactsRestituteEAtAnySpeed) {
  for (const double e : {0.2, 0.5, 0.9}) {
    const ContactLaws laws = hertz_laws(e);
    for (const double speed : {0.3, 3.0}) {  // m/s
      for (const Collision& c : all_collisions(0.02e-3, speed)) {
        const double E = hertz_moduli[static_cast<int>(c.type)];
        const double t_c = hertz_impact(E, c.effective_radius, c.reduced_mass, speed).duration;
        const Measured m = collide<TypeParam>(c, laws, t_c / 1000, FrameTerms{});
        ASSERT_TRUE(m.complete) << c.name;
        std::printf("%-20s e = %.1f at %.1f m/s: restitution %.5f\n", c.name.c_str(), e, speed, m.restitution);
        EXPECT_NEAR(m.restitution, e, 1e-2 * e) << c.name << " at " << speed << " m/s";
      }
    }
  }
}

// With the clamp (the default) the dashpot cannot pull: the restitution is that of
//   x'' = -max(0, x^(3/2) + c sqrt(3/2) x^(1/4) x'),  x(0) = 0, x'(0) = 1
// (Hertz's contact in units in which K = m* = v0 = 1; the restitution has no scale), here
// integrated by RK4 at 1e-5 of the contact: e' = 0.550 for e = 0.5.
double clamped_hertz_restitution(double e) {
  const double c = hertz_damping_factor(e);
  auto acc = [&](double x, double v) {
    return x <= 0 ? 0.0 : -std::max(0.0, x * std::sqrt(x) + c * std::sqrt(1.5 * std::sqrt(x)) * v);
  };
  const double h = 1e-5;
  double x = 0, v = 1;
  for (long k = 0;; ++k) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double x_new = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    x = x_new;
    if (k > 0 && x <= 0) return -v;
  }
}

TYPED_TEST(HertzContact, ClampedDashpotGivesTheClampedOscillatorsRestitution) {
  for (const double e : {0.2, 0.5, 0.9}) {
    const double want = clamped_hertz_restitution(e);
    const ContactLaws laws = hertz_laws(e, true);
    for (const Collision& c : all_collisions(0.02e-3)) {
      const double E = hertz_moduli[static_cast<int>(c.type)];
      const double t_c = hertz_impact(E, c.effective_radius, c.reduced_mass, approach_speed).duration;
      const Measured m = collide<TypeParam>(c, laws, t_c / 1000, FrameTerms{});
      ASSERT_TRUE(m.complete) << c.name;
      std::printf("%-20s clamped e = %.1f: restitution %.5f (RK4 %.5f)\n", c.name.c_str(), e, m.restitution, want);
      EXPECT_NEAR(m.restitution, want, 2e-3 * want) << c.name;
    }
  }
}

}  // namespace
}  // namespace millfire::test
