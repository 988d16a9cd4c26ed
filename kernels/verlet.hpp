#pragma once
// Velocity Verlet in the vial frame (model.md section 5): kick-drift, forces, kick.
// The fictitious accelerations of the moving frame are added to F/m. The second kick takes
// the Coriolis term -2 W x v at the new velocity v(t+dt), solved in closed form: with the
// half-step velocity there instead, the step is only first order in a rotating frame.
#include <Kokkos_Core.hpp>

#include "frame_terms.hpp"
#include "particle_state.hpp"

namespace millfire {

namespace detail {
// Half kick then drift of body i, everything read once and kept in registers; returns
// r(t+dt).
// (Forced inline: called in two branches of the fused kernels, it was otherwise compiled
// as a call per grain.)
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION Vec3 kick_drift_of(const Bodies& b, int i, const FrameTerms& frame, double dt) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  const double inv_m = 1.0 / b.mass(i);
  const Vec3 a = Vec3{inv_m * b.force(i, 0), inv_m * b.force(i, 1), inv_m * b.force(i, 2)} + frame.acceleration(r, v);
  const Vec3 v_half = v + (0.5 * dt) * a;
  const Vec3 r_new = r + dt * v_half;
  b.velocity(i, 0) = v_half.x;
  b.velocity(i, 1) = v_half.y;
  b.velocity(i, 2) = v_half.z;
  b.position(i, 0) = r_new.x;
  b.position(i, 1) = r_new.y;
  b.position(i, 2) = r_new.z;
  return r_new;
}

// v(t+dt) = v(t+dt/2) + dt/2 a(r(t+dt), v(t+dt)). Only the Coriolis term depends on v:
// (I + dt [W]x) v(t+dt) = b with b = v(t+dt/2) + dt/2 (a without Coriolis), whose
// solution is (b - c x b + (c.b) c) / (1 + c.c), c = dt W.
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION void final_half_kick(const Bodies& b, int i, const FrameTerms& frame, double half_dt) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  const double inv_m = 1.0 / b.mass(i);
  const Vec3 a = Vec3{inv_m * b.force(i, 0), inv_m * b.force(i, 1), inv_m * b.force(i, 2)} +
                 frame.acceleration(r, Vec3{});  // zero velocity: no Coriolis term
  const Vec3 rhs = v + half_dt * a;
  const Vec3 c = (2.0 * half_dt) * frame.angular_velocity;
  const Vec3 v_new = (1.0 / (1.0 + dot(c, c))) * (rhs - cross(c, rhs) + dot(c, rhs) * c);
  b.velocity(i, 0) = v_new.x;
  b.velocity(i, 1) = v_new.y;
  b.velocity(i, 2) = v_new.z;
}
}  // namespace detail

// v(t+dt/2) = v(t) + dt/2 a(t);  r(t+dt) = r(t) + dt v(t+dt/2). `frame` is evaluated at t.
template <class ExecSpace, class MemorySpace>
void kick_drift(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt,
                const char* label) {
  Kokkos::parallel_for(label, Kokkos::RangePolicy<ExecSpace>(exec, 0, bodies.size()), KOKKOS_LAMBDA(int i) {
    detail::kick_drift_of(bodies, i, frame, dt);
  });
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt), Coriolis at v(t+dt). `frame` is evaluated at t+dt.
template <class ExecSpace, class MemorySpace>
void kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt,
          const char* label) {
  Kokkos::parallel_for(label, Kokkos::RangePolicy<ExecSpace>(exec, 0, bodies.size()),
                       KOKKOS_LAMBDA(int i) { detail::final_half_kick(bodies, i, frame, 0.5 * dt); });
}

// v *= factor: the settling drag (a numerical device of model.md section 7 only; the
// frictionless model otherwise sloshes for seconds before it comes to rest).
template <class ExecSpace, class MemorySpace>
void damp_velocities(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, double factor) {
  Kokkos::parallel_for("millfire::settling::damp", Kokkos::RangePolicy<ExecSpace>(exec, 0, bodies.size()),
                       KOKKOS_LAMBDA(int i) {
                         for (int d = 0; d < 3; ++d) bodies.velocity(i, d) *= factor;
                       });
}

}  // namespace millfire
