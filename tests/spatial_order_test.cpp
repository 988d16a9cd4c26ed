// Renumbering the powder in space order (kernels/spatial_order.hpp) is invisible from the
// host: with the renumbering at every list build, the same run gives every grain (by its
// own number) the same trajectory as without it, to the rounding of the reordered force
// sums; the ignited grain and the grain the ball hit hardest are the same grains. The
// Morton order itself is a permutation, the same on every backend, and puts grains near in
// space near in memory.
#include "kernels/spatial_order.hpp"

#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "engine/simulation.hpp"
#include "kernels/counting_sort.hpp"
#include "model/config.hpp"
#include "model/config_override.hpp"
#include "test_paths.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

struct Outcome {
  HostState state;
  int hardest_hit = -1;
};

Outcome run_small_case(int reorder_every_builds) {
  const std::string text = apply_overrides(read_text_file(source_file("configs/small_test.toml")),
                                           {"neighbors.reorder_every_builds=" + std::to_string(reorder_every_builds)});
  const RunConfig config = parse_config(text, "small_test.toml");
  auto sim = make_simulation(config, "serial");
  sim->settle();  // a bed: grains in contact, the force sums' order matters
  sim->track_ball_hits(true);
  sim->steps(500);
  sim->ignite(17);
  // Not much longer: the last bits the order changes grow 30-500x every 200 steps in this bed
  // (a ball hitting it), and past 2000 steps one contact's onset had moved them to 2e-7 m
  // in a build with fused multiply-adds (1200 steps: 2e-18 m generic, 1e-15 m with them).
  sim->steps(1200);
  Outcome o;
  o.hardest_hit = sim->hardest_hit_particle();
  o.state = sim->copy_state(StateParts::bodies_and_velocities);
  return o;
}

TEST(SpatialOrder, RenumberingKeepsEveryGrainsIdentity) {
  const Outcome plain = run_small_case(0), renumbered = run_small_case(1);
  const auto& a = plain.state.powder_position;
  const auto& b = renumbered.state.powder_position;
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  EXPECT_LT(worst, 1e-9) << "a grain's trajectory changed beyond rounding";
  EXPECT_FALSE(a == b) << "not renumbered: the force sums' order should have changed the last bits";
  EXPECT_EQ(plain.state.powder_radius, renumbered.state.powder_radius);
  // The ignited grain is grain 17 in both, at the same time.
  EXPECT_GE(plain.state.ignition_time[17], 0.0);
  EXPECT_EQ(plain.state.ignition_time[17], renumbered.state.ignition_time[17]);
  EXPECT_EQ(plain.state.ignition_time, renumbered.state.ignition_time);
  ASSERT_GE(plain.hardest_hit, 0) << "the ball hit some grain";
  EXPECT_EQ(plain.hardest_hit, renumbered.hardest_hit);
}

TEST(SpatialOrder, MortonCodesInterleaveTheAxes) {
  EXPECT_EQ(morton_code(0, 0, 0), 0u);
  EXPECT_EQ(morton_code(1, 0, 0), 1u);
  EXPECT_EQ(morton_code(0, 1, 0), 2u);
  EXPECT_EQ(morton_code(0, 0, 1), 4u);
  EXPECT_EQ(morton_code(3, 3, 3), 63u);
  EXPECT_EQ(morton_code(2, 0, 0), 8u);
  EXPECT_EQ(morton_code((1 << 21) - 1, 0, 0), 0x1249249249249249ull);
}

// Items sorted by bin(i) into `bins` bins: (bin starts, members) on the host.
using HostIndices = Kokkos::View<int*, Kokkos::HostSpace>;
template <class ExecSpace, class Bins>
std::pair<HostIndices, HostIndices> sorted_into_bins(const Bins& bin, int bins, int one_pass_up_to) {
  const int n = static_cast<int>(bin.extent(0));
  Kokkos::View<int*, typename ExecSpace::memory_space> start("start", bins + 1), members("members", n);
  sort_into_bins(
      ExecSpace(), "millfire::test::sort", n, KOKKOS_LAMBDA(int i) { return bin(i); }, start, members, one_pass_up_to);
  return std::make_pair(Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), start),
                        Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), members));
}

template <class ExecSpace>
class SpatialOrderOnBackend : public ::testing::Test {};
TYPED_TEST_SUITE(SpatialOrderOnBackend, Backends);

// 20,000 grains at random in a 40 mm box with 0.9 mm cells: the order is a permutation,
// the same as Serial's, and consecutive grains in it lie far closer than in index order.
// The counting sort's one pass on the host (small sorts) and its parallel kernels give the
// same starts and the same members, each bin in increasing item order.
TYPED_TEST(SpatialOrderOnBackend, CountingSortInOnePassMatchesTheParallelSort) {
  const int n = 5000, bins = 700;
  Kokkos::View<int*, typename TypeParam::memory_space> bin("bin", n);
  auto h = Kokkos::create_mirror_view(bin);
  std::mt19937 rng(5);
  for (int i = 0; i < n; ++i) h(i) = static_cast<int>(rng() % (i % 3 == 0 ? 40 : bins));  // crowded bins too
  Kokkos::deep_copy(bin, h);
  const auto one = sorted_into_bins<TypeParam>(bin, bins, n), parallel = sorted_into_bins<TypeParam>(bin, bins, 0);
  int differing = 0;
  for (int b = 0; b <= bins; ++b) differing += one.first(b) != parallel.first(b);
  for (int a = 0; a < n; ++a) differing += one.second(a) != parallel.second(a);
  EXPECT_EQ(differing, 0);
  EXPECT_EQ(one.first(bins), n);
  for (int b = 0; b < bins; ++b)
    for (int a = one.first(b); a < one.first(b + 1); ++a) {
      EXPECT_EQ(h(one.second(a)), b);
      if (a > one.first(b)) {
        EXPECT_LT(one.second(a - 1), one.second(a));
      }
    }
}

TYPED_TEST(SpatialOrderOnBackend, MortonOrderIsAPermutationThatKeepsNeighboursNear) {
  using memory_space = typename TypeParam::memory_space;
  const int n = 20000;
  const GridShape g = make_grid_shape({20e-3, 20e-3, 20e-3}, 0.9e-3);
  Kokkos::View<double* [3], Kokkos::LayoutRight, memory_space> position("test::position", n);
  auto host = Kokkos::create_mirror_view(position);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-20e-3, 20e-3);
  for (int i = 0; i < n; ++i)
    for (int d = 0; d < 3; ++d) host(i, d) = u(rng);
  Kokkos::deep_copy(position, host);
  const auto order =
      Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), space_filling_order(TypeParam(), position, g));
  const auto serial_position = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), position);
  const auto serial_order = space_filling_order(Kokkos::Serial(), serial_position, g);
  std::vector<int> seen(n, 0);
  for (int k = 0; k < n; ++k) {
    ASSERT_GE(order(k), 0);
    ASSERT_LT(order(k), n);
    ++seen[order(k)];
    EXPECT_EQ(order(k), serial_order(k)) << "position " << k;
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), n) << "not a permutation";
  const auto gap = [&](int a, int b) {
    double s = 0;
    for (int d = 0; d < 3; ++d) s += (host(a, d) - host(b, d)) * (host(a, d) - host(b, d));
    return std::sqrt(s);
  };
  double along_curve = 0, by_index = 0;
  for (int k = 1; k < n; ++k) {
    along_curve += gap(order(k - 1), order(k));
    by_index += gap(k - 1, k);
  }
  EXPECT_LT(along_curve, 0.2 * by_index) << along_curve / n << " m against " << by_index / n << " m";
}

}  // namespace
}  // namespace millfire::test
