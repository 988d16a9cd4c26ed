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

#include "frame_terms.hpp"
#include "grain_policy.hpp"
#include "particle_state.hpp"
#include "tangential_law.hpp"

namespace millfire {

namespace detail {
template <class Bodies>
KOKKOS_INLINE_FUNCTION Vec3 angular_acceleration_of(const Bodies& b, int i, Vec3 frame_spin_up) {
  const double inverse_inertia = 1.0 / sphere_inertia(b.mass(i), b.radius(i));
  return Vec3{inverse_inertia * b.torque(i, 0), inverse_inertia * b.torque(i, 1), inverse_inertia * b.torque(i, 2)} -
         frame_spin_up;
}
}  // namespace detail

// w(t+dt/2) = w(t) + dt/2 (T(t)/I - dW(t) - W(t) x w(t)); `frame` is evaluated at t.
template <class ExecSpace, class MemorySpace>
void spin_half_kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt) {
  if (bodies.size() == 0) return;
  const Vec3 w_frame = frame.angular_velocity, dw_frame = frame.angular_acceleration;
  const double h = 0.5 * dt;
  Kokkos::parallel_for(
      "millfire::spin::half_kick", light_policy(exec, bodies.size()), KOKKOS_LAMBDA(int i) {
        const Vec3 w{bodies.spin(i, 0), bodies.spin(i, 1), bodies.spin(i, 2)};
        const Vec3 w_new = w + h * (detail::angular_acceleration_of(bodies, i, dw_frame) - cross(w_frame, w));
        bodies.spin(i, 0) = w_new.x;
        bodies.spin(i, 1) = w_new.y;
        bodies.spin(i, 2) = w_new.z;
      });
}

// w(t+dt) = w(t+dt/2) + dt/2 (T(t+dt)/I - dW - W x w(t+dt)); `frame` is evaluated at t+dt.
template <class ExecSpace, class MemorySpace>
void spin_closing_kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame,
                       double dt) {
  if (bodies.size() == 0) return;
  const double h = 0.5 * dt;
  const Vec3 c = h * frame.angular_velocity, dw_frame = frame.angular_acceleration;
  const double inverse_norm = 1.0 / (1.0 + dot(c, c));
  Kokkos::parallel_for(
      "millfire::spin::closing_kick", light_policy(exec, bodies.size()), KOKKOS_LAMBDA(int i) {
        const Vec3 w{bodies.spin(i, 0), bodies.spin(i, 1), bodies.spin(i, 2)};
        const Vec3 b = w + h * detail::angular_acceleration_of(bodies, i, dw_frame);
        const Vec3 w_new = inverse_norm * (b - cross(c, b) + dot(c, b) * c);
        bodies.spin(i, 0) = w_new.x;
        bodies.spin(i, 1) = w_new.y;
        bodies.spin(i, 2) = w_new.z;
      });
}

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
