#pragma once
// For the "hardest_hit" ignition start: the largest ball-particle contact force each
// particle has felt while tracking, and the particle that felt the largest. The force is
// the normal law's: with friction, the tangential force is left out (the normal force is
// the same with and without it).
#include <Kokkos_Core.hpp>

#include "contact_forces.hpp"
#include "grain_policy.hpp"
#include "merging_reducer.hpp"

namespace millfire {

template <class ExecSpace, class MemorySpace>
void track_hardest_ball_hits(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ContactModel& model,
                             const Kokkos::View<double*, MemorySpace>& max_force) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const int n_balls = balls.size();
  Kokkos::parallel_for(
      "millfire::reaction::track_ball_hits", light_policy(exec, powder.size()), KOKKOS_LAMBDA(int i) {
        using namespace detail;
        for (int b = 0; b < n_balls; ++b) {
          const Vec3 f = ball_on_particle(model.laws, balls, b, row(powder.position, i), row(powder.velocity, i),
                                          powder.radius(i), powder.mass(i));
          const double magnitude = kmath::sqrt(dot(f, f));
          if (magnitude > max_force(i)) max_force(i) = magnitude;
        }
      });
}

// The largest value and, among equal values, the lowest index: a reduction whose result
// does not depend on how the backend splits the range. (Kokkos::MaxLoc keeps whichever of
// two equal values its join sees first, so the index of a tie followed the threads.)
struct FirstMaximum {
  double value;
  int index;
};

template <class Into, class From>
KOKKOS_INLINE_FUNCTION void keep_first_maximum(Into& into, const From& from) {
  if (from.value > into.value || (from.value == into.value && from.index < into.index)) {
    into.value = from.value;
    into.index = from.index;
  }
}

struct FirstMaximumMerge {
  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void join(Into& into, const From& from) {
    keep_first_maximum(into, from);
  }
  KOKKOS_INLINE_FUNCTION static void init(FirstMaximum& v) {
    v.value = -1.0;  // below every force magnitude
    v.index = 2147483647;
  }
};
using FirstMaximumReducer = MergingReducer<FirstMaximum, FirstMaximumMerge>;

// Index of the largest entry (the lowest index among equals), or -1 if all are zero.
template <class ExecSpace, class MemorySpace>
int strongest_hit(const ExecSpace& exec, const Kokkos::View<double*, MemorySpace>& max_force) {
  FirstMaximum best{};
  Kokkos::parallel_reduce(
      "millfire::reaction::strongest_hit", light_policy(exec, max_force.extent(0)),
      KOKKOS_LAMBDA(int i, FirstMaximum& b) {
        keep_first_maximum(b, FirstMaximum{max_force(i), i});
      },
      FirstMaximumReducer(best));
  return best.value > 0 ? best.index : -1;
}

}  // namespace millfire
