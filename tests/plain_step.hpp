#pragma once
// The step's per-body stages as one kernel per stage and kind of body, in the order of
// kernels/step.hpp: the reference that tests/fused_step_test.cpp steps against the
// production form (FusedLaunches), which must give the same bits. The spins' kicks are
// launches of their own here.
#include <stdexcept>

#include "kernels/step.hpp"

namespace millfire {

// Every body's spin half kick, in a launch of its own.
template <class ExecSpace, class MemorySpace>
void spin_half_kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt) {
  if (bodies.size() == 0) return;
  const KickDriftTerms terms = kick_drift_terms(frame, dt);
  Kokkos::parallel_for(
      "millfire::spin::half_kick", light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i) { detail::spin_half_kick_of(bodies, i, terms, detail::inverse_inertia_of(bodies, i)); });
}

// Every body's spin closing kick, in a launch of its own.
template <class ExecSpace, class MemorySpace>
void spin_closing_kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame,
                       double dt) {
  if (bodies.size() == 0) return;
  const ClosingKickTerms terms = closing_kick_terms(frame, dt);
  Kokkos::parallel_for(
      "millfire::spin::closing_kick", light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i) { detail::spin_closing_kick_of(bodies, i, terms, detail::inverse_inertia_of(bodies, i)); });
}

namespace plain {
// (nvcc's extended lambdas need their enclosing function's parameters to be of types it
// can name in its stub file: the Views' holders, not StepSystem.)

template <bool Rotating, class ExecSpace, class MemorySpace>
DisplacementBound kick_drift_in(const ExecSpace& exec, const BodyViews<MemorySpace>& powder,
                                const BodyViews<MemorySpace>& balls, const DisplacementWatch<MemorySpace>& watch,
                                const KickDriftTerms& terms) {
  DisplacementBound bound;
  Kokkos::parallel_reduce(
      "millfire::step::plain::kick_drift_powder", grain_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int k, DisplacementBound& moved) {
        watch.add(moved, k, detail::kick_drift_of<Rotating>(powder, k, terms));
      },
      DisplacementBoundReducer(bound));
  if (balls.size() > 0)
    Kokkos::parallel_for(
        "millfire::step::plain::kick_drift_balls", light_policy(exec, balls.size()),
        KOKKOS_LAMBDA(int b) { detail::kick_drift_of<Rotating>(balls, b, terms); });
  return bound;
}

template <bool Rotating, class ExecSpace, class MemorySpace>
void closing_kick_in(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                     const ImpactRecorder<MemorySpace>& impacts, const ClosingKickTerms& terms, const EndOfStep& end) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto reaction = state.reaction;
  Kokkos::parallel_for(
      "millfire::step::plain::kick_powder", grain_policy(exec, powder.size()),
      KOKKOS_LAMBDA(int k) { detail::final_half_kick<Rotating>(powder, k, terms); });
  if (end.reaction)
    Kokkos::parallel_for(
        "millfire::step::plain::kinetics_powder", grain_policy(exec, powder.size()),
        KOKKOS_LAMBDA(int k) { kinetics_of(reaction, end.model, end.time, k); });
  if (balls.size() == 0) return;
  Kokkos::parallel_for(
      "millfire::step::plain::kick_balls", light_policy(exec, balls.size()),
      KOKKOS_LAMBDA(int b) { detail::final_half_kick<Rotating>(balls, b, terms); });
  if (end.impacts)
    Kokkos::parallel_for(
        "millfire::step::plain::impacts_balls", light_policy(exec, balls.size()),
        KOKKOS_LAMBDA(int b) { record_impacts_of(balls, end.vial, impacts, end.time, b); });
}

// Every body's frame work over the step (kernels/frame_work.hpp), in a launch of its own
// before the kicks: dt times its power at t, the centre's then the spin's.
template <bool Rotating, class ExecSpace, class MemorySpace>
void frame_work_in(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies,
                   const Kokkos::View<double*, MemorySpace>& work, const KickDriftTerms& terms) {
  if (work.extent(0) == 0) return;
  Kokkos::parallel_for(
      "millfire::step::plain::frame_work", light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i) { detail::add_frame_work_of<Rotating>(bodies, i, terms, work); });
}

}  // namespace plain

struct PlainLaunches {
  template <class ExecSpace>
  static constexpr bool can_defer_powder_kick = false;

  template <class ExecSpace, class MemorySpace>
  static DisplacementBound kick_drift(const ExecSpace& exec, StepSystem<MemorySpace>& s, const FrameTerms& now,
                                      double dt) {
    if (s.deferred_kick.pending)
      throw std::logic_error("the plain step began with a closing kick left undone by a fused one");
    const KickDriftTerms terms = kick_drift_terms(now, dt);
    const auto& b = s.state;
    with_flag(terms.rotating, [&](auto rotating) {
      plain::frame_work_in<decltype(rotating)::value>(exec, b.powder, s.frame_work.powder, terms);
      plain::frame_work_in<decltype(rotating)::value>(exec, b.balls, s.frame_work.balls, terms);
    });
    const DisplacementBound moved =
        terms.rotating ? plain::kick_drift_in<true>(exec, b.powder, b.balls, s.neighbors.watch(), terms)
                       : plain::kick_drift_in<false>(exec, b.powder, b.balls, s.neighbors.watch(), terms);
    if (s.history.on) {
      spin_half_kick(exec, b.powder, now, dt);
      spin_half_kick(exec, b.balls, now, dt);
    }
    return moved;
  }
  template <class ExecSpace, class MemorySpace>
  static void closing_kick(const ExecSpace& exec, StepSystem<MemorySpace>& s, const FrameTerms& next, double dt,
                           const EndOfStep& end) {
    const ClosingKickTerms terms = closing_kick_terms(next, dt);
    if (terms.rotating)
      plain::closing_kick_in<true>(exec, s.state, s.impacts, terms, end);
    else
      plain::closing_kick_in<false>(exec, s.state, s.impacts, terms, end);
    if (s.history.on) {
      spin_closing_kick(exec, s.state.powder, next, dt);
      spin_closing_kick(exec, s.state.balls, next, dt);
    }
  }
};

}  // namespace millfire
