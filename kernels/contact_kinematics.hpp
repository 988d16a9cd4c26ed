#pragma once
// The bodies' motion at one contact, as the tangential and rolling laws read it, and what
// a frictional contact gives back (kernels/frictional_contact.hpp).
#include <Kokkos_Core.hpp>

#include "kernel_math.hpp"
#include "vec3.hpp"

namespace millfire {

// n points from body 2 to body 1.
struct ContactKinematics {
  Vec3 normal;
  Vec3 relative_velocity;       // v_1 - v_2, of the centres
  Vec3 arm_spin;                // a_1 w_1 + a_2 w_2 (a wall: a_1 w_1)
  Vec3 relative_spin;           // w_1 - w_2
  double inertia_1, inertia_2;  // the bodies' moments of inertia (a wall: inertia_2 = 0)
  // I_1 I_2 / (I_1 + I_2), I_1 against a wall: what the rolling torque's limit takes.
  KOKKOS_INLINE_FUNCTION double rolling_inertia() const {
    return inertia_2 > 0 ? inertia_1 * inertia_2 / (inertia_1 + inertia_2) : inertia_1;
  }
};

struct FrictionalForce {
  Vec3 force;           // on body 1: F_n n + F_t
  Vec3 n_cross_ft;      // n x F_t
  Vec3 rolling_torque;  // on body 1
};

// The moment of inertia of a solid sphere.
KOKKOS_INLINE_FUNCTION double sphere_inertia(double mass, double radius) { return 0.4 * mass * radius * radius; }

namespace detail {
// A spring kept in the tangent plane as the normal turns: the part along n taken out, the
// length restored. The normal turns by a tiny angle in a step, so with c = (x . n)^2 / |x|^2
// the factor 1 / sqrt(1 - c) is 1 + c/2 to within c^2 (below 1e-16 for any contact that
// lasts several steps).
KOKKOS_FORCEINLINE_FUNCTION Vec3 turned_into_plane(Vec3 x, Vec3 n) {
  const double length_sq = dot(x, x);
  if (length_sq > 0) {
    const double along = dot(x, n);
    x = (1 + 0.5 * along * along / length_sq) * (x - along * n);
  }
  return x;
}

// A spring with a dashpot beside it under Coulomb's limit `cap`: where the spring's own force
// exceeds the cap, the contact slides (the spring, and its stretch with it, shortened to the
// cap; no dashpot); else the spring plus the dashpot, -damping() rate, itself capped.
template <class Damping>
KOKKOS_FORCEINLINE_FUNCTION Vec3 capped_spring_dashpot(Vec3 spring, Vec3& stretch, const Damping& damping, Vec3 rate,
                                                       double cap) {
  const double spring_sq = dot(spring, spring);
  if (spring_sq > cap * cap) {
    const double scale = cap / kmath::sqrt(spring_sq);
    stretch = scale * stretch;
    return scale * spring;
  }
  Vec3 f = spring - damping() * rate;
  const double f_sq = dot(f, f);
  if (f_sq > cap * cap) f = (cap / kmath::sqrt(f_sq)) * f;
  return f;
}
}  // namespace detail

}  // namespace millfire
