#pragma once
// Eq. (1) of the paper: F_i = (k_n d + g_n dd) n, with overlap d and overlap rate dd.
// A pair law holds either raw constants (k_n, g_n) or constants per unit reduced mass
// (from restitution e and contact duration t_c: k_n = m* w0^2, g_n = 2 beta m* w0),
// so that the (e, t_c) form follows each pair's reduced mass (docs/model.md section 4).
// Or Hertz's law, F = (4/3) E* s d + c sqrt(2 E* s m*) dd with s = sqrt(R* d), from the
// effective modulus E* of the two materials and the restitution (c = 2 sqrt(5/6) |beta(e)|).
#include <Kokkos_Core.hpp>
#include <cstdint>

#include "kernel_math.hpp"

namespace millfire {

struct PairLaw {
  double stiffness = 0;           // k_n, N/m (raw form)
  double damping = 0;             // g_n, kg/s (raw form)
  double stiffness_per_mass = 0;  // w0^2, 1/s^2 ((e, t_c) form)
  double damping_per_mass = 0;    // 2 beta w0, 1/s ((e, t_c) form)
  double hertz_stiffness = 0;     // (4/3) E*, Pa (Hertz; > 0 selects it)
  double hertz_damping = 0;       // c sqrt(2 E*), sqrt(Pa) (Hertz)
  // Tangential force and rolling resistance (kernels/tangential_law.hpp); friction = 0 and
  // rolling_friction = 0 leave the contact frictionless, Eq. (1) alone.
  double friction = 0;                    // Coulomb coefficient mu
  double tangential_stiffness_ratio = 0;  // k_t / k_n (linear laws)
  double tangential_damping_ratio = 0;    // g_t / g_n (linear laws)
  double mindlin_stiffness = 0;           // 8 G*, Pa (Hertz: k_t = 8 G* sqrt(R* d))
  double mindlin_damping = 0;             // c sqrt(8 G*), sqrt(Pa) (Hertz)
  double rolling_friction = 0;            // mu_r: rolling torque mu_r R* F_n (constant, type A), or its limit
  double rolling_stiffness_factor = 0;    // EPSD: 2.25 mu_r^2 (k_r = 2.25 mu_r^2 k_n R*^2); 0: constant torque
  double rolling_damping_ratio = 0;       // EPSD: eta_r (C_r = 2 eta_r sqrt(I_r k_r))

  KOKKOS_INLINE_FUNCTION double k_n(double reduced_mass) const { return stiffness + reduced_mass * stiffness_per_mass; }
  KOKKOS_INLINE_FUNCTION double g_n(double reduced_mass) const { return damping + reduced_mass * damping_per_mass; }
};

enum class PairType : int { ball_vial = 0, particle_vial, ball_particle, particle_particle, ball_ball, count };

// Balls of other materials than ball[0]'s (Hertz's law takes E* and G* from both bodies):
// the laws tell apart up to max_ball_materials materials among the first max_mixed_balls
// balls (the config refuses more where it matters).
inline constexpr int max_ball_materials = 3;
inline constexpr int max_mixed_balls = 16;
// A ball pair type's law for balls of other materials is a variant kept beyond the five
// pair types (ContactLaws::for_ball): per extra material m = 1, 2, its ball_vial and
// ball_particle laws; then ball_ball for each pair of materials but (0, 0).
inline constexpr int ball_law_variants =
    2 * (max_ball_materials - 1) + max_ball_materials * (max_ball_materials + 1) / 2 - 1;
inline constexpr int law_slots = static_cast<int>(PairType::count) + ball_law_variants;

// The laws a force kernel is compiled for: the linear law alone (Eq. (1) everywhere, the
// paper's case: no test of the law inside the contact loops), or any.
enum class LawSet { linear, any };

struct ContactLaws {
  bool clamp_attraction = true;  // a dashpot must not pull surfaces together
  // Material of each ball among those of the balls, 0 = ball[0]'s (balls from
  // max_mixed_balls on have material 0).
  std::uint8_t ball_material[max_mixed_balls] = {};
  // The five pair types' laws (for the balls: those of ball[0]'s material), then the ball
  // pair types' variants for balls of other materials. (After the flags: the kernels read
  // the clamp beside the first laws.)
  PairLaw law[law_slots];

  KOKKOS_INLINE_FUNCTION const PairLaw& operator[](PairType t) const { return law[static_cast<int>(t)]; }
  KOKKOS_INLINE_FUNCTION PairLaw& operator[](PairType t) { return law[static_cast<int>(t)]; }

  // The law of ball b's contacts of type t (ball_vial or ball_particle): t itself, or the
  // variant for b's material. The result names a slot of `law`, beyond PairType::count for
  // a variant. Kernels compiled for linear laws alone take t: only Hertz's law depends on
  // the materials (contact_laws_from makes the linear variants copies).
  template <LawSet Laws = LawSet::any>
  KOKKOS_INLINE_FUNCTION PairType for_ball(PairType t, int b) const {
    if (Laws == LawSet::linear) return t;
    return ball_slot(t, material_of(b));
  }
  // The law of type t (ball_vial or ball_particle) for a ball of material m.
  KOKKOS_INLINE_FUNCTION static PairType ball_slot(PairType t, int m) {
    if (m == 0) return t;
    return static_cast<PairType>(static_cast<int>(PairType::count) + 2 * (m - 1) + (t == PairType::ball_particle));
  }
  // The law of the contact between balls b and o.
  template <LawSet Laws = LawSet::any>
  KOKKOS_INLINE_FUNCTION PairType for_balls(int b, int o) const {
    if (Laws == LawSet::linear) return PairType::ball_ball;
    return ball_pair_slot(material_of(b), material_of(o));
  }
  // The ball_ball law between materials m1 and m2.
  KOKKOS_INLINE_FUNCTION static PairType ball_pair_slot(int m1, int m2) {
    const int lo = m1 < m2 ? m1 : m2, hi = m1 < m2 ? m2 : m1;
    if (hi == 0) return PairType::ball_ball;
    // (lo, hi) with lo <= hi counted row by row, (0, 0) left out.
    const int pair = lo * max_ball_materials - lo * (lo - 1) / 2 + (hi - lo) - 1;
    return static_cast<PairType>(static_cast<int>(PairType::count) + 2 * (max_ball_materials - 1) + pair);
  }
  KOKKOS_INLINE_FUNCTION int material_of(int b) const { return b < max_mixed_balls ? ball_material[b] : 0; }

  // Magnitude of the normal force along n (positive = repulsive). effective_radius() gives
  // the contact's R*, which only Hertz's law needs (it costs a division).
  template <LawSet Laws = LawSet::any, class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double normal_force(PairType t, double reduced_mass, double overlap, double overlap_rate,
                                             const EffectiveRadius& effective_radius) const {
    double s = 0;
    return normal_force<Laws>(t, reduced_mass, overlap, overlap_rate, effective_radius, s);
  }
  // The same, also giving Hertz's s = sqrt(R* d) (0 for a linear law), which Mindlin's
  // tangential stiffness takes.
  template <LawSet Laws = LawSet::any, class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double normal_force(PairType t, double reduced_mass, double overlap, double overlap_rate,
                                             const EffectiveRadius& effective_radius, double& s) const {
    const PairLaw& p = (*this)[t];
    double f;
    if (Laws == LawSet::any && p.hertz_stiffness > 0) {
      s = kmath::sqrt(effective_radius() * overlap);
      f = p.hertz_stiffness * s * overlap + p.hertz_damping * kmath::sqrt(s * reduced_mass) * overlap_rate;
    } else {
      f = p.k_n(reduced_mass) * overlap + p.g_n(reduced_mass) * overlap_rate;
    }
    return (clamp_attraction && f < 0) ? 0.0 : f;
  }
  bool all_linear() const {
    for (const PairLaw& p : law)
      if (p.hertz_stiffness > 0) return false;
    return true;
  }
  // Whether some pair type has friction or rolling resistance: the bodies then rotate and
  // the contacts keep a tangential history (kernels/contact_history.hpp).
  bool frictional() const {
    for (const PairLaw& p : law)
      if (p.friction > 0 || p.rolling_friction > 0) return true;
    return false;
  }
  // Whether some pair type's rolling resistance is a spring (EPSD): the contacts then keep
  // a rolling spring beside the tangential one.
  bool rolling_springs() const {
    for (const PairLaw& p : law)
      if (p.rolling_friction > 0 && p.rolling_stiffness_factor > 0) return true;
    return false;
  }
  // The elastic energy stored at overlap d: 1/2 k_n d^2, or (2/5) (4/3) E* s d^2 (Hertz).
  template <class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double elastic_energy(PairType t, double reduced_mass, double overlap,
                                               const EffectiveRadius& effective_radius) const {
    const PairLaw& p = (*this)[t];
    if (p.hertz_stiffness > 0)
      return 0.4 * p.hertz_stiffness * kmath::sqrt(effective_radius() * overlap) * overlap * overlap;
    return 0.5 * p.k_n(reduced_mass) * overlap * overlap;
  }
};

KOKKOS_INLINE_FUNCTION double reduced_mass(double m1, double m2) { return m1 * m2 / (m1 + m2); }

}  // namespace millfire
