#include "engine/contact_calibration.hpp"

#include <cmath>
#include <limits>

namespace millfire {

namespace {
// The tangential law and the rolling resistance (kernels/tangential_law.hpp,
// kernels/rolling_law.hpp): none where their coefficient is 0.
TangentialLaw tangential_law_from(const PairParams& p) {
  TangentialLaw law;
  if (p.friction > 0)
    law.kind = p.form == PairForm::hertz ? TangentialLawKind::mindlin : TangentialLawKind::cundall_strack;
  law.friction = p.friction;
  law.cundall_strack = {p.tangential_stiffness_ratio, p.tangential_damping_ratio};
  if (p.form == PairForm::hertz)
    law.mindlin = {8 * p.effective_shear_modulus,
                   hertz_damping_factor(p.restitution) * std::sqrt(8 * p.effective_shear_modulus)};
  return law;
}
RollingLaw rolling_law_from(const PairParams& p) {
  RollingLaw law;
  law.friction = p.rolling_friction;
  if (p.rolling_model == RollingModel::epsd) {
    law.stiffness_factor = 2.25 * p.rolling_friction * p.rolling_friction;
    law.damping_ratio = p.rolling_damping_ratio;
  }
  if (p.rolling_friction > 0) law.kind = law.stiffness_factor > 0 ? RollingLawKind::epsd : RollingLawKind::constant;
  return law;
}
NormalLaw normal_law_from(const PairParams& p);
}  // namespace

PairLaw pair_law_from(const PairParams& p) {
  return {normal_law_from(p), tangential_law_from(p), rolling_law_from(p), CohesionLaw{p.cohesion_energy_density}};
}

namespace {
NormalLaw normal_law_from(const PairParams& p) {
  NormalLaw law;
  if (p.form == PairForm::stiffness_damping) {
    law.linear.stiffness = p.stiffness;
    law.linear.damping = p.damping;
    return law;
  }
  if (p.form == PairForm::hertz) {
    law.kind = NormalLawKind::hertz;
    law.hertz.stiffness = 4.0 / 3.0 * p.effective_modulus;
    law.hertz.damping = hertz_damping_factor(p.restitution) * std::sqrt(2 * p.effective_modulus);
    return law;
  }
  const LinearOscillator o = linear_oscillator(p.restitution, p.contact_duration);
  law.linear.stiffness_per_mass = o.w0 * o.w0;
  law.linear.damping_per_mass = 2 * o.beta * o.w0;
  return law;
}
}  // namespace

static_assert(BallMaterials::max_materials == max_ball_materials && BallMaterials::max_balls == max_mixed_balls,
              "the config's limits on the balls' materials are the kernels' law slots");

namespace {
// Pair type t's parameters with E* and G* of another pair of materials (Hertz only).
PairLaw law_with(const PairParams& p, const MaterialPairModuli& moduli) {
  PairParams q = p;
  if (q.form == PairForm::hertz) {
    q.effective_modulus = moduli.effective_modulus;
    q.effective_shear_modulus = moduli.effective_shear_modulus;
  }
  return pair_law_from(q);
}
}  // namespace

ContactLaws contact_laws_from(const ContactParams& p) {
  ContactLaws laws;
  for (int t = 0; t < static_cast<int>(PairType::count); ++t) laws.law[t] = pair_law_from(p.pair[t]);
  laws.clamp_attraction = p.clamp_attraction;
  // Balls of other materials than ball[0]'s: their laws in the variant slots.
  const BallMaterials& balls = p.ball_materials;
  for (size_t b = 0; b < balls.of_ball.size() && b < static_cast<size_t>(max_mixed_balls); ++b)
    laws.ball_material[b] = static_cast<std::uint8_t>(balls.of_ball[b]);
  auto params = [&](PairType t) -> const PairParams& { return p.pair[static_cast<int>(t)]; };
  for (int m = 1; m < balls.count(); ++m) {
    laws[ContactLaws::ball_slot(PairType::ball_vial, m)] = law_with(params(PairType::ball_vial), balls.with_vial[m]);
    laws[ContactLaws::ball_slot(PairType::ball_particle, m)] =
        law_with(params(PairType::ball_particle), balls.with_powder[m]);
  }
  for (int m1 = 0; m1 < balls.count(); ++m1)
    for (int m2 = m1; m2 < balls.count(); ++m2)
      if (m2 > 0)
        laws[ContactLaws::ball_pair_slot(m1, m2)] = law_with(params(PairType::ball_ball), balls.with_ball[m1][m2]);
  return laws;
}

}  // namespace millfire
