#pragma once
// The step's per-body kernels fused into two launches (a launch costs microseconds on a
// CPU and more on a GPU, comparable to the work of a few thousand grains):
//   begin_step: kick-drift of powder and balls, and the grains' displacements since the
//               neighbour list was built (the rebuild test's DisplacementBound);
//   end_step:   the closing kick of powder and balls, then, per grain, Eq. (2) at the new
//               time and, per ball, the ball-wall impact bookkeeping.
// Each body touches only its own data, so fusing changes no result. On the host (Serial,
// OpenMP) a launch costs far less and the per-item branch costs more, so there the powder
// and the balls get a loop each and the powder's loop compiles to a tight inlined body.
#include <Kokkos_Core.hpp>

#include "ball_impacts.hpp"
#include "displacement_bound.hpp"
#include "escaped_grains.hpp"
#include "grain_policy.hpp"
#include "reaction.hpp"
#include "verlet.hpp"

namespace millfire {

// Whether the step's kernels run as one launch over powder and balls together.
template <class ExecSpace>
inline constexpr bool fuse_body_loops =
    !Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible;

// Returns the grains' displacements since the neighbour list's build, measured (and the
// escaped grains recorded) through `watch`.
template <class ExecSpace, class MemorySpace>
DisplacementBound begin_step(const ExecSpace& exec, const BodyViews<MemorySpace>& powder,
                             const BodyViews<MemorySpace>& balls, const FrameTerms& frame, double dt,
                             const DisplacementWatch<MemorySpace>& watch) {
  const int n = powder.size();
  const KickDriftTerms terms = kick_drift_terms(frame, dt);
  DisplacementBound bound;
  if constexpr (!fuse_body_loops<ExecSpace>) {
    Kokkos::parallel_reduce(
        "millfire::step::kick_drift_powder", grain_policy(exec, n),
        KOKKOS_LAMBDA(int k, DisplacementBound& moved) {
          watch.add(moved, k, detail::kick_drift_of(powder, k, terms));
        },
        DisplacementBoundReducer(bound));
    if (balls.size() > 0)
      Kokkos::parallel_for(
          "millfire::step::kick_drift_balls", Kokkos::RangePolicy<ExecSpace>(exec, 0, balls.size()),
          KOKKOS_LAMBDA(int b) { detail::kick_drift_of(balls, b, terms); });
    return bound;
  }
  Kokkos::parallel_reduce(
      "millfire::step::kick_drift", Kokkos::RangePolicy<ExecSpace>(exec, 0, n + balls.size()),
      KOKKOS_LAMBDA(int k, DisplacementBound& moved) {
        // Two inlined copies rather than one through a reference chosen per item: the
        // grains' loop then keeps its View pointers in registers.
        if (k < n) {
          watch.add(moved, k, detail::kick_drift_of(powder, k, terms));
        } else {
          detail::kick_drift_of(balls, k - n, terms);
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
  const ClosingKickTerms terms = closing_kick_terms(frame, dt);
  if constexpr (!fuse_body_loops<ExecSpace>) {
    if (what.reaction)
      Kokkos::parallel_for(
          "millfire::step::kick_kinetics_powder", grain_policy(exec, n), KOKKOS_LAMBDA(int k) {
            detail::final_half_kick(powder, k, terms);
            kinetics_of(reaction, what.model, what.time, k);
          });
    else
      Kokkos::parallel_for(
          "millfire::step::kick_powder", grain_policy(exec, n),
          KOKKOS_LAMBDA(int k) { detail::final_half_kick(powder, k, terms); });
    if (balls.size() > 0)
      Kokkos::parallel_for(
          "millfire::step::kick_impacts_balls", Kokkos::RangePolicy<ExecSpace>(exec, 0, balls.size()),
          KOKKOS_LAMBDA(int b) {
            detail::final_half_kick(balls, b, terms);
            if (what.impacts) record_impacts_of(balls, what.vial, impacts, what.time, b);
          });
    return;
  }
  Kokkos::parallel_for(
      "millfire::step::kick_kinetics_impacts", Kokkos::RangePolicy<ExecSpace>(exec, 0, n + balls.size()),
      KOKKOS_LAMBDA(int k) {
        if (k < n) {
          detail::final_half_kick(powder, k, terms);
          if (what.reaction) kinetics_of(reaction, what.model, what.time, k);
        } else {
          const int b = k - n;
          detail::final_half_kick(balls, b, terms);
          if (what.impacts) record_impacts_of(balls, what.vial, impacts, what.time, b);
        }
      });
}

}  // namespace millfire
