#pragma once
// The engine's state between two steps, described once: every View that a step reads from
// the step before, with its name in a checkpoint and what a renumbering of the grains does
// to it. The checkpoint and its resume, the copies to the host, the renumbering and the
// memory count are visitors of this one list (engine/state_transfer.hpp); a new per-grain
// quantity is one line here.
#include <Kokkos_Core.hpp>
#include <string>

#include "kernels/step.hpp"

namespace millfire {

enum class OnRenumbering {
  follows_grain,  // per grain: gathered into the new order with its grain
  recomputed,     // per grain, written again by the force evaluation that follows
  not_per_grain,  // the balls' and the tables per ball
};
enum class InCheckpoint {
  saved,
  rebuilt,  // derived from the saved fields when a checkpoint is resumed
};
struct FieldRole {
  OnRenumbering renumbering;
  InCheckpoint checkpoint;
};

// visitor(name, view, role) for every field, in the order a checkpoint holds them. An empty
// View (the spins without friction, the hits while nobody tracks them) is visited as well.
template <class System, class Ids, class Visitor>
void visit_state_fields(System& s, Ids& original_id, Visitor&& visitor) {
  constexpr FieldRole grain{OnRenumbering::follows_grain, InCheckpoint::saved};
  constexpr FieldRole grain_load{OnRenumbering::recomputed, InCheckpoint::saved};
  constexpr FieldRole ball{OnRenumbering::not_per_grain, InCheckpoint::saved};
  auto bodies = [&](auto& b, const std::string& who, FieldRole carried, FieldRole load) {
    visitor(who + ".position", b.position, carried);
    visitor(who + ".velocity", b.velocity, carried);
    visitor(who + ".force", b.force, load);
    visitor(who + ".radius", b.radius, carried);
    visitor(who + ".mass", b.mass, carried);
    visitor(who + ".spin", b.spin, carried);
    visitor(who + ".torque", b.torque, load);
  };
  bodies(s.state.powder, "powder", grain, grain_load);
  bodies(s.state.balls, "balls", ball, ball);
  visitor("powder.original_id", original_id, grain);
  visitor("powder.ignition_time", s.state.reaction.ignition_time, grain);
  visitor("powder.conversion", s.state.reaction.conversion, grain);
  visitor("powder.temperature", s.state.reaction.temperature, grain);
  visitor("powder.ball_hit_force", s.hardest_hit, grain);
  // Each body's shares of its contacts' dissipation, while accounted (kernels/dissipation.hpp).
  visitor("powder.dissipated", s.dissipation.powder, grain);
  visitor("balls.dissipated", s.dissipation.balls, ball);
  visitor("powder.dissipated_frictional", s.dissipation.powder_frictional, grain);
  visitor("balls.dissipated_frictional", s.dissipation.balls_frictional, ball);
  // The grains' stress events (kernels/stress_events.hpp).
  visitor("powder.stress_dose_in", s.dissipation.stress.dose_in, grain);
  visitor("powder.stress_events", s.dissipation.stress.per_grain, grain);
  visitor("stress.spectrum", s.dissipation.stress.spectrum, ball);
  // The vial's work on each body, while accounted (kernels/frame_work.hpp).
  visitor("powder.frame_work", s.frame_work.powder, grain);
  visitor("balls.frame_work", s.frame_work.balls, ball);
  // The bodies' temperatures, with the heat on (kernels/heat_conduction.hpp).
  visitor("powder.temperature_rise", s.thermal.powder_rise, grain);
  visitor("balls.temperature_rise", s.thermal.balls_rise, ball);
  visitor("balls.temperature", s.thermal.balls_temperature, ball);
  visitor("vial.temperature", s.thermal.vial, ball);
  // The balls' contacts open at the step, by (ball, wall or other ball): kernels/ball_impacts.hpp.
  visitor("impacts.in_contact", s.impacts.in_contact, ball);
  visitor("impacts.time_in", s.impacts.time_in, ball);
  visitor("impacts.speed_in", s.impacts.speed_in, ball);
  visitor("impacts.free_approach", s.impacts.free_approach, ball);
  visitor("impacts.shares_in", s.impacts.shares_in, ball);
  visitor("impacts.trapped", s.impacts.trapped, ball);
  // The contacts' springs with friction (kernels/contact_history.hpp); the grain pairs' are
  // laid out as the list and saved in its row order (the checkpoint's "springs.pair").
  visitor("springs.wall", s.history.wall, grain);
  visitor("springs.ball_particle", s.history.ball_particle, grain);
  visitor("springs.ball_wall", s.history.ball_wall, ball);
  visitor("springs.ball_ball", s.history.ball_ball, ball);
  visitor("springs.touching", s.history.touching, FieldRole{OnRenumbering::follows_grain, InCheckpoint::rebuilt});
}

}  // namespace millfire
