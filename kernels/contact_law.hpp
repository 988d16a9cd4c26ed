#pragma once
// Eq. (1) of the paper: F_i = (k_n d + g_n dd) n, with overlap d and overlap rate dd.
// A pair law holds either raw constants (k_n, g_n) or constants per unit reduced mass
// (from restitution e and contact duration t_c: k_n = m* w0^2, g_n = 2 beta m* w0),
// so that the (e, t_c) form follows each pair's reduced mass (docs/model.md section 4).
#include <Kokkos_Core.hpp>

namespace millfire {

struct PairLaw {
  double stiffness = 0;           // k_n, N/m (raw form)
  double damping = 0;             // g_n, kg/s (raw form)
  double stiffness_per_mass = 0;  // w0^2, 1/s^2 ((e, t_c) form)
  double damping_per_mass = 0;    // 2 beta w0, 1/s ((e, t_c) form)

  KOKKOS_INLINE_FUNCTION double k_n(double reduced_mass) const {
    return stiffness + reduced_mass * stiffness_per_mass;
  }
  KOKKOS_INLINE_FUNCTION double g_n(double reduced_mass) const {
    return damping + reduced_mass * damping_per_mass;
  }
};

enum class PairType : int { ball_vial = 0, particle_vial, ball_particle, particle_particle, ball_ball, count };

struct ContactLaws {
  PairLaw law[static_cast<int>(PairType::count)];
  bool clamp_attraction = true;  // a dashpot must not pull surfaces together

  KOKKOS_INLINE_FUNCTION const PairLaw& operator[](PairType t) const { return law[static_cast<int>(t)]; }
  KOKKOS_INLINE_FUNCTION PairLaw& operator[](PairType t) { return law[static_cast<int>(t)]; }

  // Magnitude of the normal force along n (positive = repulsive).
  KOKKOS_INLINE_FUNCTION double normal_force(PairType t, double reduced_mass, double overlap,
                                             double overlap_rate) const {
    const PairLaw& p = (*this)[t];
    const double f = p.k_n(reduced_mass) * overlap + p.g_n(reduced_mass) * overlap_rate;
    return (clamp_attraction && f < 0) ? 0.0 : f;
  }
};

KOKKOS_INLINE_FUNCTION double reduced_mass(double m1, double m2) { return m1 * m2 / (m1 + m2); }

}  // namespace millfire
