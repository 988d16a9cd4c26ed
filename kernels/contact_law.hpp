#pragma once
// A contact law per pair type (docs/model.md section 4): a normal law (linear or Hertz's,
// kernels/normal_law.hpp), a tangential law (none, Cundall-Strack or Mindlin's,
// kernels/tangential_law.hpp), a rolling resistance (none, constant or EPSD,
// kernels/rolling_law.hpp) and a cohesion (none or SJKR, kernels/cohesion_law.hpp), each a
// type with its kind. ContactLaws holds the law of every
// pair type, with variants for balls of other materials.
#include <Kokkos_Core.hpp>
#include <cstdint>

#include "cohesion_law.hpp"
#include "dissipation.hpp"
#include "kernel_math.hpp"
#include "normal_law.hpp"
#include "pair_type.hpp"
#include "rolling_law.hpp"
#include "tangential_law.hpp"

namespace millfire {

struct PairLaw {
  NormalLaw normal;
  TangentialLaw tangential;
  RollingLaw rolling;
  CohesionLaw cohesion;

  // The linear normal law's constants for a pair of reduced mass m*.
  KOKKOS_INLINE_FUNCTION double k_n(double reduced_mass) const { return normal.linear.k_n(reduced_mass); }
  KOKKOS_INLINE_FUNCTION double g_n(double reduced_mass) const { return normal.linear.g_n(reduced_mass); }
  // Whether the contact has friction or rolling resistance: its bodies then rotate.
  KOKKOS_INLINE_FUNCTION bool frictional() const {
    return tangential.kind != TangentialLawKind::none || rolling.kind != RollingLawKind::none;
  }
};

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
inline constexpr int law_slots = pair_type_count + ball_law_variants;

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
    return static_cast<PairType>(pair_type_count + 2 * (m - 1) + (t == PairType::ball_particle));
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
    return static_cast<PairType>(pair_type_count + 2 * (max_ball_materials - 1) + pair);
  }
  KOKKOS_INLINE_FUNCTION int material_of(int b) const { return b < max_mixed_balls ? ball_material[b] : 0; }

  // Magnitude of the normal force along n (positive = repulsive), clamped at 0 where the
  // laws say so. effective_radius() gives the contact's R*, which only Hertz's law needs
  // (it costs a division).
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
    ContactDissipation none;
    return normal_force<Laws>(t, reduced_mass, overlap, overlap_rate, effective_radius, s, none);
  }
  // The same, with the power it dissipates, (F - F_elastic) dd/dt (kernels/dissipation.hpp),
  // added to `dissipated` while it is on. F - F_elastic is taken as F - (F_elastic +
  // F_dashpot) + F_dashpot: the spring's product then feeds the force alone, and the force
  // rounds as it does without the accounting.
  template <LawSet Laws, class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double normal_force(PairType t, double reduced_mass, double overlap, double overlap_rate,
                                             const EffectiveRadius& effective_radius, double& s,
                                             ContactDissipation& dissipated) const {
    const NormalForceParts parts =
        (*this)[t].normal.template parts<Laws>(reduced_mass, overlap, overlap_rate, effective_radius, s);
    const double f = parts.total();
    const double out = (clamp_attraction && f < 0) ? 0.0 : f;
    dissipated.add_normal_power((out - f + parts.damping) * overlap_rate);
    return out;
  }
  // The elastic energy stored at overlap d.
  template <class EffectiveRadius>
  KOKKOS_INLINE_FUNCTION double elastic_energy(PairType t, double reduced_mass, double overlap,
                                               const EffectiveRadius& effective_radius) const {
    return (*this)[t].normal.elastic_energy(reduced_mass, overlap, effective_radius);
  }

  // Whether every law is Eq. (1) alone, without cohesion: the kernels for LawSet::linear.
  bool all_linear() const {
    for (const PairLaw& p : law)
      if (p.normal.kind != NormalLawKind::linear || p.cohesion.on()) return false;
    return true;
  }
  // The cohesive attraction of a contact of type t at overlap d (0 without cohesion):
  // subtracted from the normal force after its clamp. Kernels for linear laws alone have none.
  template <LawSet Laws, class Shape>
  KOKKOS_INLINE_FUNCTION double cohesion_force(PairType t, double overlap, const Shape& shape) const {
    if (Laws == LawSet::linear || !(*this)[t].cohesion.on()) return 0;
    return (*this)[t].cohesion.force(shape.area(overlap));
  }
  // Whether some pair type has friction or rolling resistance: the bodies then rotate and
  // the contacts keep a tangential history (kernels/contact_history.hpp).
  bool frictional() const {
    for (const PairLaw& p : law)
      if (p.frictional()) return true;
    return false;
  }
  // Whether some pair type's rolling resistance is a spring (EPSD): the contacts then keep
  // a rolling spring beside the tangential one.
  bool rolling_springs() const {
    for (const PairLaw& p : law)
      if (p.rolling.kind == RollingLawKind::epsd) return true;
    return false;
  }
};

KOKKOS_INLINE_FUNCTION double reduced_mass(double m1, double m2) { return m1 * m2 / (m1 + m2); }

}  // namespace millfire
