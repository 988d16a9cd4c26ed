#pragma once
// Ball impacts (docs/model.md section 8), detected on the device after each full step: a
// contact opens when a ball's overlap with a wall or with another ball becomes positive and
// closes when it returns to zero; the closed contact is appended to an event buffer that
// the host drains now and then (a rare event, not a per-step copy). While the dissipation
// is accounted, each contact also gets the energy it dissipated: the change of the ball's
// shares (kernels/dissipation.hpp) from the last step before it to the step it closed, doubled
// (the other body's half is the same): its wall column for a wall (side and base share it:
// a ball touching both at once gives each contact their sum), its ball column for another
// ball, and its grain column for the powder caught meanwhile; the tangential and rolling part
// of the first from the balls' frictional table; and the powder it trapped: the most grains
// touching the ball at once over the steps of the contact (the ball kernels count them).
// The speeds are those of free flight on either side of the contact: the approach speed is
// the normal velocity (relative, between two balls) at the end of the last step without
// overlap, the separation speed that at the end of the first step without overlap again.
// (At the end of the first step with overlap, half a step of spring and dashpot has already
// acted: with a contact of ten steps the approach read there was 0.87 of the true one, and
// the restitution 15 % high.)
#include <Kokkos_Core.hpp>

#include "dissipation.hpp"
#include "grain_policy.hpp"
#include "impact_event.hpp"
#include "kernel_math.hpp"
#include "particle_state.hpp"
#include "vial_geometry.hpp"

namespace millfire {

// The recorder's tables have a row per ball and a column per thing it can meet: the walls,
// then the balls (ball b's contact with ball o > b is in row b, column ball_column(o)).
KOKKOS_INLINE_FUNCTION int ball_column(int other_ball) { return wall_count + other_ball; }

template <class MemorySpace>
struct ImpactRecorder {
  Kokkos::View<int**, MemorySpace> in_contact;            // (ball, column)
  Kokkos::View<double**, MemorySpace> time_in, speed_in;  // (ball, column)
  Kokkos::View<double**, MemorySpace> free_approach;      // (ball, column): at the last step without overlap
  Kokkos::View<ImpactEvent*, MemorySpace> events;
  Kokkos::View<int, MemorySpace> event_count;   // may exceed capacity: then events were lost
  DissipationTable<MemorySpace> shares;         // the balls' dissipation shares (empty: not accounted)
  BallFrictionalTable<MemorySpace> frictional;  // their tangential and rolling part
  Kokkos::View<double**, MemorySpace>
      shares_in;  // (ball, 3 column + 0|1|2): the partner's, the grains' and the frictional at the opening
  Kokkos::View<int**, MemorySpace> trapped;         // (ball, column): the most grains touching the ball so far
  Kokkos::View<int*, MemorySpace> grains_touching;  // per ball, at this step (the tally's)

  ImpactRecorder() = default;
  ImpactRecorder(int balls, int capacity, const DissipationTally<MemorySpace>& tally = {})
      : in_contact("millfire::impacts::in_contact", balls, ball_column(balls)),
        time_in("millfire::impacts::time_in", balls, ball_column(balls)),
        speed_in("millfire::impacts::speed_in", balls, ball_column(balls)),
        free_approach("millfire::impacts::free_approach", balls, ball_column(balls)),
        events("millfire::impacts::events", capacity), event_count("millfire::impacts::event_count"),
        shares(tally.balls), frictional(tally.balls_frictional),
        shares_in("millfire::impacts::shares_in", balls, 3 * ball_column(balls)),
        trapped("millfire::impacts::trapped", balls, ball_column(balls)), grains_touching(tally.grains_touching) {}
};

namespace detail {

// Ball b's contact in `column` at `time`: `approach` is the normal speed towards the other
// surface (> 0 closing). A contact that closes is logged as `closed` with its speeds.
// (`partner`: the ball's share column of the thing met.)
template <class MemorySpace>
KOKKOS_INLINE_FUNCTION void track_contact(const ImpactRecorder<MemorySpace>& rec, int b, int column,
                                          BallPartner partner, bool touching, double approach, double time,
                                          ImpactEvent closed) {
  const bool accounted = rec.shares.extent(0) > 0;
  const int frictional =
      static_cast<int>(partner == BallPartner::vial ? BallFrictionalPartner::vial : BallFrictionalPartner::ball);
  if (!touching) {
    rec.free_approach(b, column) = approach;
    if (accounted && !rec.in_contact(b, column)) {  // the shares at the last step without overlap
      rec.shares_in(b, 3 * column) = rec.shares(b, static_cast<int>(partner));
      rec.shares_in(b, 3 * column + 1) = rec.shares(b, static_cast<int>(BallPartner::grain));
      rec.shares_in(b, 3 * column + 2) = rec.frictional(b, frictional);
    }
  }
  if (touching && accounted) {
    const int now = rec.grains_touching(b);
    if (!rec.in_contact(b, column) || now > rec.trapped(b, column)) rec.trapped(b, column) = now;
  }
  if (touching && !rec.in_contact(b, column)) {
    rec.in_contact(b, column) = 1;
    rec.time_in(b, column) = time;
    rec.speed_in(b, column) = rec.free_approach(b, column);
  } else if (!touching && rec.in_contact(b, column)) {
    rec.in_contact(b, column) = 0;
    const int slot = Kokkos::atomic_fetch_add(&rec.event_count(), 1);
    if (slot < static_cast<int>(rec.events.extent(0))) {
      closed.time_in = rec.time_in(b, column);
      closed.time_out = time;
      closed.normal_speed_in = rec.speed_in(b, column);
      closed.normal_speed_out = -approach;
      if (accounted) {
        closed.dissipated = 2 * (rec.shares(b, static_cast<int>(partner)) - rec.shares_in(b, 3 * column));
        closed.powder_dissipated =
            2 * (rec.shares(b, static_cast<int>(BallPartner::grain)) - rec.shares_in(b, 3 * column + 1));
        closed.tangential_dissipated = 2 * (rec.frictional(b, frictional) - rec.shares_in(b, 3 * column + 2));
        closed.trapped_grains = rec.trapped(b, column);
      }
      rec.events(slot) = closed;
    }
  }
}

}  // namespace detail

// Opens or closes ball b's contact with each wall at `time` and logs closed contacts.
template <class Bodies, class MemorySpace>
KOKKOS_INLINE_FUNCTION void record_impacts_of(const Bodies& balls, const VialGeometry& vial,
                                              const ImpactRecorder<MemorySpace>& rec, double time, int b) {
  const Vec3 r{balls.position(b, 0), balls.position(b, 1), balls.position(b, 2)};
  const Vec3 v{balls.velocity(b, 0), balls.velocity(b, 1), balls.velocity(b, 2)};
  const WallContact side = side_contact(vial, r, balls.radius(b));
  const WallContact base = base_contact(vial, r, balls.radius(b));
  const int base_wall = r.x < 0 ? static_cast<int>(Wall::base_minus_x) : static_cast<int>(Wall::base_plus_x);
  for (int w = 0; w < wall_count; ++w) {
    const WallContact& c = (w == 0) ? side : base;
    ImpactEvent closed;
    closed.ball = b;
    closed.wall = w;
    detail::track_contact(rec, b, w, BallPartner::vial, c.overlap > 0 && (w == 0 || w == base_wall), -dot(v, c.normal),
                          time, closed);
  }
}

// Opens or closes ball b's contact with each ball o > b. It reads the other balls'
// velocities, so it runs after the balls' closing kick, in a launch of its own.
template <class Bodies, class MemorySpace>
KOKKOS_INLINE_FUNCTION void record_ball_ball_impacts_of(const Bodies& balls, const ImpactRecorder<MemorySpace>& rec,
                                                        double time, int b) {
  const Vec3 rb{balls.position(b, 0), balls.position(b, 1), balls.position(b, 2)};
  const Vec3 vb{balls.velocity(b, 0), balls.velocity(b, 1), balls.velocity(b, 2)};
  for (int o = b + 1; o < balls.size(); ++o) {
    const Vec3 d = rb - Vec3{balls.position(o, 0), balls.position(o, 1), balls.position(o, 2)};
    const double dist = kmath::sqrt(dot(d, d));
    const Vec3 n = (1 / dist) * d;  // from o towards b
    const Vec3 dv = vb - Vec3{balls.velocity(o, 0), balls.velocity(o, 1), balls.velocity(o, 2)};
    ImpactEvent closed;
    closed.ball = b;
    closed.wall = -1;
    closed.other_ball = o;
    detail::track_contact(rec, b, ball_column(o), BallPartner::ball, balls.radius(b) + balls.radius(o) - dist > 0,
                          -dot(dv, n), time, closed);
  }
}

// The balls' contacts with each other (nothing to do with fewer than two balls).
template <class ExecSpace, class MemorySpace>
void record_ball_ball_impacts(const ExecSpace& exec, const BodyViews<MemorySpace>& balls,
                              const ImpactRecorder<MemorySpace>& rec, double time) {
  if (balls.size() < 2) return;
  Kokkos::parallel_for(
      "millfire::measure::ball_ball_impacts", light_policy(exec, balls.size() - 1),
      KOKKOS_LAMBDA(int b) { record_ball_ball_impacts_of(balls, rec, time, b); });
}

}  // namespace millfire
