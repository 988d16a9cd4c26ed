#pragma once
// For the "hardest_hit" ignition start: the largest ball-particle contact force each
// particle has felt while tracking, and the particle that felt the largest.
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"

namespace millfire {

template <class ExecSpace, class MemorySpace>
void track_hardest_ball_hits(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                             const Kokkos::View<double*, MemorySpace>& max_force) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const int n_balls = balls.size();
  Kokkos::parallel_for(
      "millfire::reaction::track_ball_hits", Kokkos::RangePolicy<ExecSpace>(exec, 0, powder.size()),
      KOKKOS_LAMBDA(int i) {
        using namespace detail;
        for (int b = 0; b < n_balls; ++b) {
          const Vec3 f = ball_on_particle(model.laws, balls, b, row(powder.position, i), row(powder.velocity, i),
                                          powder.radius(i), powder.mass(i));
          const double magnitude = kmath::sqrt(dot(f, f));
          if (magnitude > max_force(i)) max_force(i) = magnitude;
        }
      });
}

// Index of the largest entry (the lowest index among equals), or -1 if all are zero.
template <class ExecSpace, class MemorySpace>
int strongest_hit(const ExecSpace& exec, const Kokkos::View<double*, MemorySpace>& max_force) {
  using reducer = Kokkos::MaxLoc<double, int>;
  typename reducer::value_type best;
  Kokkos::parallel_reduce(
      "millfire::reaction::strongest_hit", Kokkos::RangePolicy<ExecSpace>(exec, 0, max_force.extent(0)),
      KOKKOS_LAMBDA(int i, typename reducer::value_type& b) {
        if (max_force(i) > b.val || (max_force(i) == b.val && i < b.loc)) {
          b.val = max_force(i);
          b.loc = i;
        }
      },
      reducer(best));
  return best.val > 0 ? best.loc : -1;
}

}  // namespace millfire
