#pragma once
// Ball-wall impacts (docs/model.md section 8), detected on the device after each full step:
// a contact opens when a ball's overlap with a wall becomes positive and closes when it
// returns to zero; the closed contact is appended to an event buffer that the host drains
// now and then (a rare event, not a per-step copy).
// The speeds are those of free flight on either side of the contact: the approach speed is
// the ball's normal velocity at the end of the last step without overlap, the separation
// speed that at the end of the first step without overlap again. (At the end of the first
// step with overlap, half a step of spring and dashpot has already acted: with a contact
// of ten steps the approach read there was 0.87 of the true one, and the restitution 15 %
// high.)
#include <Kokkos_Core.hpp>

#include "impact_event.hpp"
#include "particle_state.hpp"
#include "vial_geometry.hpp"
#include "grain_policy.hpp"

namespace millfire {

template <class MemorySpace>
struct ImpactRecorder {
  Kokkos::View<int**, MemorySpace> in_contact;            // (ball, wall)
  Kokkos::View<double**, MemorySpace> time_in, speed_in;  // (ball, wall)
  Kokkos::View<double**, MemorySpace> free_approach;      // (ball, wall): at the last step without overlap
  Kokkos::View<ImpactEvent*, MemorySpace> events;
  Kokkos::View<int, MemorySpace> event_count;             // may exceed capacity: then events were lost

  ImpactRecorder() = default;
  ImpactRecorder(int balls, int capacity)
      : in_contact("millfire::impacts::in_contact", balls, wall_count),
        time_in("millfire::impacts::time_in", balls, wall_count),
        speed_in("millfire::impacts::speed_in", balls, wall_count),
        free_approach("millfire::impacts::free_approach", balls, wall_count),
        events("millfire::impacts::events", capacity),
        event_count("millfire::impacts::event_count") {}
};

// Opens or closes ball b's contact with each wall at `time` and logs closed contacts.
template <class Bodies, class MemorySpace>
KOKKOS_INLINE_FUNCTION void record_impacts_of(const Bodies& balls, const VialGeometry& vial,
                                              const ImpactRecorder<MemorySpace>& rec, double time, int b) {
  const int capacity = static_cast<int>(rec.events.extent(0));
  const Vec3 r{balls.position(b, 0), balls.position(b, 1), balls.position(b, 2)};
  const Vec3 v{balls.velocity(b, 0), balls.velocity(b, 1), balls.velocity(b, 2)};
  const WallContact side = side_contact(vial, r, balls.radius(b));
  const WallContact base = base_contact(vial, r, balls.radius(b));
  for (int w = 0; w < wall_count; ++w) {
    const WallContact& c = (w == 0) ? side : base;
    const int base_wall = r.x < 0 ? static_cast<int>(Wall::base_minus_x) : static_cast<int>(Wall::base_plus_x);
    const bool touching = c.overlap > 0 && (w == 0 || w == base_wall);
    const double approach = -dot(v, c.normal);
    if (!touching) rec.free_approach(b, w) = approach;
    if (touching && !rec.in_contact(b, w)) {
      rec.in_contact(b, w) = 1;
      rec.time_in(b, w) = time;
      rec.speed_in(b, w) = rec.free_approach(b, w);
    } else if (!touching && rec.in_contact(b, w)) {
      rec.in_contact(b, w) = 0;
      const int slot = Kokkos::atomic_fetch_add(&rec.event_count(), 1);
      if (slot < capacity) {
        ImpactEvent e;
        e.time_in = rec.time_in(b, w);
        e.time_out = time;
        e.normal_speed_in = rec.speed_in(b, w);
        e.normal_speed_out = -approach;
        e.ball = b;
        e.wall = w;
        rec.events(slot) = e;
      }
    }
  }
}

template <class ExecSpace, class MemorySpace>
void record_ball_impacts(const ExecSpace& exec, const BodyViews<MemorySpace>& balls, const VialGeometry& vial,
                         const ImpactRecorder<MemorySpace>& rec, double time) {
  Kokkos::parallel_for("millfire::measure::ball_wall_impacts", light_policy(exec, balls.size()),
                       KOKKOS_LAMBDA(int b) { record_impacts_of(balls, vial, rec, time, b); });
}

}  // namespace millfire
