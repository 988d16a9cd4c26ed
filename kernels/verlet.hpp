#pragma once
// Velocity Verlet in the vial frame (model.md section 5): kick-drift, forces, kick.
// The fictitious accelerations of the moving frame are added to F/m; the velocity they
// see in the second kick is the half-step one (explicit in the Coriolis term).
#include <Kokkos_Core.hpp>

#include "frame_terms.hpp"
#include "particle_state.hpp"

namespace millfire {

namespace detail {
template <class Bodies>
KOKKOS_INLINE_FUNCTION void half_kick(const Bodies& b, int i, const FrameTerms& frame, double half_dt) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  const double inv_m = 1.0 / b.mass(i);
  const Vec3 a = Vec3{inv_m * b.force(i, 0), inv_m * b.force(i, 1), inv_m * b.force(i, 2)} + frame.acceleration(r, v);
  b.velocity(i, 0) = v.x + half_dt * a.x;
  b.velocity(i, 1) = v.y + half_dt * a.y;
  b.velocity(i, 2) = v.z + half_dt * a.z;
}
}  // namespace detail

// v(t+dt/2) = v(t) + dt/2 a(t);  r(t+dt) = r(t) + dt v(t+dt/2). `frame` is evaluated at t.
template <class ExecSpace, class MemorySpace>
void kick_drift(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt,
                const char* label) {
  Kokkos::parallel_for(label, Kokkos::RangePolicy<ExecSpace>(exec, 0, bodies.size()), KOKKOS_LAMBDA(int i) {
    detail::half_kick(bodies, i, frame, 0.5 * dt);
    for (int d = 0; d < 3; ++d) bodies.position(i, d) += dt * bodies.velocity(i, d);
  });
}

// v(t+dt) = v(t+dt/2) + dt/2 a(t+dt). `frame` is evaluated at t+dt.
template <class ExecSpace, class MemorySpace>
void kick(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, const FrameTerms& frame, double dt,
          const char* label) {
  Kokkos::parallel_for(label, Kokkos::RangePolicy<ExecSpace>(exec, 0, bodies.size()),
                       KOKKOS_LAMBDA(int i) { detail::half_kick(bodies, i, frame, 0.5 * dt); });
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
