#pragma once
// The rolling resistance of a contact law (docs/model.md section 4, "Friction and
// rotation"), a torque on body 1 (minus it on body 2), by the law's kind:
//   constant  at most mu_r R* F_n against the relative spin w_1 - w_2 (type A), never more
//             than stops that spin within the step
//   epsd      Ai et al.'s elastic-plastic spring-dashpot, against the relative rolling
//             w_r = w_rel - (w_rel . n) n:
//               M_k <- M_k turned into the tangent plane, - k_r w_r dt,  k_r = 2.25 mu_r^2 k_n R*^2
//               M    = M_k - C_r w_r while |M_k| <= mu_r R* |F_n| (C_r = 2 eta_r sqrt(I_r k_r),
//                      M capped at mu_r R* |F_n| too); beyond, M_k is shortened to that limit
//                      and M = M_k
//             with k_n the normal law's secant stiffness F_elastic / d and I_r the bodies'
//             moments of inertia about the contact point combined (I + m a^2 = 7/2 I each)
//   none      no torque (mu_r = 0, the paper's model)
#include <Kokkos_Core.hpp>
#include <cstdint>

#include "contact_kinematics.hpp"
#include "dissipation.hpp"

namespace millfire {

enum class RollingLawKind : std::uint8_t { none, constant, epsd };

struct RollingLaw {
  RollingLawKind kind = RollingLawKind::none;
  double friction = 0;          // mu_r: the torque mu_r R* F_n (constant), or its limit (epsd)
  double stiffness_factor = 0;  // epsd: 2.25 mu_r^2 (k_r = 2.25 mu_r^2 k_n R*^2)
  double damping_ratio = 0;     // epsd: eta_r (C_r = 2 eta_r sqrt(I_r k_r))

  // The torque on body 1 at a contact whose normal law gave f_n with secant stiffness k_n,
  // the epsd spring `spring` carried to the end of the step (stored back with `advance`).
  // Not for kind none.
  // With `dissipated` on (a step), the work the torque takes from the bodies' relative spin,
  // -M . w_rel dt, less what the EPSD spring stores, |M_k|^2 / (2 k_r), is added to it.
  KOKKOS_FORCEINLINE_FUNCTION Vec3 torque(const ContactKinematics& c, double f_n, double k_n, double effective_radius,
                                          Vec3& spring, double dt, bool advance, ContactDissipation& dissipated) const {
    if (kind == RollingLawKind::epsd)
      return spring_dashpot(c, f_n, k_n, effective_radius, spring, dt, advance, dissipated);
    Vec3 out;
    const double spin = kmath::sqrt(dot(c.relative_spin, c.relative_spin));
    if (spin > 0) {
      const double limit = kmath::min(friction * effective_radius * kmath::fabs(f_n), c.rolling_inertia() * spin / dt);
      out = (-limit / spin) * c.relative_spin;
    }
    if (dissipated.on) dissipated.rolling += -dot(out, c.relative_spin) * dt;
    return out;
  }

 private:
  KOKKOS_INLINE_FUNCTION Vec3 spring_dashpot(const ContactKinematics& c, double f_n, double k_n,
                                             double effective_radius, Vec3& spring, double dt, bool advance,
                                             ContactDissipation& dissipated) const {
    const Vec3 n = c.normal;
    const Vec3 w_r = c.relative_spin - dot(c.relative_spin, n) * n;
    const double k_r = stiffness_factor * k_n * effective_radius * effective_radius;
    Vec3 m = detail::turned_into_plane(spring, n);
    if (advance) m = m - (k_r * dt) * w_r;
    const double cap = friction * effective_radius * kmath::fabs(f_n);
    // Fully mobilised, the spring stays at its limit, without damping.
    const Vec3 torque = detail::capped_spring_dashpot(
        m, m, [&] { return 2 * damping_ratio * kmath::sqrt(3.5 * c.rolling_inertia() * k_r); }, w_r, cap);
    if (dissipated.on && k_r > 0)
      dissipated.rolling += -dot(torque, w_r) * dt - (dot(m, m) - dot(spring, spring)) / (2 * k_r);
    if (advance) spring = m;
    return torque;
  }
};

}  // namespace millfire
