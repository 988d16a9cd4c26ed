#pragma once
// The normal half of a contact law (docs/model.md section 4): the force along the normal at
// overlap d > 0 and overlap rate dd, the elastic energy stored at d, and the secant
// stiffness F_elastic / d that the tangential and rolling springs scale with.
//   linear  Eq. (1) of the paper, F = k_n d + g_n dd, from raw constants (k_n, g_n) or from
//           constants per unit reduced mass (restitution e and duration t_c: k_n = m* w0^2,
//           g_n = 2 beta m* w0), so that the (e, t_c) form follows each pair's reduced mass
//   hertz   F = (4/3) E* s d + c sqrt(2 E* s m*) dd with s = sqrt(R* d), from the effective
//           modulus E* of the two materials and the restitution (c = 2 sqrt(5/6) |beta(e)|)
// A law holds both forms' constants and its kind; NormalLaw::visit gives the kernels the
// one the kind names.
#include <Kokkos_Core.hpp>
#include <cstdint>

#include "kernel_math.hpp"

namespace millfire {

enum class NormalLawKind : std::uint8_t { linear, hertz };

// The laws a force kernel is compiled for: the linear law alone (Eq. (1) everywhere, the
// paper's case: no test of the kind inside the contact loops), or any.
enum class LawSet { linear, any };

// The force along n before any clamp, in its two parts: the spring's and the dashpot's.
struct NormalForceParts {
  double elastic = 0, damping = 0;
  KOKKOS_INLINE_FUNCTION double total() const { return elastic + damping; }
};

struct LinearNormalLaw {
  double stiffness = 0;           // k_n, N/m (raw form)
  double damping = 0;             // g_n, kg/s (raw form)
  double stiffness_per_mass = 0;  // w0^2, 1/s^2 ((e, t_c) form)
  double damping_per_mass = 0;    // 2 beta w0, 1/s ((e, t_c) form)

  KOKKOS_INLINE_FUNCTION double k_n(double reduced_mass) const { return stiffness + reduced_mass * stiffness_per_mass; }
  KOKKOS_INLINE_FUNCTION double g_n(double reduced_mass) const { return damping + reduced_mass * damping_per_mass; }
  // The force along n (positive = repulsive), before any clamp.
  KOKKOS_INLINE_FUNCTION double force(double reduced_mass, double overlap, double overlap_rate) const {
    return parts(reduced_mass, overlap, overlap_rate).total();
  }
  KOKKOS_INLINE_FUNCTION NormalForceParts parts(double reduced_mass, double overlap, double overlap_rate) const {
    return {k_n(reduced_mass) * overlap, g_n(reduced_mass) * overlap_rate};
  }
  KOKKOS_INLINE_FUNCTION double secant_stiffness(double reduced_mass) const { return k_n(reduced_mass); }
  KOKKOS_INLINE_FUNCTION double elastic_energy(double reduced_mass, double overlap) const {
    return 0.5 * k_n(reduced_mass) * overlap * overlap;
  }
};

struct HertzNormalLaw {
  double stiffness = 0;  // (4/3) E*, Pa
  double damping = 0;    // c sqrt(2 E*), sqrt(Pa)

  // s = sqrt(R* d), the square root of the contact's area over pi.
  KOKKOS_INLINE_FUNCTION static double contact_radius(double effective_radius, double overlap) {
    return kmath::sqrt(effective_radius * overlap);
  }
  KOKKOS_INLINE_FUNCTION double force(double reduced_mass, double overlap, double overlap_rate, double s) const {
    return parts(reduced_mass, overlap, overlap_rate, s).total();
  }
  KOKKOS_INLINE_FUNCTION NormalForceParts parts(double reduced_mass, double overlap, double overlap_rate,
                                                double s) const {
    return {stiffness * s * overlap, damping * kmath::sqrt(s * reduced_mass) * overlap_rate};
  }
  KOKKOS_INLINE_FUNCTION double secant_stiffness(double s) const { return stiffness * s; }
  // (2/5) (4/3) E* s d^2: the integral of the elastic force over the overlap.
  KOKKOS_INLINE_FUNCTION double elastic_energy(double overlap, double s) const {
    return 0.4 * stiffness * s * overlap * overlap;
  }
};

struct NormalLaw {
  NormalLawKind kind = NormalLawKind::linear;
  LinearNormalLaw linear;
  HertzNormalLaw hertz;

  // The elastic-plus-dashpot force along n (positive = repulsive), before any clamp, and
  // Hertz's s = sqrt(R* d) in `s` (0 for the linear law). effective_radius() gives R*,
  // which only Hertz's law needs (it costs a division).
  template <LawSet Laws, class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double force(double reduced_mass, double overlap, double overlap_rate,
                                      const EffectiveRadius& effective_radius, double& s) const {
    return parts<Laws>(reduced_mass, overlap, overlap_rate, effective_radius, s).total();
  }
  // The same force in its spring's and its dashpot's parts.
  template <LawSet Laws, class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION NormalForceParts parts(double reduced_mass, double overlap, double overlap_rate,
                                                const EffectiveRadius& effective_radius, double& s) const {
    if (Laws == LawSet::any && kind == NormalLawKind::hertz) {
      s = HertzNormalLaw::contact_radius(effective_radius(), overlap);
      return hertz.parts(reduced_mass, overlap, overlap_rate, s);
    }
    return linear.parts(reduced_mass, overlap, overlap_rate);
  }
  // The secant stiffness at the s that force() gave.
  template <LawSet Laws>
  KOKKOS_INLINE_FUNCTION double secant_stiffness(double reduced_mass, double s) const {
    if (Laws == LawSet::any && kind == NormalLawKind::hertz) return hertz.secant_stiffness(s);
    return linear.secant_stiffness(reduced_mass);
  }
  template <class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double elastic_energy(double reduced_mass, double overlap,
                                               const EffectiveRadius& effective_radius) const {
    if (kind == NormalLawKind::hertz)
      return hertz.elastic_energy(overlap, HertzNormalLaw::contact_radius(effective_radius(), overlap));
    return linear.elastic_energy(reduced_mass, overlap);
  }
};

}  // namespace millfire
