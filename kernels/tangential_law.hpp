#pragma once
// The tangential half of a contact law (docs/model.md section 4, "Friction and rotation"):
//   v_c  = v_1 - v_2 - (a_1 w_1 + a_2 w_2) x n        slip velocity at the contact point
//   v_t  = v_c - (v_c . n) n
//   xi   <- xi turned into the current tangent plane (its length kept), + v_t dt
//   F_t  = -k_t xi - g_t v_t while the spring's force k_t |xi| stays below mu |F_n| (stick,
//          F_t itself capped at mu |F_n|); beyond, the spring is shortened to k_t |xi| = mu |F_n|
//          and F_t = -k_t xi (gross slip: the dashpot does not add to Coulomb's force, and
//          the spring never points along the slip, however fast k_t changes)
// with, by the law's kind,
//   cundall_strack  k_t = kappa k_n(m*), g_t = gamma g_n(m*) (beside the linear normal law)
//   mindlin         k_t = 8 G* s, g_t = c sqrt(k_t m*), s = sqrt(R* d) (beside Hertz's)
// and none: no tangential force (mu = 0, the paper's model). The force's torque on body k is
// -a_k n x F_t (both bodies alike).
#include <Kokkos_Core.hpp>
#include <cstdint>

#include "contact_kinematics.hpp"
#include "dissipation.hpp"
#include "normal_law.hpp"

namespace millfire {

enum class TangentialLawKind : std::uint8_t { none, cundall_strack, mindlin };

struct CundallStrackLaw {
  double stiffness_ratio = 0;  // kappa = k_t / k_n
  double damping_ratio = 0;    // gamma = g_t / g_n
};

struct MindlinLaw {
  double stiffness = 0;  // 8 G*, Pa
  double damping = 0;    // c sqrt(8 G*), sqrt(Pa)
};

struct TangentialLaw {
  TangentialLawKind kind = TangentialLawKind::none;
  double friction = 0;  // Coulomb coefficient mu
  CundallStrackLaw cundall_strack;
  MindlinLaw mindlin;

  // F_t on body 1 at a contact whose normal law gave f_n (and Hertz's s), with the spring
  // xi carried to the end of the step. With `advance` false (a force evaluation outside a
  // step), xi is read but neither stretched nor stored. Not for kind none.
  // With `dissipated` on (a step), the energy the force takes from the bodies less what the
  // spring stores, -F_t . v_t dt - k_t (|xi'|^2 - |xi|^2) / 2, is added to it.
  template <LawSet Laws>
  KOKKOS_FORCEINLINE_FUNCTION Vec3 force(const NormalLaw& normal, double m_star, double s, double f_n,
                                         const ContactKinematics& c, Vec3& xi, double dt, bool advance,
                                         ContactDissipation& dissipated) const {
    const Vec3 n = c.normal;
    const Vec3 v_c = c.relative_velocity - cross(c.arm_spin, n);
    const Vec3 v_t = v_c - dot(v_c, n) * n;
    double k_t, g_t;
    if (Laws == LawSet::any && kind == TangentialLawKind::mindlin) {
      k_t = mindlin.stiffness * s;
      g_t = mindlin.damping * kmath::sqrt(s * m_star);
    } else {
      k_t = cundall_strack.stiffness_ratio * normal.linear.k_n(m_star);
      g_t = cundall_strack.damping_ratio * normal.linear.g_n(m_star);
    }
    Vec3 x = detail::turned_into_plane(xi, n);
    if (advance) x = x + dt * v_t;
    const double cap = friction * kmath::fabs(f_n);  // |F_n|: the unclamped law's dashpot may pull
    const Vec3 f_t = detail::capped_spring_dashpot((-k_t) * x, x, [=] { return g_t; }, v_t, cap);
    // (Turned into the plane, the spring keeps its length: |xi| is the length before the
    // step's stretch.)
    if (dissipated.on) dissipated.tangential += -dot(f_t, v_t) * dt - 0.5 * k_t * (dot(x, x) - dot(xi, xi));
    if (advance) xi = x;
    return f_t;
  }
};

}  // namespace millfire
