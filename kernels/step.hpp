#pragma once
// One step of the model (docs/model.md section 5), t -> t + dt, as its stages in order:
//   kick_drift    v(t+dt/2) = v + dt/2 a(t), r(t+dt) = r + dt v(t+dt/2), for grains and
//                 balls; the grains' displacements since the neighbour list's build; with
//                 friction, the spins' half kick (kernels/spin.hpp); while accounted, the
//                 frame's work over the step (kernels/frame_work.hpp)
//   neighbours    the list built again when some pair may have come within reach unlisted
//                 (with friction, the contacts' springs follow it: kernels/contact_history.hpp)
//   forces        Eq. (1) on every contact: grain-grain, grain-ball, ball-wall, grain-wall;
//                 with friction, the tangential forces and torques (kernels/frictional_forces.hpp)
//   heat          with the heat on, each body's conducted flow at the new overlaps and the
//                 temperatures at t (kernels/heat_conduction.hpp)
//   closing_kick  v(t+dt) = v(t+dt/2) + dt/2 a(t+dt), Coriolis at v(t+dt); with it Eq. (2)
//                 for the burning grains at t + dt; with friction, the spins' closing kick;
//                 with the heat on, then every body's temperature at t + dt
//   impacts       the balls' contacts with the walls and with each other opened and
//                 closed at t + dt
//   ignition      the grains within reach of a hot one ignited (every few steps), and the
//                 ball's hardest hits tracked while the reaction waits to be started
// The step's form says how the per-body stages are launched: `FusedLaunches`
// (kernels/fused_step.hpp) merges what touches the same body: the kick-drift and the closing
// kick of grains and balls in one launch each on a GPU; on the host, the closing kick with
// Eq. (2) or the impacts, and, between two steps nobody looks at, a step's closing kick with
// the next one's kick-drift. Each body touches only its own data, so the launch grouping
// changes no bit (tests/fused_step_test.cpp steps a form of one kernel per stage and kind
// of body, tests/plain_step.hpp, against it). A form F gives
//   F::kick_drift(exec, StepSystem&, frame at t, dt)         -> the grains' DisplacementBound
//   F::closing_kick(exec, StepSystem&, frame at t + dt, dt, EndOfStep)
//   F::can_defer_powder_kick<ExecSpace>                      whether EndOfStep::powder_kick
//                                                            may be false
#include <Kokkos_Core.hpp>

#include "ball_hits.hpp"
#include "ball_impacts.hpp"
#include "contact_forces.hpp"
#include "contact_history.hpp"
#include "dissipation.hpp"
#include "frictional_forces.hpp"
#include "fused_step.hpp"
#include "heat_conduction.hpp"
#include "neighbor_list.hpp"
#include "reaction.hpp"
#include "spin.hpp"

namespace millfire {

// The powder's closing kick that a step leaves to the next step's kick-drift pass, where the
// form can (FusedLaunches on the host backends: one pass over the grains less per step).
// While it is pending the grains' velocities are v(t - dt/2), the state is not whole (no
// checkpoint, no copy with velocities), and with friction the contacts that other grains
// own are still to be added to the grains: the kick's pass adds them first.
template <class MemorySpace>
struct DeferredPowderKick {
  bool pending = false;

  // What the force evaluation of a step does with the partners' contacts: added, or left
  // to the pass that does the kick.
  PartnerContacts partners() const { return pending ? PartnerContacts::left_to_next_kick : PartnerContacts::added; }
  // The partners' results the kick's pass adds (with friction, while pending), else none.
  const PairResults<MemorySpace>* partner_results(const ContactHistory<MemorySpace>& history) const {
    return pending && history.on ? &history.results : nullptr;
  }
};

// Everything a step reads and writes.
template <class MemorySpace>
struct StepSystem {
  SystemState<MemorySpace> state;
  NeighborList<MemorySpace> neighbors;
  ContactModel model;
  BallReductionBuffer<MemorySpace> ball_buffer;
  ImpactRecorder<MemorySpace> impacts;
  Kokkos::View<double*, MemorySpace> hardest_hit;  // per grain, while EndOfStep::track_hits
  ContactHistory<MemorySpace> history;             // the tangential springs, with friction (else off)
  DeferredPowderKick<MemorySpace> deferred_kick;   // the last step's powder kick, if it left it
  DissipationTally<MemorySpace> dissipation;       // each body's dissipated energy, while accounted (else off)
  FrameWork<MemorySpace> frame_work;               // the vial's work on each body, while accounted (else off)
  ThermalState<MemorySpace> thermal;               // the bodies' temperatures, with the heat on (else off)
};

// With friction or rolling resistance in some pair law, the bodies get spins and torques and
// the contacts their springs (kernels/contact_history.hpp), laid out as the current list;
// call after the list's first build. Frictionless laws leave the system as it is.
template <class ExecSpace, class MemorySpace>
void prepare_rotation(const ExecSpace& exec, StepSystem<MemorySpace>& s, double dt) {
  if (!s.model.laws.frictional()) return;
  s.state.powder.allocate_rotation("millfire::powder");
  s.state.balls.allocate_rotation("millfire::balls");
  s.history =
      ContactHistory<MemorySpace>(s.state.powder.size(), s.state.balls.size(), dt, s.model.laws.rolling_springs());
  if (s.dissipation.on()) s.history.account_dissipation(s.state.powder.size(), s.state.balls.size());
  s.history.clear(exec, s.neighbors.rows());
  s.ball_buffer = BallReductionBuffer<MemorySpace>(s.state.powder.size(), s.state.balls.size(), true);
}

enum class StepStage { kick_drift, neighbours, forces, closing_kick, ignition };

// What the caller does between stages: time them, renumber the grains after a rebuild.
struct NoStepHooks {
  void done(StepStage) {}
  void rebuilt() {}
};

// Forces at the current positions: the grains' contacts through the list, the balls'
// through a reduction over the grains.
// `update` says whether the evaluation is a step's (advance: with friction the springs are
// stretched over it, and the contacts' dissipation is added to the tally where that is on)
// or one between steps (hold: the springs only read, nothing dissipated).
// With friction, `partners` may leave the contacts that other grains own to be added by
// the next step's first pass (a deferred closing kick: kernels/fused_step.hpp).
template <class ExecSpace, class MemorySpace>
void compute_forces(const ExecSpace& exec, StepSystem<MemorySpace>& s, HistoryUpdate update = HistoryUpdate::hold,
                    PartnerContacts partners = PartnerContacts::added) {
  const bool accounting = update == HistoryUpdate::advance;
  if (s.history.on)
    return compute_frictional_forces(exec, s.state, s.neighbors, s.model, s.history, s.ball_buffer, update, partners,
                                     s.dissipation);
  compute_powder_forces(exec, s.state, s.neighbors, s.model, s.dissipation, accounting);
  compute_ball_forces(exec, s.state, s.model, s.ball_buffer, s.dissipation, accounting);
}

// The production form (kernels/fused_step.hpp).
struct FusedLaunches {
  template <class ExecSpace>
  static constexpr bool can_defer_powder_kick = millfire::can_defer_powder_kick<ExecSpace>;

  // A deferred kick (and with it the frictional partners' contacts) is done by this pass.
  template <class ExecSpace, class MemorySpace>
  static DisplacementBound kick_drift(const ExecSpace& exec, StepSystem<MemorySpace>& s, const FrameTerms& now,
                                      double dt) {
    const DeferredPowderKick<MemorySpace>& kick = s.deferred_kick;
    return begin_step(exec, s.state.powder, s.state.balls, now, dt, s.neighbors.watch(), kick.pending, s.history.on,
                      kick.partner_results(s.history), s.dissipation.powder, s.frame_work);
  }
  template <class ExecSpace, class MemorySpace>
  static void closing_kick(const ExecSpace& exec, StepSystem<MemorySpace>& s, const FrameTerms& next, double dt,
                           const EndOfStep& end) {
    end_step(exec, s.state, next, dt, end, s.impacts, s.history.on);
  }
};

// The step: frames `now` at t and `next` at t + dt, its per-body stages launched as `Form`
// says (a form that cannot defer the powder's closing kick always closes it).
template <class Form = FusedLaunches, class ExecSpace, class MemorySpace, class Hooks = NoStepHooks>
void verlet_step(const ExecSpace& exec, StepSystem<MemorySpace>& s, const FrameTerms& now, const FrameTerms& next,
                 double dt, EndOfStep end, Hooks&& hooks = {}) {
  if (!Form::template can_defer_powder_kick<ExecSpace>) end.powder_kick = true;
  const DisplacementBound moved = Form::kick_drift(exec, s, now, dt);
  s.deferred_kick.pending = !end.powder_kick;
  hooks.done(StepStage::kick_drift);
  if (s.neighbors.rebuild_if_moved(exec, s.state.powder.position, moved)) {
    if (s.history.on) s.history.follow_rebuild(exec, s.neighbors.rows());
    hooks.rebuilt();
  }
  hooks.done(StepStage::neighbours);
  compute_forces(exec, s, HistoryUpdate::advance, s.deferred_kick.partners());
  const bool heat = end.heat && s.thermal.on();
  if (heat) conduct_heat(exec, s.state, s.neighbors.rows(), s.model.vial, s.thermal);
  hooks.done(StepStage::forces);
  Form::closing_kick(exec, s, next, dt, end);
  if (heat) warm_bodies(exec, s.state, s.thermal, end.model, s.dissipation, dt);
  // Those between balls after every ball's kick: they read two balls' velocities.
  if (end.impacts) record_ball_ball_impacts(exec, s.state.balls, s.impacts, end.time);
  hooks.done(StepStage::closing_kick);
  if (end.track_hits) track_hardest_ball_hits(exec, s.state, s.model, s.hardest_hit);
  if (end.spread_ignition)
    spread_ignition(exec, s.state.reaction, s.neighbors, s.state.powder.position, end.model, end.time);
  hooks.done(StepStage::ignition);
}

}  // namespace millfire
