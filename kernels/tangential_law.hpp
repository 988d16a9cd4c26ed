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
// never more than stops that spin within the step. The tangential force's torque on body
// k is -a_k n x F_t (both bodies alike); the rolling torque acts on body 1, minus it on 2.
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
  Vec3 relative_velocity;  // v_1 - v_2, of the centres
  Vec3 arm_spin;           // a_1 w_1 + a_2 w_2 (a wall: a_1 w_1)
  Vec3 relative_spin;      // w_1 - w_2
  double inertia_1, inertia_2;  // the bodies' moments of inertia (a wall: inertia_2 = 0)
  // I_1 I_2 / (I_1 + I_2), I_1 against a wall: what the rolling torque's limit takes.
  KOKKOS_INLINE_FUNCTION double rolling_inertia() const {
    return inertia_2 > 0 ? inertia_1 * inertia_2 / (inertia_1 + inertia_2) : inertia_1;
  }
};

// The force of one contact with overlap d > 0, and its tangential displacement `xi` carried
// to the end of the step. With `advance` false (a force evaluation outside a step), the
// spring is read but neither stretched nor stored.
template <LawSet Laws, class EffectiveRadius>
KOKKOS_INLINE_FUNCTION FrictionalForce frictional_contact(const ContactLaws& laws, PairType type, double m_star,
                                                          double overlap, const ContactKinematics& c,
                                                          const EffectiveRadius& effective_radius, Vec3& xi, double dt,
                                                          bool advance) {
  const PairLaw& p = laws[type];
  const Vec3 n = c.normal;
  double s = 0;
  const double f_n =
      laws.normal_force<Laws>(type, m_star, overlap, -dot(c.relative_velocity, n), effective_radius, s);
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
    // Turned: the part along n taken out, the length restored. The normal turns by a tiny
    // angle in a step, so with c = (xi . n)^2 / |xi|^2 the factor 1 / sqrt(1 - c) is
    // 1 + c/2 to within c^2 (below 1e-16 for any contact that lasts several steps).
    Vec3 x = xi;
    const double length_sq = dot(x, x);
    if (length_sq > 0) {
      const double along = dot(x, n);
      x = (1 + 0.5 * along * along / length_sq) * (x - along * n);
    }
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
  if (p.rolling_friction > 0) {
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
