#pragma once
// One contact with friction or rolling resistance (docs/model.md section 4, "Friction and
// rotation"): the pair's normal law, its tangential law and its rolling resistance
// (kernels/contact_law.hpp) on the bodies' motion at the contact.
#include "contact_kinematics.hpp"
#include "contact_law.hpp"

namespace millfire {

// The force of one contact with overlap d > 0, its tangential displacement `xi` and its
// rolling spring's torque `rolling` (EPSD) carried to the end of the step. With `advance`
// false (a force evaluation outside a step), the springs are read but neither stretched
// nor stored. effective_radius() is the contact's R*, effective_radius.area(d) its area
// (kernels/cohesion_law.hpp). Always inlined (frictional_contact leaves that to the compiler).
// With `dissipated` on (a step's evaluation), the contact's dissipation is added to it
// (kernels/dissipation.hpp).
template <LawSet Laws, class EffectiveRadius>
KOKKOS_FORCEINLINE_FUNCTION FrictionalForce frictional_contact_inlined(const ContactLaws& laws, PairType type,
                                                                       double m_star, double overlap,
                                                                       const ContactKinematics& c,
                                                                       const EffectiveRadius& effective_radius,
                                                                       Vec3& xi, Vec3& rolling, double dt, bool advance,
                                                                       ContactDissipation& dissipated) {
  const PairLaw& p = laws[type];
  const Vec3 n = c.normal;
  double s = 0;
  const double f_n =
      laws.normal_force<Laws>(type, m_star, overlap, -dot(c.relative_velocity, n), effective_radius, s, dissipated);
  FrictionalForce out;
  out.force = f_n * n;
  if (Laws == LawSet::any && p.cohesion.on())  // after the clamp, unseen by the tangential law
    out.force = out.force - laws.cohesion_force<Laws>(type, overlap, effective_radius) * n;
  if (p.tangential.kind != TangentialLawKind::none) {
    const Vec3 f_t = p.tangential.template force<Laws>(p.normal, m_star, s, f_n, c, xi, dt, advance, dissipated);
    out.force = out.force + f_t;
    out.n_cross_ft = cross(n, f_t);
  }
  if (p.rolling.kind != RollingLawKind::none) {
    const double k_n = p.rolling.kind == RollingLawKind::epsd ? p.normal.template secant_stiffness<Laws>(m_star, s) : 0;
    out.rolling_torque = p.rolling.torque(c, f_n, k_n, effective_radius(), rolling, dt, advance, dissipated);
  }
  return out;
}

template <LawSet Laws, class EffectiveRadius>
KOKKOS_INLINE_FUNCTION FrictionalForce frictional_contact(const ContactLaws& laws, PairType type, double m_star,
                                                          double overlap, const ContactKinematics& c,
                                                          const EffectiveRadius& effective_radius, Vec3& xi,
                                                          Vec3& rolling, double dt, bool advance,
                                                          ContactDissipation& dissipated) {
  return frictional_contact_inlined<Laws>(laws, type, m_star, overlap, c, effective_radius, xi, rolling, dt, advance,
                                          dissipated);
}

}  // namespace millfire
