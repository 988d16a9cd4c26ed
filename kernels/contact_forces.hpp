#pragma once
// Eq. (1) for every pair type: particle-particle (through the neighbour list),
// particle-vial, ball-particle, ball-vial and ball-ball (docs/model.md sections 3 and 4),
// over each body's contacts in the order of kernels/contact_traversal.hpp.
// Each particle gathers its own force, so no atomics and a fixed summation order:
// the result does not depend on the backend or the number of threads.
#include <Kokkos_Core.hpp>

#include "contact_law.hpp"
#include "contact_traversal.hpp"
#include "dissipation.hpp"
#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "neighbor_list.hpp"
#include "particle_state.hpp"
#include "vial_geometry.hpp"

namespace millfire {

namespace detail {
// Force on body 1 from a contact with overlap d > 0 along n (pointing from 2 to 1);
// shape() gives R* for Hertz's law, shape.area(d) the area for cohesion.
// With `dissipated` on, the contact's dissipation in the step is added to it.
template <LawSet Laws, class Shape>
KOKKOS_INLINE_FUNCTION Vec3 pair_force(const ContactLaws& laws, PairType type, double m_star, double overlap,
                                       Vec3 normal, Vec3 relative_velocity, const Shape& shape,
                                       ContactDissipation& dissipated) {
  const double overlap_rate = -dot(relative_velocity, normal);
  double s = 0;
  const Vec3 f = laws.normal_force<Laws>(type, m_star, overlap, overlap_rate, shape, s, dissipated) * normal;
  if (Laws == LawSet::any && laws[type].cohesion.on())
    return f - laws.cohesion_force<Laws>(type, overlap, shape) * normal;
  return f;
}

// Force on sphere 1 (mass m1) from sphere 2 (m2) at separation d = r1 - r2, in contact:
// |d|^2 = dist_sq < reach^2. The normal d/|d| and the reduced mass m1 m2 / (m1 + m2) share
// one division: with q = 1 / ((m1 + m2) |d|), 1/|d| = (m1 + m2) q and
// m1 m2 / (m1 + m2) = m1 m2 |d| q. reach = a1 + a2, the radii's sum.
template <LawSet Laws>
KOKKOS_INLINE_FUNCTION Vec3 sphere_pair_force(const ContactLaws& laws, PairType type, double m1, double m2, Vec3 d,
                                              double dist_sq, double a1, double a2, double reach,
                                              Vec3 relative_velocity, ContactDissipation& dissipated) {
  const double dist = kmath::sqrt(dist_sq);
  const double total = m1 + m2;
  const double q = 1.0 / (total * dist);
  return pair_force<Laws>(laws, type, m1 * m2 * dist * q, reach - dist, (total * q) * d, relative_velocity,
                          SphereContactShape{a1, a2, reach}, dissipated);
}
template <LawSet Laws>
KOKKOS_INLINE_FUNCTION Vec3 sphere_pair_force(const ContactLaws& laws, PairType type, double m1, double m2, Vec3 d,
                                              double dist_sq, double a1, double a2, double reach,
                                              Vec3 relative_velocity) {
  ContactDissipation none;
  return sphere_pair_force<Laws>(laws, type, m1, m2, d, dist_sq, a1, a2, reach, relative_velocity, none);
}

// Ball b's force on a grain (velocity v, radius a, mass m) at `p` from it, zero where apart
// (the ball gets its negative). The sum it is added to takes the zero too: a force that is
// zero or the contact's keeps the sum's rounding that of the contacts alone.
template <LawSet Laws, class Bodies>
KOKKOS_INLINE_FUNCTION Vec3 ball_on_particle_at(const ContactLaws& laws, const Bodies& balls, int b,
                                                const SpherePair& p, Vec3 v, double a, double m,
                                                ContactDissipation& dissipated) {
  if (!p.touching()) return {};
  return sphere_pair_force<Laws>(laws, laws.for_ball<Laws>(PairType::ball_particle, b), m, balls.mass(b), p.d,
                                 p.dist_sq, a, balls.radius(b), p.reach, v - row(balls.velocity, b), dissipated);
}

// Ball-particle force on the particle at r (the ball gets its negative).
template <LawSet Laws = LawSet::any, class Bodies>
KOKKOS_INLINE_FUNCTION Vec3 ball_on_particle(const ContactLaws& laws, const Bodies& balls, int b, Vec3 r, Vec3 v,
                                             double a, double m, ContactDissipation& dissipated) {
  return ball_on_particle_at<Laws>(laws, balls, b, sphere_pair(r, a, balls, b), v, a, m, dissipated);
}
template <LawSet Laws = LawSet::any, class Bodies>
KOKKOS_INLINE_FUNCTION Vec3 ball_on_particle(const ContactLaws& laws, const Bodies& balls, int b, Vec3 r, Vec3 v,
                                             double a, double m) {
  ContactDissipation none;
  return ball_on_particle<Laws>(laws, balls, b, r, v, a, m, none);
}

// The normal forces on one body (a grain, or ball `self`), summed over its contacts, and
// the body's shares of their dissipation (kernels/dissipation.hpp) when those are on.
template <LawSet Laws, class Bodies>
struct NormalForceSum {
  const ContactModel& model;
  const Bodies& powder;
  const Bodies& balls;
  PairType wall_type;
  int self;  // the ball's index; -1: a grain
  Vec3 v;
  double a, m;
  Vec3 f;
  DissipationShares dissipated;
  bool touched_ball = false;  // a grain's: whether it touches a ball (its stress event)

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    ContactDissipation e = dissipated.contact();
    f = f + pair_force<Laws>(model.laws, wall_type, m, c.overlap, c.normal, v, shape, e);
    if (self < 0)
      dissipated.add_half(GrainPartner::vial, e);
    else
      dissipated.add_half(BallPartner::vial, e);
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p) {
    ContactDissipation e = dissipated.contact();
    f = f + sphere_pair_force<Laws>(model.laws, PairType::particle_particle, m, powder.mass(j), p.d, p.dist_sq, a,
                                    powder.radius(j), p.reach, v - row(powder.velocity, j), e);
    dissipated.add_half(GrainPartner::grain, e);
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    ContactDissipation e = dissipated.contact();
    if (self < 0) {  // a grain adds each ball's force, zero where apart
      touched_ball = touched_ball || p.touching();
      f = f + ball_on_particle_at<Laws>(model.laws, balls, o, p, v, a, m, e);
      dissipated.add_half(GrainPartner::ball, e);
      return;
    }
    if (!p.touching()) return;
    f = f + sphere_pair_force<Laws>(model.laws, model.laws.for_balls<Laws>(self, o), m, balls.mass(o), p.d, p.dist_sq,
                                    a, balls.radius(o), p.reach, v - row(balls.velocity, o), e);
    dissipated.add_half(BallPartner::ball, e);
  }
};
}  // namespace detail

namespace detail {
template <LawSet Laws, class ExecSpace, class MemorySpace>
void powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                   const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                   const DissipationTally<MemorySpace>& tally, bool accounting) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = neighbors.rows();
  const auto dissipated = tally.powder;
  const auto stress = tally.stress;
  const DissipationShares no_shares = tally.shares(accounting);
  Kokkos::parallel_for(
      "millfire::forces::powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) MILLFIRE_INLINED_BODY {
        using namespace detail;
        NormalForceSum<Laws, BodyViews<MemorySpace>> sum{
            model,          powder, balls,    PairType::particle_vial, -1, row(powder.velocity, i), powder.radius(i),
            powder.mass(i), {},     no_shares};
        visit_grain_contacts(model.vial, powder, balls, list, i, sum);
        powder.force(i, 0) = sum.f.x;
        powder.force(i, 1) = sum.f.y;
        powder.force(i, 2) = sum.f.z;
        if (sum.dissipated.on) stress.follow(i, sum.touched_ball, dissipated);
        sum.dissipated.add_to(dissipated, i);
      });
}
}  // namespace detail

// Contact force on every powder particle (compiled without the Hertz branch when every law
// is linear).
// With `accounting` (a step's evaluation) and the tally on, each grain's shares of its
// contacts' dissipation are added to it.
template <class ExecSpace, class MemorySpace>
void compute_powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                           const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                           const DissipationTally<MemorySpace>& tally = {}, bool accounting = false) {
  if (model.laws.all_linear())
    detail::powder_forces<LawSet::linear>(exec, state, neighbors, model, tally, accounting);
  else
    detail::powder_forces<LawSet::any>(exec, state, neighbors, model, tally, accounting);
}

// Scratch for the ball's share of the ball-particle forces: summed per fixed chunk of
// particles, then over chunks in order, so the total is the same run after run and the
// same on every host backend. On the host a chunk is 512 grains (ten at N = 5e3: few work
// items, each a tight loop); on a GPU a work item per 512 grains would leave all but ten
// threads idle, so there the chunks are 32 grains, or as many as keep them at most 4096
// (a block's worth of partial sums for the ball kernel to add up).
template <class MemorySpace>
struct BallReductionBuffer {
  static constexpr bool on_host = Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemorySpace>::accessible;
  static int chunk_for(int particles) {
    if (on_host) return 512;
    const int spread = (particles + 4095) / 4096;
    return spread > 32 ? spread : 32;
  }
  int chunk = 512;
  // (chunk, ball, xyz), and the torque's xyz after them with friction
  // (kernels/frictional_forces.hpp); last, while the dissipation is accounted
  // (kernels/dissipation.hpp), the ball's share of the chunk's dissipation and the count of
  // the chunk's grains touching the ball (a whole number, exact in a double).
  Kokkos::View<double***, Kokkos::LayoutRight, MemorySpace> partial;
  BallReductionBuffer() = default;
  BallReductionBuffer(int particles, int balls, bool with_torque = false)
      : chunk(chunk_for(particles)),
        partial("millfire::forces::ball_partial", (particles + chunk - 1) / chunk, balls, (with_torque ? 6 : 3) + 2) {}
  KOKKOS_INLINE_FUNCTION int share_column() const { return static_cast<int>(partial.extent(2)) - 2; }
  KOKKOS_INLINE_FUNCTION int touching_column() const { return static_cast<int>(partial.extent(2)) - 1; }
  // Chunk c's part of ball b's accounting: its grains' share of their contacts with the ball,
  // and how many of them touch it.
  KOKKOS_INLINE_FUNCTION void store_grain_part(int c, int b, double share, int touching) const {
    partial(c, b, share_column()) = share;
    partial(c, b, touching_column()) = touching;
  }
  // Ball b's parts over the chunks, in chunk order: the shares added to `share`; returns the
  // grains touching the ball.
  KOKKOS_INLINE_FUNCTION int add_grain_parts(int b, double& share) const {
    double touching = 0;
    for (int c = 0; c < static_cast<int>(partial.extent(0)); ++c) {
      share += partial(c, b, share_column());
      touching += partial(c, b, touching_column());
    }
    return static_cast<int>(touching);
  }
};

namespace detail {
template <LawSet Laws, class ExecSpace, class MemorySpace>
void ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                 const BallReductionBuffer<MemorySpace>& buffer, const DissipationTally<MemorySpace>& tally,
                 bool accounting) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto partial = buffer.partial;
  const auto dissipated = tally.balls;
  const DissipationShares no_shares = tally.shares(accounting);
  const int n_powder = powder.size(), n_balls = balls.size();
  const int chunks = static_cast<int>(partial.extent(0));
  const int chunk = buffer.chunk;
  const auto grains_touching = tally.grains_touching;
  if (n_balls == 0) return;
  Kokkos::parallel_for(
      "millfire::forces::ball_powder_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        using namespace detail;
        for (int b = 0; b < n_balls; ++b) {
          Vec3 sum;
          DissipationShares shares = no_shares;
          int touching = 0;
          const int end = kmath::min(n_powder, (c + 1) * chunk);
          for (int i = c * chunk; i < end; ++i) {
            ContactDissipation e = shares.contact();
            const SpherePair p = sphere_pair(row(powder.position, i), powder.radius(i), balls, b);
            sum = sum - ball_on_particle_at<Laws>(model.laws, balls, b, p, row(powder.velocity, i), powder.radius(i),
                                                  powder.mass(i), e);
            shares.add_half(BallPartner::grain, e);
            if (shares.on && p.touching()) ++touching;
          }
          partial(c, b, 0) = sum.x;
          partial(c, b, 1) = sum.y;
          partial(c, b, 2) = sum.z;
          if (shares.on) buffer.store_grain_part(c, b, shares.share[static_cast<int>(BallPartner::grain)], touching);
        }
      });
  Kokkos::parallel_for(
      "millfire::forces::balls", light_policy(exec, n_balls), KOKKOS_LAMBDA(int b) {
        using namespace detail;
        NormalForceSum<Laws, BodyViews<MemorySpace>> sum{model,
                                                         powder,
                                                         balls,
                                                         model.laws.for_ball<Laws>(PairType::ball_vial, b),
                                                         b,
                                                         row(balls.velocity, b),
                                                         balls.radius(b),
                                                         balls.mass(b),
                                                         {},
                                                         no_shares};
        visit_ball_contacts(model.vial, balls, b, sum);
        Vec3 f = sum.f;
        for (int c = 0; c < chunks; ++c) f = f + Vec3{partial(c, b, 0), partial(c, b, 1), partial(c, b, 2)};
        if (sum.dissipated.on)
          grains_touching(b) = buffer.add_grain_parts(b, sum.dissipated.share[static_cast<int>(BallPartner::grain)]);
        sum.dissipated.add_to(dissipated, b);
        balls.force(b, 0) = f.x;
        balls.force(b, 1) = f.y;
        balls.force(b, 2) = f.z;
      });
}
}  // namespace detail

// Contact force on every ball: from the vial, the other balls and the powder.
// With `accounting` and the tally on, each ball's shares of its contacts' dissipation are
// added to it.
template <class ExecSpace, class MemorySpace>
void compute_ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                         const BallReductionBuffer<MemorySpace>& buffer,
                         const DissipationTally<MemorySpace>& tally = {}, bool accounting = false) {
  if (model.laws.all_linear())
    detail::ball_forces<LawSet::linear>(exec, state, model, buffer, tally, accounting);
  else
    detail::ball_forces<LawSet::any>(exec, state, model, buffer, tally, accounting);
}

}  // namespace millfire
