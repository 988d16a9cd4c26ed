// The kicks' fused and translation-only forms (kernels/verlet.hpp, kernels/fused_step.hpp)
// against the plain ones they stand in for: the closing kick and the next kick-drift done
// in one pass give the bits of the two passes, and in a frame that does not rotate the
// form without the matrix products gives the values of the full one.
#include <cmath>
#include <cstring>
#include <random>

#include "kernels/fused_step.hpp"
#include "plain_step.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

constexpr int bodies = 257;
constexpr double dt = 5e-6;

template <class ExecSpace>
BodyViews<typename ExecSpace::memory_space> random_bodies(unsigned seed) {
  BodyViews<typename ExecSpace::memory_space> b("millfire::test::kick_forms", bodies);
  auto r = Kokkos::create_mirror_view(b.position);
  auto v = Kokkos::create_mirror_view(b.velocity);
  auto f = Kokkos::create_mirror_view(b.force);
  auto m = Kokkos::create_mirror_view(b.mass);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < bodies; ++i) {
    for (int d = 0; d < 3; ++d) {
      r(i, d) = 0.02 * u(rng);
      v(i, d) = 3 * u(rng);
      f(i, d) = 1e-3 * u(rng);
    }
    m(i) = 7e-7 * (1.5 + u(rng));
  }
  Kokkos::deep_copy(b.position, r);
  Kokkos::deep_copy(b.velocity, v);
  Kokkos::deep_copy(b.force, f);
  Kokkos::deep_copy(b.mass, m);
  return b;
}

FrameTerms rotating_frame() {
  FrameTerms f;
  f.origin_acceleration = {120.0, -35.0, 8.0};
  f.angular_velocity = {3.0, -40.0, 12.0};
  f.angular_acceleration = {900.0, 150.0, -2400.0};
  f.gravity = {0.0, -3.1, -9.3};
  return f;
}
FrameTerms translating_frame() {
  FrameTerms f = rotating_frame();
  f.angular_velocity = {};
  f.angular_acceleration = {};
  return f;
}

// The same bodies spinning: radii, spins and torques too.
template <class ExecSpace>
BodyViews<typename ExecSpace::memory_space> random_spinning_bodies(unsigned seed) {
  auto b = random_bodies<ExecSpace>(seed);
  b.allocate_rotation("millfire::test::kick_forms");
  auto a = Kokkos::create_mirror_view(b.radius);
  auto w = Kokkos::create_mirror_view(b.spin);
  auto t = Kokkos::create_mirror_view(b.torque);
  std::mt19937 rng(seed + 1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < bodies; ++i) {
    a(i) = 3e-4 * (1.5 + u(rng));
    for (int d = 0; d < 3; ++d) {
      w(i, d) = 2e3 * u(rng);
      t(i, d) = 1e-7 * u(rng);
    }
  }
  Kokkos::deep_copy(b.radius, a);
  Kokkos::deep_copy(b.spin, w);
  Kokkos::deep_copy(b.torque, t);
  return b;
}

template <class View>
auto on_host(const View& v) {
  return Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
}

// Positions and velocities of `a` and `b` equal (bitwise: `bits`; else as values, so that
// +0 and -0 agree).
template <class Bodies>
void expect_same_state(const Bodies& a, const Bodies& b, bool bits, const char* what) {
  const auto ra = on_host(a.position), rb = on_host(b.position), va = on_host(a.velocity), vb = on_host(b.velocity);
  int differing = 0;
  for (int i = 0; i < bodies; ++i)
    for (int d = 0; d < 3; ++d) {
      if (bits ? std::memcmp(&ra(i, d), &rb(i, d), sizeof(double)) != 0 : ra(i, d) != rb(i, d)) ++differing;
      if (bits ? std::memcmp(&va(i, d), &vb(i, d), sizeof(double)) != 0 : va(i, d) != vb(i, d)) ++differing;
    }
  EXPECT_EQ(differing, 0) << what;
}

// The kernels under comparison, each a named function: CUDA's extended lambdas cannot live
// in a test body (gtest makes it a private member function).
template <class ExecSpace, class Bodies>
void closing_kick_then_kick_drift(const Bodies& b, const ClosingKickTerms& closing, const KickDriftTerms& drift) {
  Kokkos::parallel_for(
      "millfire::test::two_passes", Kokkos::RangePolicy<ExecSpace>(0, bodies), KOKKOS_LAMBDA(int i) {
        detail::final_half_kick(b, i, closing);
        detail::kick_drift_of(b, i, drift);
      });
}
template <bool Rotating, class ExecSpace, class Bodies>
void close_then_kick_drift_in_one_pass(const Bodies& b, const ClosingKickTerms& closing, const KickDriftTerms& drift) {
  Kokkos::parallel_for(
      "millfire::test::one_pass", Kokkos::RangePolicy<ExecSpace>(0, bodies),
      KOKKOS_LAMBDA(int i) { detail::close_then_kick_drift_of<Rotating>(b, i, closing, drift); });
}
template <bool Rotating, class ExecSpace, class Bodies>
void kick_drift_then_closing_kick(const Bodies& b, const KickDriftTerms& drift, const ClosingKickTerms& closing) {
  Kokkos::parallel_for(
      "millfire::test::kick_drift_then_closing_kick", Kokkos::RangePolicy<ExecSpace>(0, bodies), KOKKOS_LAMBDA(int i) {
        detail::kick_drift_of<Rotating>(b, i, drift);
        detail::final_half_kick<Rotating>(b, i, closing);
      });
}
template <bool Rotating, class ExecSpace, class Bodies>
void kick_drift_only(const Bodies& b, const KickDriftTerms& drift) {
  Kokkos::parallel_for(
      "millfire::test::kick_drift", Kokkos::RangePolicy<ExecSpace>(0, bodies),
      KOKKOS_LAMBDA(int i) { detail::kick_drift_of<Rotating>(b, i, drift); });
}

// The spins' closing kick and next half kick as the plain step launches them (a kernel
// each, through memory) and as the fused step's deferred form does them (one pass).
template <class ExecSpace, class Bodies>
void spin_kicks_in_two_launches(const Bodies& b, const FrameTerms& frame) {
  spin_closing_kick(ExecSpace(), b, frame, dt);
  spin_half_kick(ExecSpace(), b, frame, dt);
  closing_kick_then_kick_drift<ExecSpace>(b, closing_kick_terms(frame, dt), kick_drift_terms(frame, dt));
}
template <class ExecSpace, class Bodies>
void spin_kicks_in_one_pass(const Bodies& b, const ClosingKickTerms& closing, const KickDriftTerms& drift) {
  Kokkos::parallel_for(
      "millfire::test::spin_one_pass", Kokkos::RangePolicy<ExecSpace>(0, bodies),
      KOKKOS_LAMBDA(int i) { detail::close_then_kick_drift_body<true, true>(b, i, closing, drift); });
}

template <class ExecSpace>
class KickForms : public ::testing::Test {};
TYPED_TEST_SUITE(KickForms, Backends);

TYPED_TEST(KickForms, ClosingKickFusedWithTheNextKickDriftGivesTheSameBits) {
  for (const FrameTerms& frame : {rotating_frame(), translating_frame()}) {
    const auto closing = closing_kick_terms(frame, dt);
    const auto drift = kick_drift_terms(frame, dt);
    const auto two_passes = random_bodies<TypeParam>(7), one_pass = random_bodies<TypeParam>(7);
    closing_kick_then_kick_drift<TypeParam>(two_passes, closing, drift);
    if (drift.rotating)
      close_then_kick_drift_in_one_pass<true, TypeParam>(one_pass, closing, drift);
    else
      close_then_kick_drift_in_one_pass<false, TypeParam>(one_pass, closing, drift);
    expect_same_state(two_passes, one_pass, drift.rotating, drift.rotating ? "rotating frame" : "translating frame");
  }
}

TYPED_TEST(KickForms, SpinKicksInTheFusedPassGiveTheBitsOfTheirOwnLaunches) {
  const FrameTerms frame = rotating_frame();
  const auto own = random_spinning_bodies<TypeParam>(5), fused = random_spinning_bodies<TypeParam>(5);
  spin_kicks_in_two_launches<TypeParam>(own, frame);
  spin_kicks_in_one_pass<TypeParam>(fused, closing_kick_terms(frame, dt), kick_drift_terms(frame, dt));
  const auto a = on_host(own.spin), b = on_host(fused.spin),
             before = on_host(random_spinning_bodies<TypeParam>(5).spin);
  int differing = 0, moved = 0;
  for (int i = 0; i < bodies; ++i)
    for (int d = 0; d < 3; ++d) {
      differing += std::memcmp(&a(i, d), &b(i, d), sizeof(double)) != 0;
      moved += a(i, d) != before(i, d);
    }
  EXPECT_EQ(differing, 0);
  EXPECT_GT(moved, 0);
  expect_same_state(own, fused, true, "centres beside the spins");
}

TYPED_TEST(KickForms, TranslationOnlyFormMatchesTheFullFormWhenTheFrameDoesNotRotate) {
  EXPECT_TRUE(kick_drift_terms(rotating_frame(), dt).rotating);
  EXPECT_TRUE(closing_kick_terms(rotating_frame(), dt).rotating);
  FrameTerms spun_up = translating_frame();
  spun_up.angular_acceleration.z = 1e-12;  // at rest, but not for long
  EXPECT_TRUE(kick_drift_terms(spun_up, dt).rotating);
  const auto drift = kick_drift_terms(translating_frame(), dt);
  const auto closing = closing_kick_terms(translating_frame(), dt);
  ASSERT_FALSE(drift.rotating);
  ASSERT_FALSE(closing.rotating);
  const auto full = random_bodies<TypeParam>(11), short_form = random_bodies<TypeParam>(11);
  kick_drift_then_closing_kick<true, TypeParam>(full, drift, closing);
  kick_drift_then_closing_kick<false, TypeParam>(short_form, drift, closing);
  expect_same_state(full, short_form, false, "kick-drift then closing kick");
  // And the short form is not the full one in a rotating frame (the test can fail).
  const auto spin_drift = kick_drift_terms(rotating_frame(), dt);
  const auto spin_full = random_bodies<TypeParam>(11), spin_short = random_bodies<TypeParam>(11);
  kick_drift_only<true, TypeParam>(spin_full, spin_drift);
  kick_drift_only<false, TypeParam>(spin_short, spin_drift);
  const auto a = on_host(spin_full.velocity), b = on_host(spin_short.velocity);
  EXPECT_NE(a(0, 0), b(0, 0));
}

}  // namespace
}  // namespace millfire::test
