#pragma once
// The work the vial's motion does on the charge (docs/model.md section 4, "The vial's
// work"), in the vial frame where the walls rest: the power of gravity and of the frame's
// fictitious forces on every body,
//   P_i = m_i (G - A - dW x r_i - W x (W x r_i)) . v_i - I_i dW . w_i
// (the Coriolis force and the spin's -W x w do no work), so that over any span
//   change of kinetic + elastic energy = frame work - dissipated.
// Integrated by the trapezoid rule over the steps: each step's kick-drift pass, which holds
// every body's r(t), v(t) and w(t), adds dt P_i(t) to the body's own sum; the sum starts at
// -dt/2 P_i(t_0), and a total taken at t adds dt/2 P(t). Gathered per body, no atomics: the
// same bits on every backend and thread count.
#include <Kokkos_Core.hpp>

#include "contact_kinematics.hpp"
#include "dissipation.hpp"
#include "flag_dispatch.hpp"
#include "grain_policy.hpp"
#include "particle_state.hpp"
#include "vec3.hpp"
#include "verlet.hpp"

namespace millfire {

// Each body's frame work since the accounting began, J (less dt/2 of its power at the last
// step's start: FrameWork's total adds it). Off (empty) while nobody asks for it.
template <class MemorySpace>
struct FrameWork {
  using view = Kokkos::View<double*, MemorySpace>;
  view powder, balls;
  view partial;  // the totals' chunk sums (scratch)

  FrameWork() = default;
  FrameWork(int grains, int n_balls)
      : powder("millfire::frame_work::powder", grains), balls("millfire::frame_work::balls", n_balls),
        partial("millfire::frame_work::partial", dissipation_chunks(grains > n_balls ? grains : n_balls)) {}
  bool on() const { return powder.extent(0) + balls.extent(0) > 0; }
};

namespace detail {
// Body i's frame power at t, the centre's and the spin's -I dW . w apart, with the frame's
// terms at t (kernels/verlet.hpp: a0 = G - A, P r = -dW x r - W x (W x r)).
template <bool Rotating>
KOKKOS_FORCEINLINE_FUNCTION double centre_frame_power(const KickDriftTerms& t, double m, Vec3 r, Vec3 v) {
  double p = dot(t.a0, v);
  if constexpr (Rotating) p += dot(t.position * r, v);
  return m * p;
}
KOKKOS_FORCEINLINE_FUNCTION double spin_frame_power_lost(const KickDriftTerms& t, double inertia, Vec3 w) {
  return inertia * dot(t.frame_spin_up, w);  // the spin's power is minus this
}

// Body i's frame work over a step from t, added to `work`: dt times the centre's power, then
// less dt times the spin's loss. Two sums of one product each: the compiler contracts them
// the same way in every kernel that calls this (a sum of two products it may contract
// either way), so that every form of the step sums the same bits.
template <bool Rotating, bool Spinning>
KOKKOS_FORCEINLINE_FUNCTION double frame_work_after(double work, const KickDriftTerms& t, double m, double inertia,
                                                    Vec3 r, Vec3 v, Vec3 w) {
  work += t.dt * centre_frame_power<Rotating>(t, m, r, v);
  if constexpr (Spinning) work -= t.dt * spin_frame_power_lost(t, inertia, w);
  return work;
}

// What a kick-drift pass adds to one kind of body's frame work (an empty View: nothing).
template <class View>
struct FrameWorkSink {
  View work;
  KOKKOS_FORCEINLINE_FUNCTION bool on() const { return work.extent(0) > 0; }
  template <bool Rotating, bool Spinning>
  KOKKOS_FORCEINLINE_FUNCTION void add(int i, const KickDriftTerms& t, double m, double inertia, Vec3 r, Vec3 v,
                                       Vec3 w) const {
    work(i) = frame_work_after<Rotating, Spinning>(work(i), t, m, inertia, r, v, w);
  }
};

// No frame work to add.
struct NoFrameWork {
  KOKKOS_FORCEINLINE_FUNCTION bool on() const { return false; }
  template <bool Rotating, bool Spinning>
  KOKKOS_FORCEINLINE_FUNCTION void add(int, const KickDriftTerms&, double, double, Vec3, Vec3, Vec3) const {}
};

// Body i's power at the state the Views hold (whole: no kick pending).
template <bool Rotating, class Bodies>
KOKKOS_FORCEINLINE_FUNCTION double frame_power_of(const Bodies& b, int i, const KickDriftTerms& t) {
  const double m = b.mass(i);
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  const double centre = centre_frame_power<Rotating>(t, m, r, v);
  if (b.spin.extent(0) == 0) return centre;
  const Vec3 w{b.spin(i, 0), b.spin(i, 1), b.spin(i, 2)};
  return centre - spin_frame_power_lost(t, sphere_inertia(m, b.radius(i)), w);
}

// Body i's frame work over a step from the state the Views hold, added to `work(i)`.
template <bool Rotating, class Bodies, class View>
KOKKOS_FORCEINLINE_FUNCTION void add_frame_work_of(const Bodies& b, int i, const KickDriftTerms& t, const View& work) {
  const double m = b.mass(i);
  const Vec3 r{b.position(i, 0), b.position(i, 1), b.position(i, 2)};
  const Vec3 v{b.velocity(i, 0), b.velocity(i, 1), b.velocity(i, 2)};
  if (b.spin.extent(0) == 0) {
    work(i) = frame_work_after<Rotating, false>(work(i), t, m, 0, r, v, {});
  } else {
    const Vec3 w{b.spin(i, 0), b.spin(i, 1), b.spin(i, 2)};
    work(i) = frame_work_after<Rotating, true>(work(i), t, m, sphere_inertia(m, b.radius(i)), r, v, w);
  }
}

// value(k) for k in [0, rows) summed in fixed chunks (dissipation_chunk) and then over the
// chunks in order: the same bits on every backend and thread count.
template <class ExecSpace, class Partial, class Value>
double sum_in_fixed_chunks(const ExecSpace& exec, int rows, const Partial& partial, const Value& value) {
  constexpr int chunk = dissipation_chunk;
  const int chunks = dissipation_chunks(rows);
  if (chunks == 0) return 0;
  Kokkos::parallel_for(
      "millfire::frame_work::chunks", light_policy(exec, chunks), KOKKOS_LAMBDA(int c) {
        const int end = c * chunk + chunk < rows ? c * chunk + chunk : rows;
        double sum = 0;
        for (int k = c * chunk; k < end; ++k) sum += value(k);
        partial(c) = sum;
      });
  const auto host =
      Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), Kokkos::subview(partial, Kokkos::make_pair(0, chunks)));
  double total = 0;
  for (int c = 0; c < chunks; ++c) total += host(c);
  return total;
}

// The bodies' powers at the present state, summed in fixed chunks, W.
template <bool Rotating, class ExecSpace, class MemorySpace, class Partial>
double summed_frame_power(const ExecSpace& exec, const BodyViews<MemorySpace>& b, const KickDriftTerms& t,
                          const Partial& partial) {
  return sum_in_fixed_chunks(
      exec, b.size(), partial, KOKKOS_LAMBDA(int k) { return frame_power_of<Rotating>(b, k, t); });
}

// Each body's sum started at -dt/2 of its power at the present state.
template <bool Rotating, class ExecSpace, class MemorySpace>
void start_sums(const ExecSpace& exec, const BodyViews<MemorySpace>& b, const KickDriftTerms& t,
                const Kokkos::View<double*, MemorySpace>& sums) {
  Kokkos::parallel_for(
      "millfire::frame_work::start", light_policy(exec, b.size()),
      KOKKOS_LAMBDA(int k) { sums(k) = -0.5 * t.dt * frame_power_of<Rotating>(b, k, t); });
}

// A View's entries summed in fixed chunks.
template <class ExecSpace, class MemorySpace, class Partial>
double chunked_sum(const ExecSpace& exec, const Kokkos::View<double*, MemorySpace>& values, const Partial& partial) {
  return sum_in_fixed_chunks(
      exec, static_cast<int>(values.extent(0)), partial, KOKKOS_LAMBDA(int k) { return values(k); });
}
}  // namespace detail

// The frame's power on every body at the present state (no kick pending), W.
template <class ExecSpace, class MemorySpace>
double frame_power(const ExecSpace& exec, const SystemState<MemorySpace>& state, const FrameWork<MemorySpace>& work,
                   const KickDriftTerms& t) {
  return with_flag(t.rotating, [&](auto rotating) {
    constexpr bool R = decltype(rotating)::value;
    return detail::summed_frame_power<R>(exec, state.powder, t, work.partial) +
           detail::summed_frame_power<R>(exec, state.balls, t, work.partial);
  });
}

// Starts the accounting at the present state: every body's sum at -dt/2 of its power.
template <class ExecSpace, class MemorySpace>
void start_frame_work(const ExecSpace& exec, const SystemState<MemorySpace>& state, const FrameWork<MemorySpace>& work,
                      const KickDriftTerms& t) {
  if (!work.on()) return;
  with_flag(t.rotating, [&](auto rotating) {
    constexpr bool R = decltype(rotating)::value;
    detail::start_sums<R>(exec, state.powder, t, work.powder);
    detail::start_sums<R>(exec, state.balls, t, work.balls);
  });
}

// The frame work since the accounting began, J, at the present state (no kick pending):
// the bodies' sums in fixed chunks, and dt/2 of the power now.
template <class ExecSpace, class MemorySpace>
double frame_work_total(const ExecSpace& exec, const SystemState<MemorySpace>& state,
                        const FrameWork<MemorySpace>& work, const KickDriftTerms& t) {
  if (!work.on()) return 0;
  return detail::chunked_sum(exec, work.powder, work.partial) + detail::chunked_sum(exec, work.balls, work.partial) +
         0.5 * t.dt * frame_power(exec, state, work, t);
}

}  // namespace millfire
