#pragma once
// A contact with friction (docs/model.md section 4, "Friction and rotation"): the normal
// law of kernels/contact_law.hpp, plus
//   v_c  = v_1 - v_2 - (a_1 w_1 + a_2 w_2) x n        slip velocity at the contact point
//   v_t  = v_c - (v_c . n) n
//   xi   <- xi turned into the current tangent plane (its length kept), + v_t dt
//   F_t  = -k_t xi - g_t v_t while the spring's force k_t |xi| stays below mu |F_n| (stick,
//          F_t itself capped at mu |F_n|); beyond, the spring is shortened to k_t |xi| = mu |F_n|
//          and F_t = -k_t xi (gross slip: the dashpot does not add to Coulomb's force, and
//          the spring never points along the slip, however fast k_t changes)
// with k_t = kappa k_n(m*), g_t = gamma g_n(m*) for a linear law (Cundall and Strack), or
// Mindlin's k_t = 8 G* s, g_t = c sqrt(k_t m*) with s = sqrt(R* d) for Hertz's law; and a
// rolling torque of at most mu_r R* F_n against the relative spin w_1 - w_2 (type A),
// never more than stops that spin within the step; or Ai et al.'s elastic-plastic
// spring-dashpot (EPSD), against the relative rolling w_r = w_rel - (w_rel . n) n:
//   M_k  <- M_k turned into the tangent plane, - k_r w_r dt,  k_r = 2.25 mu_r^2 k_n R*^2
//   M    = M_k - C_r w_r while |M_k| <= mu_r R* |F_n| (C_r = 2 eta_r sqrt(I_r k_r), M capped
//          at mu_r R* |F_n| too); beyond, M_k is shortened to that limit and M = M_k
// with k_n the normal law's secant stiffness F_elastic / d and I_r the bodies' moments of
// inertia about the contact point combined (I + m a^2 = 7/2 I each). The tangential
// force's torque on body k is -a_k n x F_t (both bodies alike); the rolling torque acts
// on body 1, minus it on 2.
#include "contact_law.hpp"
#include "vec3.hpp"

namespace millfire {

struct FrictionalForce {
  Vec3 force;           // on body 1: F_n n + F_t
  Vec3 n_cross_ft;      // n x F_t
  Vec3 rolling_torque;  // on body 1
};

// The bodies' motion at a contact: n points from body 2 to body 1.
struct ContactKinematics {
  Vec3 normal;
  Vec3 relative_velocity;       // v_1 - v_2, of the centres
  Vec3 arm_spin;                // a_1 w_1 + a_2 w_2 (a wall: a_1 w_1)
  Vec3 relative_spin;           // w_1 - w_2
  double inertia_1, inertia_2;  // the bodies' moments of inertia (a wall: inertia_2 = 0)
  // I_1 I_2 / (I_1 + I_2), I_1 against a wall: what the rolling torque's limit takes.
  KOKKOS_INLINE_FUNCTION double rolling_inertia() const {
    return inertia_2 > 0 ? inertia_1 * inertia_2 / (inertia_1 + inertia_2) : inertia_1;
  }
};

namespace detail {
// A spring kept in the tangent plane as the normal turns: the part along n taken out, the
// length restored. The normal turns by a tiny angle in a step, so with c = (x . n)^2 / |x|^2
// the factor 1 / sqrt(1 - c) is 1 + c/2 to within c^2 (below 1e-16 for any contact that
// lasts several steps).
KOKKOS_FORCEINLINE_FUNCTION Vec3 turned_into_plane(Vec3 x, Vec3 n) {
  const double length_sq = dot(x, x);
  if (length_sq > 0) {
    const double along = dot(x, n);
    x = (1 + 0.5 * along * along / length_sq) * (x - along * n);
  }
  return x;
}

// The EPSD rolling torque on body 1 with its spring torque `spring` (stored back with
// `advance`); k_n the normal law's secant stiffness.
KOKKOS_INLINE_FUNCTION Vec3 spring_dashpot_rolling_torque(const PairLaw& p, const ContactKinematics& c, double f_n,
                                                          double k_n, double effective_radius, Vec3& spring, double dt,
                                                          bool advance) {
  const Vec3 n = c.normal;
  const Vec3 w_r = c.relative_spin - dot(c.relative_spin, n) * n;
  const double k_r = p.rolling_stiffness_factor * k_n * effective_radius * effective_radius;
  Vec3 m = turned_into_plane(spring, n);
  if (advance) m = m - (k_r * dt) * w_r;
  const double cap = p.rolling_friction * effective_radius * kmath::fabs(f_n);
  const double m_sq = dot(m, m);
  Vec3 torque;
  if (m_sq > cap * cap) {  // fully mobilised: the spring at its limit, no damping
    m = (cap / kmath::sqrt(m_sq)) * m;
    torque = m;
  } else {
    const double damping = 2 * p.rolling_damping_ratio * kmath::sqrt(3.5 * c.rolling_inertia() * k_r);
    torque = m - damping * w_r;
    const double torque_sq = dot(torque, torque);
    if (torque_sq > cap * cap) torque = (cap / kmath::sqrt(torque_sq)) * torque;
  }
  if (advance) spring = m;
  return torque;
}
}  // namespace detail

// The force of one contact with overlap d > 0, its tangential displacement `xi` and its
// rolling spring's torque `rolling` (EPSD) carried to the end of the step. With `advance`
// false (a force evaluation outside a step), the springs are read but neither stretched
// nor stored.
template <LawSet Laws, class EffectiveRadius>
KOKKOS_INLINE_FUNCTION FrictionalForce frictional_contact(const ContactLaws& laws, PairType type, double m_star,
                                                          double overlap, const ContactKinematics& c,
                                                          const EffectiveRadius& effective_radius, Vec3& xi,
                                                          Vec3& rolling, double dt, bool advance) {
  const PairLaw& p = laws[type];
  const Vec3 n = c.normal;
  double s = 0;
  const double f_n = laws.normal_force<Laws>(type, m_star, overlap, -dot(c.relative_velocity, n), effective_radius, s);
  FrictionalForce out;
  out.force = f_n * n;
  if (p.friction > 0) {
    const Vec3 v_c = c.relative_velocity - cross(c.arm_spin, n);
    const Vec3 v_t = v_c - dot(v_c, n) * n;
    double k_t, g_t;
    if (Laws == LawSet::any && p.hertz_stiffness > 0) {
      k_t = p.mindlin_stiffness * s;
      g_t = p.mindlin_damping * kmath::sqrt(s * m_star);
    } else {
      k_t = p.tangential_stiffness_ratio * p.k_n(m_star);
      g_t = p.tangential_damping_ratio * p.g_n(m_star);
    }
    Vec3 x = detail::turned_into_plane(xi, n);
    if (advance) x = x + dt * v_t;
    const double cap = p.friction * kmath::fabs(f_n);  // |F_n|: the unclamped law's dashpot may pull
    const Vec3 spring = (-k_t) * x;
    const double spring_sq = dot(spring, spring);
    Vec3 f_t;
    if (spring_sq > cap * cap) {  // sliding
      const double scale = cap / kmath::sqrt(spring_sq);
      x = scale * x;
      f_t = scale * spring;
    } else {
      f_t = spring - g_t * v_t;
      const double f_t_sq = dot(f_t, f_t);
      if (f_t_sq > cap * cap) f_t = (cap / kmath::sqrt(f_t_sq)) * f_t;
    }
    if (advance) xi = x;
    out.force = out.force + f_t;
    out.n_cross_ft = cross(n, f_t);
  }
  if (p.rolling_friction > 0 && p.rolling_stiffness_factor > 0) {
    const double k_n = (Laws == LawSet::any && p.hertz_stiffness > 0) ? p.hertz_stiffness * s : p.k_n(m_star);
    out.rolling_torque =
        detail::spring_dashpot_rolling_torque(p, c, f_n, k_n, effective_radius(), rolling, dt, advance);
  } else if (p.rolling_friction > 0) {
    const double spin = kmath::sqrt(dot(c.relative_spin, c.relative_spin));
    if (spin > 0) {
      const double torque =
          kmath::min(p.rolling_friction * effective_radius() * kmath::fabs(f_n), c.rolling_inertia() * spin / dt);
      out.rolling_torque = (-torque / spin) * c.relative_spin;
    }
  }
  return out;
}

// The moment of inertia of a solid sphere.
KOKKOS_INLINE_FUNCTION double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

}  // namespace millfire
