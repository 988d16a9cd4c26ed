#pragma once
// The step's per-body kernels fused into two launches (a launch costs microseconds on a
// CPU and more on a GPU, comparable to the work of a few thousand grains):
//   begin_step: kick-drift of powder and balls, and the grains' displacements since the
//               neighbour list was built (the rebuild test's DisplacementBound);
//   end_step:   the closing kick of powder and balls, then, per grain, Eq. (2) at the new
//               time and, per ball, the ball-wall impact bookkeeping.
// Each body touches only its own data, so fusing changes no result.
#include <Kokkos_Core.hpp>

#include "ball_impacts.hpp"
#include "displacement_bound.hpp"
#include "reaction.hpp"
#include "verlet.hpp"

namespace millfire {

// Returns the grains' displacements from `reference`, measured against the common `drift`.
template <class ExecSpace, class MemorySpace>
DisplacementBound begin_step(const ExecSpace& exec, const BodyViews<MemorySpace>& powder,
                             const BodyViews<MemorySpace>& balls, const FrameTerms& frame, double dt,
                             const Kokkos::View<float* [3], Kokkos::LayoutRight, MemorySpace>& reference, Vec3 drift) {
  const int n = powder.size();
  DisplacementBound bound;
  Kokkos::parallel_reduce(
      "millfire::step::kick_drift", Kokkos::RangePolicy<ExecSpace>(exec, 0, n + balls.size()),
      KOKKOS_LAMBDA(int k, DisplacementBound& moved) {
        // Two inlined copies rather than one through a reference chosen per item: the
        // grains' loop then keeps its View pointers in registers.
        if (k < n) {
          const Vec3 r = detail::kick_drift_of(powder, k, frame, dt);
          moved.add({r.x - reference(k, 0), r.y - reference(k, 1), r.z - reference(k, 2)}, drift);
        } else {
          detail::kick_drift_of(balls, k - n, frame, dt);
        }
      },
      DisplacementBoundReducer(bound));
  return bound;
}

struct EndOfStep {
  double time = 0;          // t + dt, the time the kick brings the bodies to
  bool reaction = false;    // advance Eq. (2) for the burning grains
  bool impacts = true;      // ball-wall impact bookkeeping (off while settling)
  ReactionModel model;
  VialGeometry vial;
};

template <class ExecSpace, class MemorySpace>
void end_step(const ExecSpace& exec, const SystemState<MemorySpace>& state, const FrameTerms& frame, double dt,
              const EndOfStep& what, const ImpactRecorder<MemorySpace>& impacts) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto reaction = state.reaction;
  const int n = powder.size();
  Kokkos::parallel_for(
      "millfire::step::kick_kinetics_impacts", Kokkos::RangePolicy<ExecSpace>(exec, 0, n + balls.size()),
      KOKKOS_LAMBDA(int k) {
        if (k < n) {
          detail::final_half_kick(powder, k, frame, 0.5 * dt);
          if (what.reaction) kinetics_of(reaction, what.model, what.time, k);
        } else {
          const int b = k - n;
          detail::final_half_kick(balls, b, frame, 0.5 * dt);
          if (what.impacts) record_impacts_of(balls, what.vial, impacts, what.time, b);
        }
      });
}

}  // namespace millfire
