#pragma once
// Eq. (1) for every pair type: particle-particle (through the neighbour list),
// particle-vial, ball-particle, ball-vial and ball-ball (docs/model.md sections 3 and 4).
// Each particle gathers its own force, so no atomics and a fixed summation order:
// the result does not depend on the backend or the number of threads.
#include <Kokkos_Core.hpp>

#include "contact_law.hpp"
#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "neighbor_list.hpp"
#include "particle_state.hpp"
#include "vial_geometry.hpp"

namespace millfire {

struct ContactModel {
  VialGeometry vial;
  ContactLaws laws;
};

namespace detail {
template <class V>
KOKKOS_INLINE_FUNCTION Vec3 row(const V& v, int i) {
  return {v(i, 0), v(i, 1), v(i, 2)};
}

// Force on body 1 from a contact with overlap d > 0 along n (pointing from 2 to 1);
// effective_radius() gives R* for Hertz's law.
template <LawSet Laws, class EffectiveRadius>
KOKKOS_INLINE_FUNCTION Vec3 pair_force(const ContactLaws& laws, PairType type, double m_star, double overlap,
                                       Vec3 normal, Vec3 relative_velocity, const EffectiveRadius& effective_radius) {
  const double overlap_rate = -dot(relative_velocity, normal);
  return laws.normal_force<Laws>(type, m_star, overlap, overlap_rate, effective_radius) * normal;
}

// R* of a sphere of radius a against the vial's side of radius R (concave): the geometric
// mean of its principal relative radii a and a R / (R - a). Against a base, R* = a.
KOKKOS_INLINE_FUNCTION double side_wall_radius(double a, double vial_radius) {
  return a / kmath::sqrt(1 - a / vial_radius);
}

// Force on sphere 1 (mass m1) from sphere 2 (m2) at separation d = r1 - r2, in contact:
// |d|^2 = dist_sq < reach^2. The normal d/|d| and the reduced mass m1 m2 / (m1 + m2) share
// one division (perf: the force loop waited on its sqrt and two divisions per contact):
// with q = 1 / ((m1 + m2) |d|), 1/|d| = (m1 + m2) q and m1 m2 / (m1 + m2) = m1 m2 |d| q.
// reach = a1 + a2, the radii's sum.
template <LawSet Laws>
KOKKOS_INLINE_FUNCTION Vec3 sphere_pair_force(const ContactLaws& laws, PairType type, double m1, double m2, Vec3 d,
                                              double dist_sq, double a1, double a2, double reach,
                                              Vec3 relative_velocity) {
  const double dist = kmath::sqrt(dist_sq);
  const double total = m1 + m2;
  const double q = 1.0 / (total * dist);
  return pair_force<Laws>(laws, type, m1 * m2 * dist * q, reach - dist, (total * q) * d, relative_velocity,
                          [=] { return a1 * a2 / reach; });
}

template <LawSet Laws>
KOKKOS_INLINE_FUNCTION Vec3 wall_force(const ContactModel& model, PairType type, double mass, Vec3 r, Vec3 v,
                                       double a) {
  Vec3 f;
  if (!clear_of_side(model.vial, r, a)) {
    const WallContact side = side_contact(model.vial, r, a);
    if (side.overlap > 0) {
      const double vial_radius = model.vial.radius;
      f = f + pair_force<Laws>(model.laws, type, mass, side.overlap, side.normal, v,
                               [=] { return side_wall_radius(a, vial_radius); });
    }
  }
  const WallContact base = base_contact(model.vial, r, a);
  if (base.overlap > 0)
    f = f + pair_force<Laws>(model.laws, type, mass, base.overlap, base.normal, v, [=] { return a; });
  return f;
}

// Ball-particle force on the particle (the ball gets its negative).
template <LawSet Laws = LawSet::any, class Bodies>
KOKKOS_INLINE_FUNCTION Vec3 ball_on_particle(const ContactLaws& laws, const Bodies& balls, int b, Vec3 r, Vec3 v,
                                             double a, double m) {
  const Vec3 d = r - row(balls.position, b);
  const double dist_sq = dot(d, d);
  const double reach = a + balls.radius(b);
  if (dist_sq >= reach * reach) return {};
  return sphere_pair_force<Laws>(laws, laws.for_ball<Laws>(PairType::ball_particle, b), m, balls.mass(b), d, dist_sq, a,
                                 balls.radius(b), reach, v - row(balls.velocity, b));
}
}  // namespace detail

namespace detail {
template <LawSet Laws, class ExecSpace, class MemorySpace>
void powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                   const NeighborList<MemorySpace>& neighbors, const ContactModel& model) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = neighbors.rows();
  const int n_balls = balls.size();
  Kokkos::parallel_for(
      "millfire::forces::powder", grain_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        using namespace detail;
        const Vec3 ri = row(powder.position, i), vi = row(powder.velocity, i);
        const double ai = powder.radius(i), mi = powder.mass(i);
        Vec3 f = wall_force<Laws>(model, PairType::particle_vial, mi, ri, vi, ai);
        const int nn = list.size(i);
        for (int k = 0; k < nn; ++k) {
          const int j = list(i, k);
          const Vec3 d = ri - row(powder.position, j);
          const double aj = powder.radius(j);
          const double reach = ai + aj;
          const double dist_sq = dot(d, d);
          if (dist_sq >= reach * reach) continue;
          f = f + sphere_pair_force<Laws>(model.laws, PairType::particle_particle, mi, powder.mass(j), d, dist_sq, ai,
                                          aj, reach, vi - row(powder.velocity, j));
        }
        for (int b = 0; b < n_balls; ++b) f = f + ball_on_particle<Laws>(model.laws, balls, b, ri, vi, ai, mi);
        powder.force(i, 0) = f.x;
        powder.force(i, 1) = f.y;
        powder.force(i, 2) = f.z;
      });
}
}  // namespace detail

// Contact force on every powder particle (compiled without the Hertz branch when every law
// is linear).
template <class ExecSpace, class MemorySpace>
void compute_powder_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                           const NeighborList<MemorySpace>& neighbors, const ContactModel& model) {
  if (model.laws.all_linear())
    detail::powder_forces<LawSet::linear>(exec, state, neighbors, model);
  else
    detail::powder_forces<LawSet::any>(exec, state, neighbors, model);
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
  // (chunk, ball, xyz), and the torque's xyz after them with friction (kernels/frictional_forces.hpp)
  Kokkos::View<double***, Kokkos::LayoutRight, MemorySpace> partial;
  BallReductionBuffer() = default;
  BallReductionBuffer(int particles, int balls, int components = 3)
      : chunk(chunk_for(particles)),
        partial("millfire::forces::ball_partial", (particles + chunk - 1) / chunk, balls, components) {}
};

namespace detail {
template <LawSet Laws, class ExecSpace, class MemorySpace>
void ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                 const BallReductionBuffer<MemorySpace>& buffer) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto partial = buffer.partial;
  const int n_powder = powder.size(), n_balls = balls.size();
  const int chunks = static_cast<int>(partial.extent(0));
  const int chunk = buffer.chunk;
  if (n_balls == 0) return;
  Kokkos::parallel_for(
      "millfire::forces::ball_powder_chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        using namespace detail;
        for (int b = 0; b < n_balls; ++b) {
          Vec3 sum;
          const int end = kmath::min(n_powder, (c + 1) * chunk);
          for (int i = c * chunk; i < end; ++i)
            sum = sum - ball_on_particle<Laws>(model.laws, balls, b, row(powder.position, i), row(powder.velocity, i),
                                               powder.radius(i), powder.mass(i));
          partial(c, b, 0) = sum.x;
          partial(c, b, 1) = sum.y;
          partial(c, b, 2) = sum.z;
        }
      });
  Kokkos::parallel_for(
      "millfire::forces::balls", light_policy(exec, n_balls), KOKKOS_LAMBDA(int b) {
        using namespace detail;
        const Vec3 rb = row(balls.position, b), vb = row(balls.velocity, b);
        const double ab = balls.radius(b), mb = balls.mass(b);
        const PairType wall = model.laws.for_ball<Laws>(PairType::ball_vial, b);
        Vec3 f = wall_force<Laws>(model, wall, mb, rb, vb, ab);
        for (int o = 0; o < n_balls; ++o) {
          if (o == b) continue;
          const Vec3 d = rb - row(balls.position, o);
          const double ao = balls.radius(o);
          const double reach = ab + ao;
          const double dist_sq = dot(d, d);
          if (dist_sq >= reach * reach) continue;
          f = f + sphere_pair_force<Laws>(model.laws, model.laws.for_balls<Laws>(b, o), mb, balls.mass(o), d, dist_sq,
                                          ab, ao, reach, vb - row(balls.velocity, o));
        }
        for (int c = 0; c < chunks; ++c) f = f + Vec3{partial(c, b, 0), partial(c, b, 1), partial(c, b, 2)};
        balls.force(b, 0) = f.x;
        balls.force(b, 1) = f.y;
        balls.force(b, 2) = f.z;
      });
}
}  // namespace detail

// Contact force on every ball: from the vial, the other balls and the powder.
template <class ExecSpace, class MemorySpace>
void compute_ball_forces(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                         const BallReductionBuffer<MemorySpace>& buffer) {
  if (model.laws.all_linear())
    detail::ball_forces<LawSet::linear>(exec, state, model, buffer);
  else
    detail::ball_forces<LawSet::any>(exec, state, model, buffer);
}

}  // namespace millfire
