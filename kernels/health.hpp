#pragma once
// Whether the state is still physical: every position, velocity and temperature finite,
// every body inside the vial (a body may overlap a wall by less than its radius, never
// more), every speed below a bound that no contact of a sound run reaches. A run whose
// contacts are too stiff or too damped for its time step fails one of these within a few
// steps; the engine checks every so many steps (one reduction) and stops the run.
#include <Kokkos_Core.hpp>

#include "grain_policy.hpp"
#include "kernel_math.hpp"
#include "merging_reducer.hpp"
#include "particle_state.hpp"
#include "vial_geometry.hpp"

namespace millfire {

struct BodyHealth {
  int non_finite;       // bodies with a NaN or infinite position, velocity or temperature
  int outside;          // bodies farther outside the vial than their radius
  int too_fast;         // bodies faster than the bound
  double farthest_out;  // the largest distance of a centre beyond the vial's wall, m
  double fastest;       // the largest speed, m/s

  KOKKOS_INLINE_FUNCTION void clear() {
    non_finite = outside = too_fast = 0;
    farthest_out = fastest = 0;
  }
  KOKKOS_INLINE_FUNCTION bool sound() const { return non_finite == 0 && outside == 0 && too_fast == 0; }
};

template <class Into, class From>
KOKKOS_INLINE_FUNCTION void merge_health(Into& into, const From& from) {
  into.non_finite += from.non_finite;
  into.outside += from.outside;
  into.too_fast += from.too_fast;
  if (from.farthest_out > into.farthest_out) into.farthest_out = from.farthest_out;
  if (from.fastest > into.fastest) into.fastest = from.fastest;
}

struct BodyHealthMerge {
  template <class Into, class From>
  KOKKOS_INLINE_FUNCTION static void join(Into& into, const From& from) {
    merge_health(into, from);
  }
  KOKKOS_INLINE_FUNCTION static void init(BodyHealth& v) { v.clear(); }
};
using BodyHealthReducer = MergingReducer<BodyHealth, BodyHealthMerge>;

struct StateHealth {
  BodyHealth powder, balls;
  bool sound() const { return powder.sound() && balls.sound(); }
};

// Body i's share of the health: `temperature` may be empty (the balls).
template <class Bodies, class Temperatures>
KOKKOS_INLINE_FUNCTION void add_health_of(const Bodies& b, int i, const Temperatures& temperature,
                                          const VialGeometry& vial, double speed_limit, BodyHealth& h) {
  const double x = b.position(i, 0), y = b.position(i, 1), z = b.position(i, 2);
  const double vx = b.velocity(i, 0), vy = b.velocity(i, 1), vz = b.velocity(i, 2);
  const double t = temperature.extent(0) ? temperature(i) : 0.0;
  // x - x is 0 for a finite x and NaN otherwise.
  const double probe = (x - x) + (y - y) + (z - z) + (vx - vx) + (vy - vy) + (vz - vz) + (t - t);
  if (!(probe == 0)) {
    ++h.non_finite;
    return;
  }
  const double a = b.radius(i);
  const double beyond_side = kmath::sqrt(y * y + z * z) - vial.radius;
  const double beyond_base = kmath::fabs(x) - vial.half_length;
  const double beyond = beyond_side > beyond_base ? beyond_side : beyond_base;
  if (beyond > a) ++h.outside;
  if (beyond > h.farthest_out) h.farthest_out = beyond;
  const double speed = kmath::sqrt(vx * vx + vy * vy + vz * vz);
  if (speed > speed_limit) ++h.too_fast;
  if (speed > h.fastest) h.fastest = speed;
}

namespace detail {
template <class ExecSpace, class Bodies, class Temperatures>
BodyHealth health_of(const ExecSpace& exec, const char* label, const Bodies& bodies, const Temperatures& temperature,
                     const VialGeometry& vial, double speed_limit) {
  BodyHealth h;
  Kokkos::parallel_reduce(
      label, light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i, BodyHealth& into) { add_health_of(bodies, i, temperature, vial, speed_limit, into); },
      BodyHealthReducer(h));
  return h;
}
}  // namespace detail

template <class ExecSpace, class MemorySpace>
StateHealth state_health(const ExecSpace& exec, const SystemState<MemorySpace>& state, const VialGeometry& vial,
                         double speed_limit) {
  StateHealth h;
  h.powder =
      detail::health_of(exec, "millfire::health::powder", state.powder, state.reaction.temperature, vial, speed_limit);
  h.balls = detail::health_of(exec, "millfire::health::balls", state.balls, Kokkos::View<double*, MemorySpace>(), vial,
                              speed_limit);
  return h;
}

}  // namespace millfire
