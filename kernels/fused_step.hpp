#pragma once
// The fused form of the step's per-body stages (kernels/step.hpp): two launches where one
// kernel per stage and kind of body (tests/plain_step.hpp) takes up to six (a launch costs
// microseconds on a CPU and more on a GPU, comparable to the work of a few thousand grains):
//   begin_step: kick-drift of powder and balls (with friction, their spins' half kicks),
//               and the grains' displacements since the neighbour list was built (the
//               rebuild test's DisplacementBound);
//   end_step:   the closing kick of powder and balls (and spins), then, per grain, Eq. (2)
//               at the new time and, per ball, the ball-wall impact bookkeeping (that
//               between balls follows in a launch of its own: kernels/step.hpp).
// Each body touches only its own data, so fusing changes no result. On the host (Serial,
// OpenMP) a launch costs far less and the per-item branch costs more, so there the powder
// and the balls get a loop each and the powder's loop compiles to a tight inlined body.
// There, between two steps nobody looks at, the powder's closing kick also moves into the
// next kick-drift's pass: the step's two streams over the grains' positions, velocities
// and forces become one; with friction, the force stage's last pass (each grain adding the
// contacts other grains own: kernels/pair_results.hpp) rides in it too.
#include <Kokkos_Core.hpp>
#include <stdexcept>

#include "ball_impacts.hpp"
#include "displacement_bound.hpp"
#include "dissipation.hpp"
#include "escaped_grains.hpp"
#include "flag_dispatch.hpp"
#include "frame_work.hpp"
#include "grain_policy.hpp"
#include "pair_results.hpp"
#include "reaction.hpp"
#include "spin.hpp"
#include "verlet.hpp"

namespace millfire {

// Whether the step's kernels run as one launch over powder and balls together.
template <class ExecSpace>
inline constexpr bool fuse_body_loops =
    !Kokkos::SpaceAccessibility<Kokkos::HostSpace, typename ExecSpace::memory_space>::accessible;

// Whether a step may leave the powder's closing kick to the next step's kick-drift (one
// pass over the grains instead of two, on the host; see begin_step). On a GPU the balls'
// closing kick and the impacts share the end-of-step launch anyway.
template <class ExecSpace>
inline constexpr bool can_defer_powder_kick = !fuse_body_loops<ExecSpace>;

namespace detail {
// A body's kicks with its spin's beside them when the bodies rotate (Spinning: some contact
// has friction, kernels/spin.hpp). The spin and the centre touch different data, so riding
// in one pass changes neither's bits (tests/kick_forms_test.cpp). In the deferred form the
// spins' kicks follow the centre's: before it, GCC fuses the centre's products otherwise and
// rounds some centres differently.
// With `work` on, each adds dt times the body's frame power at t to its frame work
// (kernels/frame_work.hpp), from the r, v and w the kicks read.
template <bool Rotating, bool Spinning, class Bodies, class Work>
KOKKOS_FORCEINLINE_FUNCTION void add_frame_work(const Bodies& b, int i, const KickDriftTerms& terms, const Work& work,
                                                Vec3 r, Vec3 v, Vec3 w) {
  const double m = b.mass(i);
  const double inertia = Spinning ? sphere_inertia(m, b.radius(i)) : 0.0;
  work.template add<Rotating, Spinning>(i, terms, m, inertia, r, v, w);
}
template <bool Rotating, bool Spinning, class Bodies, class Work = NoFrameWork>
KOKKOS_FORCEINLINE_FUNCTION Vec3 kick_drift_body(const Bodies& b, int i, const KickDriftTerms& terms,
                                                 const Work& work = {}) {
  Vec3 r{}, v{}, w{};
  if constexpr (Spinning) spin_half_kick_of(b, i, terms, inverse_inertia_of(b, i), [&](Vec3 w_t) { w = w_t; });
  const Vec3 r_new = kick_drift_of<Rotating>(b, i, terms, [&](Vec3 r_t, Vec3 v_t) {
    r = r_t;
    v = v_t;
  });
  if (work.on()) add_frame_work<Rotating, Spinning>(b, i, terms, work, r, v, w);
  return r_new;
}
template <bool Rotating, bool Spinning, class Bodies>
KOKKOS_FORCEINLINE_FUNCTION void closing_kick_body(const Bodies& b, int i, const ClosingKickTerms& terms) {
  if constexpr (Spinning) spin_closing_kick_of(b, i, terms, inverse_inertia_of(b, i));
  final_half_kick<Rotating>(b, i, terms);
}
template <bool Rotating, bool Spinning, class Bodies, class Work = NoFrameWork>
KOKKOS_FORCEINLINE_FUNCTION Vec3 close_then_kick_drift_body(const Bodies& b, int i, const ClosingKickTerms& closing,
                                                            const KickDriftTerms& terms, const Work& work = {}) {
  Vec3 r{}, v{}, w{};
  const Vec3 r_new = close_then_kick_drift_of<Rotating>(b, i, closing, terms, [&](Vec3 r_t, Vec3 v_t) {
    r = r_t;
    v = v_t;
  });
  if constexpr (Spinning) {
    const double inverse_inertia = inverse_inertia_of(b, i);
    spin_closing_kick_of(b, i, closing, inverse_inertia);
    spin_half_kick_of(b, i, terms, inverse_inertia, [&](Vec3 w_t) { w = w_t; });
  }
  if (work.on()) add_frame_work<Rotating, Spinning>(b, i, terms, work, r, v, w);
  return r_new;
}

template <bool Rotating, bool Spinning, class ExecSpace, class MemorySpace>
DisplacementBound begin_step_in(const ExecSpace& exec, const BodyViews<MemorySpace>& powder,
                                const BodyViews<MemorySpace>& balls, const KickDriftTerms& terms,
                                const ClosingKickTerms& closing, const DisplacementWatch<MemorySpace>& watch,
                                bool close_powder_first, const PairResults<MemorySpace>* partners,
                                const DissipationTable<MemorySpace>& dissipated, const FrameWork<MemorySpace>& work) {
  const int n = powder.size();
  const FrameWorkSink<typename FrameWork<MemorySpace>::view> powder_work{work.powder}, balls_work{work.balls};
  DisplacementBound bound;
  if constexpr (!fuse_body_loops<ExecSpace>) {
    if (close_powder_first && partners) {
      const PairResults<MemorySpace> results = *partners;
      const bool shares = dissipated.extent(0) > 0;
      Kokkos::parallel_reduce(
          "millfire::step::partners_close_kick_drift_powder", grain_policy(exec, n),
          KOKKOS_LAMBDA(int k, DisplacementBound& moved) MILLFIRE_INLINED_BODY {
            results.add_to(powder, k);
            if (shares) results.add_shares_to(dissipated, k);
            watch.add(moved, k, close_then_kick_drift_body<Rotating, Spinning>(powder, k, closing, terms, powder_work));
          },
          DisplacementBoundReducer(bound));
    } else if (close_powder_first) {
      Kokkos::parallel_reduce(
          "millfire::step::close_kick_drift_powder", grain_policy(exec, n),
          KOKKOS_LAMBDA(int k, DisplacementBound& moved) MILLFIRE_INLINED_BODY {
            watch.add(moved, k, close_then_kick_drift_body<Rotating, Spinning>(powder, k, closing, terms, powder_work));
          },
          DisplacementBoundReducer(bound));
    } else {
      Kokkos::parallel_reduce(
          "millfire::step::kick_drift_powder", grain_policy(exec, n),
          KOKKOS_LAMBDA(int k, DisplacementBound& moved) MILLFIRE_INLINED_BODY {
            watch.add(moved, k, kick_drift_body<Rotating, Spinning>(powder, k, terms, powder_work));
          },
          DisplacementBoundReducer(bound));
    }
    if (balls.size() > 0)
      Kokkos::parallel_for(
          "millfire::step::kick_drift_balls", light_policy(exec, balls.size()),
          KOKKOS_LAMBDA(int b) { kick_drift_body<Rotating, Spinning>(balls, b, terms, balls_work); });
    return bound;
  }
  Kokkos::parallel_reduce(
      "millfire::step::kick_drift", light_policy(exec, n + balls.size()),
      KOKKOS_LAMBDA(int k, DisplacementBound& moved) {
        // Two inlined copies rather than one through a reference chosen per item: the
        // grains' loop then keeps its View pointers in registers.
        if (k < n) {
          watch.add(moved, k, kick_drift_body<Rotating, Spinning>(powder, k, terms, powder_work));
        } else {
          kick_drift_body<Rotating, Spinning>(balls, k - n, terms, balls_work);
        }
      },
      DisplacementBoundReducer(bound));
  return bound;
}

}  // namespace detail

// Returns the grains' displacements since the neighbour list's build, measured (and the
// escaped grains marked) through `watch`. With `close_powder_first` (host backends only),
// the previous step left the powder's closing kick undone (EndOfStep::powder_kick) and
// this pass does it first, at the same frame `frame` (the previous step's end); with
// `partners` too, it first adds to each grain the frictional contacts other grains own
// (PartnerContacts::left_to_next_kick), in the order their own pass adds them, and their
// dissipation's halves to the grains' shares in `dissipated` (where the tally is on).
template <class ExecSpace, class MemorySpace>
DisplacementBound begin_step(const ExecSpace& exec, const BodyViews<MemorySpace>& powder,
                             const BodyViews<MemorySpace>& balls, const FrameTerms& frame, double dt,
                             const DisplacementWatch<MemorySpace>& watch, bool close_powder_first = false,
                             bool spinning = false, const PairResults<MemorySpace>* partners = nullptr,
                             const DissipationTable<MemorySpace>& dissipated = {},
                             const FrameWork<MemorySpace>& work = {}) {
  const KickDriftTerms terms = kick_drift_terms(frame, dt);
  const ClosingKickTerms closing = closing_kick_terms(frame, dt);
  if (partners && !(spinning && close_powder_first))
    throw std::logic_error("begin_step: the partners' contacts are added only before a deferred closing kick");
  return with_flags(terms.rotating, spinning, [&](auto rotating, auto spins) {
    return detail::begin_step_in<decltype(rotating)::value, decltype(spins)::value>(
        exec, powder, balls, terms, closing, watch, close_powder_first, partners, dissipated, work);
  });
}

struct EndOfStep {
  double time = 0;               // t + dt, the time the kick brings the bodies to
  bool reaction = false;         // advance Eq. (2) for the burning grains
  bool impacts = true;           // the balls' impact bookkeeping (off while settling)
  bool powder_kick = true;       // false: left to the next begin_step (can_defer_powder_kick only)
  bool track_hits = false;       // the ball's hardest hit per grain (StepSystem::hardest_hit)
  bool spread_ignition = false;  // the ignition stage's spread (kernels/step.hpp)
  bool heat = false;             // conduct heat, where the system carries it (kernels/heat_conduction.hpp)
  ReactionModel model;
  VialGeometry vial;
};

namespace detail {
template <bool Rotating, bool Spinning, class ExecSpace, class MemorySpace>
void end_step_in(const ExecSpace& exec, const SystemState<MemorySpace>& state, const ClosingKickTerms& terms,
                 const EndOfStep& what, const ImpactRecorder<MemorySpace>& impacts) {
  const auto powder = state.powder;
  const auto balls = state.balls;
  const auto reaction = state.reaction;
  const int n = powder.size();
  if constexpr (!fuse_body_loops<ExecSpace>) {
    if (!what.powder_kick) {
      if (what.reaction)
        Kokkos::parallel_for(
            "millfire::step::kinetics_powder", grain_policy(exec, n),
            KOKKOS_LAMBDA(int k) { kinetics_of(reaction, what.model, what.time, k); });
    } else if (what.reaction)
      Kokkos::parallel_for(
          "millfire::step::kick_kinetics_powder", grain_policy(exec, n), KOKKOS_LAMBDA(int k) MILLFIRE_INLINED_BODY {
            closing_kick_body<Rotating, Spinning>(powder, k, terms);
            kinetics_of(reaction, what.model, what.time, k);
          });
    else
      Kokkos::parallel_for(
          "millfire::step::kick_powder", grain_policy(exec, n),
          KOKKOS_LAMBDA(int k) MILLFIRE_INLINED_BODY { closing_kick_body<Rotating, Spinning>(powder, k, terms); });
    if (balls.size() > 0)
      Kokkos::parallel_for(
          "millfire::step::kick_impacts_balls", light_policy(exec, balls.size()), KOKKOS_LAMBDA(int b) {
            closing_kick_body<Rotating, Spinning>(balls, b, terms);
            if (what.impacts) record_impacts_of(balls, what.vial, impacts, what.time, b);
          });
    return;
  }
  Kokkos::parallel_for(
      "millfire::step::kick_kinetics_impacts", light_policy(exec, n + balls.size()), KOKKOS_LAMBDA(int k) {
        if (k < n) {
          closing_kick_body<Rotating, Spinning>(powder, k, terms);
          if (what.reaction) kinetics_of(reaction, what.model, what.time, k);
        } else {
          const int b = k - n;
          closing_kick_body<Rotating, Spinning>(balls, b, terms);
          if (what.impacts) record_impacts_of(balls, what.vial, impacts, what.time, b);
        }
      });
}

}  // namespace detail

template <class ExecSpace, class MemorySpace>
void end_step(const ExecSpace& exec, const SystemState<MemorySpace>& state, const FrameTerms& frame, double dt,
              const EndOfStep& what, const ImpactRecorder<MemorySpace>& impacts, bool spinning = false) {
  const ClosingKickTerms terms = closing_kick_terms(frame, dt);
  with_flags(terms.rotating, spinning, [&](auto rotating, auto spins) {
    detail::end_step_in<decltype(rotating)::value, decltype(spins)::value>(exec, state, terms, what, impacts);
  });
}

}  // namespace millfire
