#pragma once
// The bodies' rotation (docs/model.md section 5), when some contact has friction. A body's
// spin w is its angular velocity relative to the vial, in vial-frame components; its
// angular velocity in the lab is w + W. For a sphere (I = 2/5 m a^2 about every axis)
// Euler's equation I d(w + W)/dt|lab = T, written in the rotating frame, is
//   dw/dt = T / I - dW - W x w,
// integrated by the same velocity Verlet as the centres: half kicks at t and t + dt around
// the drift, the closing one taking W x w at the new spin, solved in closed form
//   (I + h [W]x) w(t+dt) = b,  w(t+dt) = (b - h W x b + h^2 (W . b) W) / (1 + h^2 |W|^2),
// h = dt/2. A sphere's orientation enters no force, so it is not tracked.
#include <Kokkos_Core.hpp>

#include "contact_kinematics.hpp"
#include "frame_terms.hpp"
#include "grain_policy.hpp"
#include "particle_state.hpp"
#include "vec3.hpp"
#include "verlet.hpp"

namespace millfire {

namespace detail {
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION double inverse_inertia_of(const Bodies& b, int i) {
  return 1.0 / sphere_inertia(b.mass(i), b.radius(i));
}
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION Vec3 angular_acceleration_of(const Bodies& b, int i, double inverse_inertia,
                                                         Vec3 frame_spin_up) {
  return Vec3{inverse_inertia * b.torque(i, 0), inverse_inertia * b.torque(i, 1), inverse_inertia * b.torque(i, 2)} -
         frame_spin_up;
}
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION Vec3 spin_of(const Bodies& b, int i) {
  return {b.spin(i, 0), b.spin(i, 1), b.spin(i, 2)};
}
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION void store_spin(const Bodies& b, int i, Vec3 w) {
  b.spin(i, 0) = w.x;
  b.spin(i, 1) = w.y;
  b.spin(i, 2) = w.z;
}

// What a spin's half kick sees of w(t) when nobody looks (kernels/frame_work.hpp looks).
struct UnseenSpin {
  KOKKOS_FORCEINLINE_FUNCTION void operator()(Vec3) const {}
};

// Body i's w(t+dt/2) = w(t) + dt/2 (T(t)/I - dW(t) - W(t) x w(t)); `t` of the frame at t.
// The fused step (kernels/fused_step.hpp) calls it beside the centre's kick-drift.
// (inverse_inertia: 1 / I of body i, inverse_inertia_of.) `seen(w)` gets w(t).
template <class Bodies, class Seen = UnseenSpin>
KOKKOS_FORCEINLINE_FUNCTION void spin_half_kick_of(const Bodies& b, int i, const KickDriftTerms& t,
                                                   double inverse_inertia, const Seen& seen = Seen{}) {
  const Vec3 w = spin_of(b, i);
  seen(w);
  store_spin(
      b, i,
      w + (0.5 * t.dt) * (angular_acceleration_of(b, i, inverse_inertia, t.frame_spin_up) - cross(t.frame_spin, w)));
}

// Body i's w(t+dt) = w(t+dt/2) + dt/2 (T(t+dt)/I - dW - W x w(t+dt)); `t` of the frame at t+dt.
// The solve is written b - (c x b + (c.c) b - (c.b) c) / (1 + c.c), c = h W, so that its last
// operation is a subtraction: a half kick that follows in the same pass (the fused step's
// deferred form) then rounds the same as after a store and a load. (A product last would
// let the compiler contract it into the next kick's multiply-add.)
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION void spin_closing_kick_of(const Bodies& b, int i, const ClosingKickTerms& t,
                                                      double inverse_inertia) {
  const Vec3 c = t.spin_solve_axis;
  const Vec3 rhs = spin_of(b, i) + t.half_dt * angular_acceleration_of(b, i, inverse_inertia, t.frame_spin_up);
  const Vec3 correction = cross(c, rhs) + t.spin_solve_axis_sq * rhs - dot(c, rhs) * c;
  store_spin(b, i, rhs - t.spin_solve_norm * correction);
}
}  // namespace detail

// The rotational kinetic energy 1/2 I |w|^2 (vial frame); 0 for bodies that do not rotate.
template <class ExecSpace, class MemorySpace>
double rotational_energy(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies) {
  double sum = 0;
  if (bodies.spin.extent(0) == 0) return sum;
  Kokkos::parallel_reduce(
      "millfire::energy::rotational", light_policy(exec, bodies.size()),
      KOKKOS_LAMBDA(int i, double& e) {
        const Vec3 w{bodies.spin(i, 0), bodies.spin(i, 1), bodies.spin(i, 2)};
        e += 0.5 * sphere_inertia(bodies.mass(i), bodies.radius(i)) * dot(w, w);
      },
      sum);
  return sum;
}

}  // namespace millfire
