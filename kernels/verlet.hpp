#pragma once
// Velocity Verlet in the vial frame (docs/model.md section 5): kick-drift, forces, kick.
// The fictitious accelerations of the moving frame are added to F/m. The second kick takes
// the Coriolis term -2 W x v at the new velocity v(t+dt), solved in closed form: with the
// half-step velocity there instead, the step is only first order in a rotating frame.
#include <Kokkos_Core.hpp>

#include "frame_terms.hpp"
#include "grain_policy.hpp"
#include "particle_state.hpp"
#include "vec3.hpp"

namespace millfire {

// The frame's part of dv/dt is affine in r and v (kernels/frame_terms.hpp):
//   G - A - dW x r - 2 W x v - W x (W x r) = a0 + P r + V v,
//   a0 = G - A,  P = -[dW]x - (W W^T - |W|^2 I),  V = -2 [W]x,
// so the host folds the frame into a0, P and V once per step and a kick costs two
// matrix-vector products per body instead of four cross products.
struct KickDriftTerms {
  Vec3 a0;
  Mat3 position, velocity;  // P, V
  double dt = 0;
  bool rotating = true;            // false: W = dW = 0, so P = V = 0
  Vec3 frame_spin, frame_spin_up;  // W, dW: the spins' half kick (kernels/spin.hpp)
};
// The closing kick solves (I + [c]x) v(t+dt) = b, c = dt W, once for every body:
//   v(t+dt) = S b,  S = (I - [c]x + c c^T) / (1 + c.c).
struct ClosingKickTerms {
  Vec3 a0;
  Mat3 position, solve;  // P, S
  double half_dt = 0;
  bool rotating = true;  // false: W = dW = 0, so P = 0 and S = I
  // The spins' closing kick (kernels/spin.hpp) solves (I + [c]x) w(t+dt) = b, c = dt/2 W:
  Vec3 spin_solve_axis, frame_spin_up;  // c, dW
  double spin_solve_axis_sq = 0;        // c.c
  double spin_solve_norm = 1;           // 1 / (1 + c.c)
};
KickDriftTerms kick_drift_terms(const FrameTerms& frame, double dt);
ClosingKickTerms closing_kick_terms(const FrameTerms& frame, double dt);

namespace detail {
// Each kick comes in two forms: Rotating = false for a frame with W = dW = 0 (a vial that
// only translates, as in the axial shaking of the peer benchmark), where P and V are zero
// and S the identity, so the three matrix products (half the kick's arithmetic) drop out. Adding the zero products
// would change no bit of a result but the sign of an exact zero.

// F_i / m_i + a0: the part of body i's acceleration every kick form shares.
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION Vec3 force_per_mass_plus(const Bodies& b, int i, const Vec3& a0) {
  const double inv_m = 1.0 / b.mass(i);
  return Vec3{inv_m * b.force(i, 0), inv_m * b.force(i, 1), inv_m * b.force(i, 2)} + a0;
}

// The half kick with acceleration a and the drift of body i from (r, v); stores and
// returns r(t+dt).
template <class Bodies>
KOKKOS_FORCEINLINE_FUNCTION Vec3 drift_from(const Bodies& b, int i, const Vec3& r, const Vec3& v, const Vec3& a,
                                            double dt) {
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

// What a kick sees of body i's state at t, r(t) and v(t), when nobody looks (the frame
// work's accounting looks: kernels/frame_work.hpp).
struct UnseenState {
  KOKKOS_FORCEINLINE_FUNCTION void operator()(Vec3, Vec3) const {}
};

// Half kick then drift of body i, everything read once and kept in registers; returns
// r(t+dt). `seen(r, v)` gets the state at t.
// (Forced inline: the fused kernels call it in two branches, where a call per grain would
// cost more than its body.)
template <bool Rotating = true, class Bodies, class Seen = UnseenState>
KOKKOS_FORCEINLINE_FUNCTION Vec3 kick_drift_of(const Bodies& b, int i, const KickDriftTerms& t,
                                               const Seen& seen = Seen{}) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  seen(r, v);
  Vec3 a = force_per_mass_plus(b, i, t.a0);
  if constexpr (Rotating) a = a + t.position * r + t.velocity * v;
  return drift_from(b, i, r, v, a, t.dt);
}

// v(t+dt) = v(t+dt/2) + dt/2 a(r(t+dt), v(t+dt)). Only the Coriolis term depends on v:
// (I + dt [W]x) v(t+dt) = b with b = v(t+dt/2) + dt/2 (a without Coriolis), solved by S.
template <bool Rotating = true, class Bodies>
KOKKOS_FORCEINLINE_FUNCTION void final_half_kick(const Bodies& b, int i, const ClosingKickTerms& t) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  Vec3 a = force_per_mass_plus(b, i, t.a0);
  if constexpr (Rotating) a = a + t.position * r;
  Vec3 v_new = v + t.half_dt * a;
  if constexpr (Rotating) v_new = t.solve * v_new;
  b.velocity(i, 0) = v_new.x;
  b.velocity(i, 1) = v_new.y;
  b.velocity(i, 2) = v_new.z;
}

// The closing kick of one step then the kick-drift of the next, for body i, in one pass:
// both use the same force F(t) and terms of the same frame (at t), so a0 + P r is formed
// once and v(t) stays in registers. The same arithmetic as final_half_kick followed by
// kick_drift_of, in the same order: the same bits. `seen(r, v)` gets the state at t.
template <bool Rotating = true, class Bodies, class Seen = UnseenState>
KOKKOS_FORCEINLINE_FUNCTION Vec3 close_then_kick_drift_of(const Bodies& b, int i, const ClosingKickTerms& close,
                                                          const KickDriftTerms& drift, const Seen& seen = Seen{}) {
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v_half_before{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  Vec3 a_of_r = force_per_mass_plus(b, i, drift.a0);
  if constexpr (Rotating) a_of_r = a_of_r + drift.position * r;
  Vec3 v = v_half_before + close.half_dt * a_of_r;
  Vec3 a = a_of_r;
  if constexpr (Rotating) {
    v = close.solve * v;
    a = a + drift.velocity * v;
  }
  seen(r, v);
  return drift_from(b, i, r, v, a, drift.dt);
}
}  // namespace detail

// v *= factor (and the spins): the settling drag (a numerical device of docs/model.md section 7 only;
// grains without friction otherwise slosh for seconds before they come to rest).
template <class ExecSpace, class MemorySpace>
void damp_velocities(const ExecSpace& exec, const BodyViews<MemorySpace>& bodies, double factor) {
  Kokkos::parallel_for(
      "millfire::settling::damp", light_policy(exec, bodies.size()), KOKKOS_LAMBDA(int i) {
        for (int d = 0; d < 3; ++d) bodies.velocity(i, d) *= factor;
      });
  if (bodies.spin.extent(0) > 0)
    Kokkos::parallel_for(
        "millfire::settling::damp_spin", light_policy(exec, bodies.size()), KOKKOS_LAMBDA(int i) {
          for (int d = 0; d < 3; ++d) bodies.spin(i, d) *= factor;
        });
}

}  // namespace millfire
