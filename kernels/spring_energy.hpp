#pragma once
// The energy the contacts' tangential springs store, E_t = k_t |xi|^2 / 2 per spring
// (docs/model.md section 4, "Dissipation"), over every contact touching at the state the
// Views hold: the part of the elastic energy that the tangential dissipation's definition
// takes out, so that with it the energy balance closes with friction too. Each spring as
// its owner keeps it (kernels/contact_history.hpp): a grain pair's at the owning place of
// the list, a wall's and a ball's in the grain's row; two balls each keep their own spring
// of their contact and each evaluation gives half of its energy to its ball, so each
// ball's spring counts half. The EPSD rolling springs' |M_k|^2 / (2 k_r) is not included.
#include <Kokkos_Core.hpp>

#include "contact_history.hpp"
#include "contact_traversal.hpp"
#include "frictional_forces.hpp"
#include "grain_policy.hpp"

namespace millfire {

namespace detail {
// k_t of a contact of law `law` between bodies of reduced mass m* at overlap d with R*.
KOKKOS_INLINE_FUNCTION double tangential_stiffness(const PairLaw& law, double m_star, double overlap,
                                                   double effective_radius) {
  switch (law.tangential.kind) {
    case TangentialLawKind::cundall_strack:
      return law.tangential.cundall_strack.stiffness_ratio * law.normal.linear.k_n(m_star);
    case TangentialLawKind::mindlin:
      return law.tangential.mindlin.stiffness * kmath::sqrt(effective_radius * overlap);
    default:
      return 0;
  }
}

KOKKOS_INLINE_FUNCTION double spring_energy_of(double k_t, Vec3 xi) { return 0.5 * k_t * dot(xi, xi); }

// Grain i's springs: its walls, the pairs it owns, its balls.
template <class MemorySpace>
struct GrainSpringEnergy {
  const ContactLaws& laws;
  const BodyViews<MemorySpace>& powder;
  const BodyViews<MemorySpace>& balls;
  const ContactHistory<MemorySpace>& history;
  int i;
  double m, a;
  std::uint32_t touching;
  std::uint64_t marks;
  double& e;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart part, const WallContact& c, const Shape& shape) {
    const std::uint32_t bit = wall_bit(part);
    if (c.overlap <= 0 || !(touching & bit)) return;
    const double k_t = tangential_stiffness(laws[PairType::particle_vial], m, c.overlap, shape());
    e += spring_energy_of(k_t, row_at(history.wall, i, wall_slots(part, false).slot));
  }
  KOKKOS_FORCEINLINE_FUNCTION void grain_apart(int, const SpherePair&, RowPlace) {}
  KOKKOS_FORCEINLINE_FUNCTION void grain(int j, const SpherePair& p, RowPlace at) {
    if (at.k < 64 && !(marks >> at.k & 1)) return;
    const double aj = powder.radius(j);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    const double k_t = tangential_stiffness(laws[PairType::particle_particle], reduced_mass(m, powder.mass(j)), overlap,
                                            a * aj / (a + aj));
    e += spring_energy_of(k_t, row(history.pair, at.place));
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int b, const SpherePair& p) {
    const std::uint32_t bit = ball_touching_bit(b);
    if (!p.touching() || (bit != 0 && !(touching & bit))) return;
    const double ab = balls.radius(b);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    const double k_t = tangential_stiffness(laws[laws.for_ball(PairType::ball_particle, b)],
                                            reduced_mass(m, balls.mass(b)), overlap, a * ab / (a + ab));
    e += spring_energy_of(k_t, row_at(history.ball_particle, i, 3 * b));
  }
};

// Ball b's springs: its walls and, half each, the other balls.
template <class MemorySpace>
struct BallSpringEnergy {
  const ContactLaws& laws;
  const BodyViews<MemorySpace>& balls;
  const ContactHistory<MemorySpace>& history;
  int b;
  double m, a;
  double& e;

  template <class Shape>
  KOKKOS_FORCEINLINE_FUNCTION void wall(WallPart part, const WallContact& c, const Shape& shape) {
    if (c.overlap <= 0) return;
    const double k_t = tangential_stiffness(laws[laws.for_ball(PairType::ball_vial, b)], m, c.overlap, shape());
    e += spring_energy_of(k_t, row_at(history.ball_wall, b, wall_slots(part, false).slot));
  }
  KOKKOS_FORCEINLINE_FUNCTION void ball(int o, const SpherePair& p) {
    if (!p.touching()) return;
    const double ao = balls.radius(o);
    const double overlap = p.reach - kmath::sqrt(p.dist_sq);
    const double k_t =
        tangential_stiffness(laws[laws.for_balls(b, o)], reduced_mass(m, balls.mass(o)), overlap, a * ao / (a + ao));
    e += 0.5 * spring_energy_of(k_t, row_at(history.ball_ball, b, 3 * o));
  }
};
}  // namespace detail

// The tangential springs' stored energy at the present state, J (0 without friction).
// Summed by Kokkos' reduction: the order, and so the last bits, may follow the threads.
template <class ExecSpace, class MemorySpace>
double tangential_spring_energy(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                                const NeighborList<MemorySpace>& neighbors, const ContactModel& model,
                                const ContactHistory<MemorySpace>& history) {
  if (!history.on) return 0;
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto list = neighbors.rows();
  double grains = 0, ball_springs = 0;
  Kokkos::parallel_reduce(
      "millfire::energy::tangential_springs_powder", light_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int i, double& e) {
        detail::GrainSpringEnergy<MemorySpace> springs{
            model.laws,           powder, balls, history, i, powder.mass(i), powder.radius(i), history.touching(i),
            history.stretched(i), e};
        visit_owned_grain_contacts(model.vial, powder, balls, list, history.owned, history.owned_count, i, springs);
      },
      grains);
  Kokkos::parallel_reduce(
      "millfire::energy::tangential_springs_balls", light_policy(exec, balls.size()),
      KOKKOS_LAMBDA(int b, double& e) {
        detail::BallSpringEnergy<MemorySpace> springs{model.laws, balls, history, b, balls.mass(b), balls.radius(b), e};
        visit_ball_contacts(model.vial, balls, b, springs);
      },
      ball_springs);
  return grains + ball_springs;
}

}  // namespace millfire
