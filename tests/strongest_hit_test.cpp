// The "hardest_hit" ignition start picks the grain that felt the largest ball force; among
// equal forces, the lowest index, on every backend however it splits the range
// (kernels/ball_hits.hpp).
#include "kernels/ball_hits.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

TEST(StrongestHit, JoinKeepsTheLowerIndexOfEqualMaxima) {
  FirstMaximum into{5.0, 80};
  keep_first_maximum(into, FirstMaximum{5.0, 20});
  EXPECT_EQ(into.index, 20);
  keep_first_maximum(into, FirstMaximum{5.0, 90});
  EXPECT_EQ(into.index, 20);
  keep_first_maximum(into, FirstMaximum{6.0, 95});
  EXPECT_EQ(into.index, 95);
  keep_first_maximum(into, FirstMaximum{1.0, 0});
  EXPECT_EQ(into.index, 95);
}

template <class ExecSpace>
class StrongestHitOnBackend : public ::testing::Test {};
TYPED_TEST_SUITE(StrongestHitOnBackend, Backends);

// 200,000 entries whose maximum recurs every 1000 from index 61,999 on: every thread or
// GPU block past the first holds a tie, and the answer is the first of them.
TYPED_TEST(StrongestHitOnBackend, TiesBreakByTheLowestIndex) {
  const int n = 200000;
  Kokkos::View<double*, typename TypeParam::memory_space> force("test::force", n);
  auto host = Kokkos::create_mirror_view(force);
  for (int i = 0; i < n; ++i) host(i) = (i >= 61999 && i % 1000 == 999) ? 7.5 : 1e-3 * (i % 997);
  Kokkos::deep_copy(force, host);
  EXPECT_EQ(strongest_hit(TypeParam(), force), 61999);
  Kokkos::deep_copy(force, 0.0);
  EXPECT_EQ(strongest_hit(TypeParam(), force), -1) << "no grain was hit";
}

}  // namespace
}  // namespace millfire::test
