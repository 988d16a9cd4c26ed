// Contact detection (docs/model.md section 5): the Verlet list built through the cell grid holds
// exactly the brute-force set of pairs closer than list_radius = interaction + skin, on
// dense and sparse random configurations (including grains slightly outside the grid's
// box, which the grid clamps into its boundary cells); until the two largest displacements
// against the powder's common drift add up to the skin it still holds every pair closer
// than the interaction radius (a block move or one grain thrown far keep the list);
// beyond, the escaped grains' pairs are checked: the list is kept while they are all
// listed and rebuilt when one is not, when a grain moved beyond the grid's reach, or when
// the checks since the build add up to more grains than the list holds.
#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace millfire::test {
namespace {

using PairSet = std::set<std::pair<int, int>>;
using Positions = std::vector<std::array<double, 3>>;

double distance_sq(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}

PairSet brute_force(const Positions& r, double radius) {
  PairSet s;
  for (size_t i = 0; i < r.size(); ++i)
    for (size_t j = 0; j < r.size(); ++j)
      if (i != j && distance_sq(r[i], r[j]) < radius * radius) s.insert({static_cast<int>(i), static_cast<int>(j)});
  return s;
}

// Uniform in the box [-h, h] grown by `outside` on every side.
Positions random_positions(int n, std::array<double, 3> h, double outside, unsigned seed) {
  std::mt19937_64 rng(seed);
  Positions r(n);
  for (auto& p : r)
    for (int d = 0; d < 3; ++d) p[d] = std::uniform_real_distribution<double>(-h[d] - outside, h[d] + outside)(rng);
  return r;
}

template <class ExecSpace>
struct ListUnderTest {
  using memory_space = typename ExecSpace::memory_space;
  using position_view = typename NeighborList<memory_space>::position_view;
  ExecSpace exec;
  NeighborList<memory_space> list;
  position_view position;

  ListUnderTest(const Positions& r, std::array<double, 3> h, double interaction, double skin)
      : list(make_grid_shape({h[0], h[1], h[2]}, interaction + skin), interaction, skin),
        position("test::position", r.size()) {
    upload(r);
    list.build(exec, position);
  }
  void upload(const Positions& r) {
    auto host = Kokkos::create_mirror_view(position);
    for (size_t i = 0; i < r.size(); ++i)
      for (int d = 0; d < 3; ++d) host(i, d) = r[i][d];
    Kokkos::deep_copy(position, host);
  }
  // Every (i, j) in the list, checking that no entry repeats.
  PairSet pairs(int& duplicates) const {
    const auto rows = list.rows();
    auto start = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.start);
    auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.count);
    auto entries = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.entries);
    PairSet s;
    duplicates = 0;
    std::vector<std::pair<int, int>> places;  // [first, end) of every row
    for (size_t i = 0; i < count.extent(0); ++i) {
      places.push_back({start(i), start(i) + count(i)});
      EXPECT_LE(start(i) + count(i), static_cast<int>(entries.extent(0))) << "row " << i << " beyond the list";
      for (int k = 0; k < count(i); ++k)
        if (!s.insert({static_cast<int>(i), entries(start(i) + k)}).second) ++duplicates;
    }
    std::sort(places.begin(), places.end());
    for (size_t k = 1; k < places.size(); ++k) EXPECT_LE(places[k - 1].second, places[k].first) << "two rows overlap";
    return s;
  }
};

template <class ExecSpace>
class NeighborListTest : public ::testing::Test {};
TYPED_TEST_SUITE(NeighborListTest, Backends);

struct Case {
  const char* name;
  int n;
  std::array<double, 3> half_extent;  // m
  double outside;                     // m beyond the box
};
// Interaction 0.7 mm (d_ig), skin 0.1 mm. Dense: ~30 neighbours each (beyond the list's
// initial capacity of 16, so it must grow); sparse: < 1 on average.
const Case cases[] = {{"dense", 1500, {2e-3, 1.5e-3, 1.5e-3}, 0.3e-3},
                      {"sparse", 2000, {20e-3, 10e-3, 10e-3}, 0.5e-3},
                      {"clustered_line", 400, {10e-3, 0.2e-3, 0.2e-3}, 0.1e-3}};
constexpr double interaction = 0.7e-3, skin = 0.1e-3;

TYPED_TEST(NeighborListTest, BuildFindsExactlyTheBruteForcePairs) {
  for (const Case& c : cases) {
    const Positions r = random_positions(c.n, c.half_extent, c.outside, 17);
    ListUnderTest<TypeParam> t(r, c.half_extent, interaction, skin);
    int duplicates = 0;
    const PairSet found = t.pairs(duplicates);
    const PairSet expected = brute_force(r, interaction + skin);
    EXPECT_EQ(duplicates, 0) << c.name;
    EXPECT_EQ(found.size(), expected.size()) << c.name;
    EXPECT_TRUE(found == expected) << c.name;
    EXPECT_GT(expected.size(), static_cast<size_t>(c.n / 10)) << c.name << ": a case with pairs to find";
  }
}

// Every pair closer than the interaction radius in `moved` is in the list.
template <class List>
void expect_every_contact_listed(const List& t, const Positions& moved, const char* name) {
  int duplicates = 0;
  const PairSet listed = t.pairs(duplicates);
  for (const auto& pair : brute_force(moved, interaction))
    EXPECT_TRUE(listed.count(pair)) << name << ": pair " << pair.first << "-" << pair.second << " lost";
}

// Random directions, lengths up to `most` (times a random fraction for 70 % of the grains).
Positions jittered(const Positions& r, double most, std::array<double, 3> shift, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> fraction(0.0, 1.0);
  Positions moved = r;
  for (auto& p : moved) {
    const std::array<double, 3> d{gauss(rng), gauss(rng), gauss(rng)};
    const double len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double step = most * (fraction(rng) < 0.3 ? 1.0 : fraction(rng));
    for (int k = 0; k < 3; ++k) p[k] += shift[k] + step * d[k] / len;
  }
  return moved;
}

TYPED_TEST(NeighborListTest, SmallMovesKeepEveryContactWithoutRebuilding) {
  for (const Case& c : cases) {
    const Positions r = random_positions(c.n, c.half_extent, c.outside, 29);
    ListUnderTest<TypeParam> t(r, c.half_extent, interaction, skin);
    const int builds = t.list.builds();
    // Up to 0.48 skin each: two of them change a separation by at most 0.96 skin, below the
    // skin less the 2 x 1 um margin for the float reference positions.
    Positions moved = jittered(r, 0.48 * skin, {0, 0, 0}, 23);
    t.upload(moved);
    EXPECT_FALSE(t.list.update(t.exec, t.position)) << c.name;
    EXPECT_EQ(t.list.builds(), builds) << c.name;
    expect_every_contact_listed(t, moved, c.name);

    // Two grains moved apart by 0.51 skin each: some separation may have changed by 1.02
    // skin, so the bound fails; rebuilt or kept after checking the two, the list holds
    // every contact, and after a build exactly the brute-force set.
    moved[c.n / 2][0] = r[c.n / 2][0] + 0.51 * skin;
    moved[c.n / 3][0] = r[c.n / 3][0] - 0.51 * skin;
    t.upload(moved);
    if (t.list.update(t.exec, t.position)) {
      EXPECT_EQ(t.list.builds(), builds + 1) << c.name;
      int duplicates = 0;
      EXPECT_TRUE(t.pairs(duplicates) == brute_force(moved, interaction + skin)) << c.name;
    }
    expect_every_contact_listed(t, moved, c.name);
  }
}

TYPED_TEST(NeighborListTest, OneGrainMayMoveAlmostTheSkinAlone) {
  for (const Case& c : cases) {
    const Positions r = random_positions(c.n, c.half_extent, c.outside, 37);
    ListUnderTest<TypeParam> t(r, c.half_extent, interaction, skin);
    const int builds = t.list.builds();
    // One grain thrown 0.97 skin, the rest still: no separation changed by more than that.
    Positions moved = r;
    const int thrown = c.n / 4;
    moved[thrown][1] += 0.97 * skin;
    t.upload(moved);
    EXPECT_FALSE(t.list.update(t.exec, t.position)) << c.name;
    EXPECT_EQ(t.list.builds(), builds) << c.name;
    expect_every_contact_listed(t, moved, c.name);
    // A second grain moving 0.05 skin the other way takes the sum past the skin: the list
    // is kept only if the check of the escaped grain finds its pairs listed.
    moved[thrown + 1][1] -= 0.05 * skin;
    t.upload(moved);
    t.list.update(t.exec, t.position);
    expect_every_contact_listed(t, moved, c.name);
  }
}

TYPED_TEST(NeighborListTest, APowderBedMovingAsABlockKeepsItsList) {
  for (const Case& c : cases) {
    const Positions r = random_positions(c.n, c.half_extent, c.outside, 41);
    ListUnderTest<TypeParam> t(r, c.half_extent, interaction, skin);
    const int builds = t.list.builds();
    // Everything flies 5 skins along the axis and 2 across, with 0.4 skin of jitter: every
    // separation changed by at most 0.8 skin, so the list is still exact.
    const Positions moved = jittered(r, 0.4 * skin, {5 * skin, 2 * skin, 0}, 43);
    t.upload(moved);
    EXPECT_FALSE(t.list.update(t.exec, t.position)) << c.name;
    EXPECT_EQ(t.list.builds(), builds) << c.name;
    expect_every_contact_listed(t, moved, c.name);
    // The drift is remembered for the next test: the same positions pass without a rebuild.
    EXPECT_FALSE(t.list.update(t.exec, t.position)) << c.name;
    EXPECT_NEAR(t.list.drift().x, 5 * skin, 0.4 * skin) << c.name;
    // (The classic test, 2 max|d| > skin, would have rebuilt.) With the jitter doubled,
    // separations may have changed by 1.6 skin: rebuild.
    const Positions shaken = jittered(r, 0.8 * skin, {5 * skin, 2 * skin, 0}, 43);
    t.upload(shaken);
    EXPECT_TRUE(t.list.update(t.exec, t.position)) << c.name;
  }
}

TYPED_TEST(NeighborListTest, CapacityFollowsTheNeedBothWays) {
  const Case& dense = cases[0];
  const Positions packed = random_positions(dense.n, dense.half_extent, 0, 53);
  ListUnderTest<TypeParam> t(packed, cases[1].half_extent, interaction, skin);
  const size_t packed_capacity = t.list.capacity();
  EXPECT_GT(packed_capacity, 16u * dense.n) << "the dense case needs longer rows than the first guess";
  // The same grains spread over a box 8 times wider: a handful of neighbours each.
  Positions spread = packed;
  for (auto& p : spread)
    for (double& x : p) x *= 8;
  t.upload(spread);
  ASSERT_TRUE(t.list.update(t.exec, t.position));  // the first build after the spread measures the need...
  EXPECT_EQ(t.list.capacity(), packed_capacity);
  t.list.build(t.exec, t.position);  // ...and the next one shrinks to it
  const size_t spread_capacity = t.list.capacity();
  EXPECT_LT(3 * spread_capacity, packed_capacity) << packed_capacity << " -> " << spread_capacity;
  int duplicates = 0;
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(spread, interaction + skin));
  EXPECT_EQ(duplicates, 0);
  // And back: the packed state grows it again (rows too short: built again), still exact.
  t.upload(packed);
  ASSERT_TRUE(t.list.update(t.exec, t.position));
  EXPECT_EQ(t.list.capacity(), packed_capacity);
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(packed, interaction + skin));
}

// Grains on a cubic lattice of spacing `a` (the box's corner at -half).
Positions lattice(int per_side, double a) {
  Positions r;
  const double half = 0.5 * a * (per_side - 1);
  for (int x = 0; x < per_side; ++x)
    for (int y = 0; y < per_side; ++y)
      for (int z = 0; z < per_side; ++z) r.push_back({x * a - half, y * a - half, z * a - half});
  return r;
}

// A row is sized from the grain's need at the last build plus room; when the new need fills
// it exactly, the branch-free fill still needs one place for its last candidate. Grains
// 1 and 2 join grain 100 (a larger index, so it is visited after them in its cell) whose
// row was sized for no neighbour at all: the list must still be the brute-force one.
TYPED_TEST(NeighborListTest, ARowFilledByItsNeighboursStaysExact) {
  const Positions r = lattice(6, 3e-3);
  const std::array<double, 3> half{10e-3, 10e-3, 10e-3};
  ListUnderTest<TypeParam> t(r, half, interaction, skin);
  Positions moved = r;
  for (int k : {1, 2}) moved[k] = {r[100][0] + 0.2e-3 * k, r[100][1], r[100][2]};
  t.upload(moved);
  t.list.build(t.exec, t.position);  // rows sized from the last build's need (none)
  int duplicates = 0;
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(moved, interaction + skin));
  EXPECT_EQ(duplicates, 0);
}

// Rows that outgrow their places at a build move to the spare places after the last row and
// are searched again alone; the list is the brute-force one, and no row overlaps another.
// Then so many (every row) that the record and the spare places cannot hold them: a full
// second pass.
TYPED_TEST(NeighborListTest, RowsThatOutgrowTheirPlacesMoveToTheSpare) {
  const Positions r = lattice(6, 3e-3);  // 216 grains, none within the list radius
  const std::array<double, 3> half{10e-3, 10e-3, 10e-3};
  ListUnderTest<TypeParam> t(r, half, interaction, skin);
  Positions moved = r;
  for (int k : {1, 2}) moved[k] = {r[100][0] + 0.2e-3 * k, r[100][1], r[100][2]};  // three rows of 2
  t.upload(moved);
  t.list.build(t.exec, t.position);
  EXPECT_EQ(t.list.rows_moved(), 3);
  int duplicates = 0;
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(moved, interaction + skin));
  EXPECT_EQ(duplicates, 0);
  // Every grain joins a cluster of four: 216 rows of 3 neighbours.
  Positions clustered = r;
  for (size_t i = 0; i < r.size(); ++i)
    clustered[i] = {r[i / 4 * 4][0] + 0.1e-3 * (i % 4), r[i / 4 * 4][1], r[i / 4 * 4][2]};
  t.upload(clustered);
  const long moved_before = t.list.rows_moved();
  t.list.build(t.exec, t.position);
  EXPECT_EQ(t.list.rows_moved(), moved_before) << "a full pass, not a move";
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(clustered, interaction + skin));
  EXPECT_EQ(duplicates, 0);
}

// e_1 + e_2 beyond the skin, but the escaped grains meet nobody new: the check keeps the
// list. Two escaped grains closing on each other past the interaction radius: rebuilt.
TYPED_TEST(NeighborListTest, EscapedGrainsKeepTheListUntilTheyMeetSomeone) {
  const double a = interaction + skin + 10e-6;  // neighbours just outside the list radius
  const Positions r = lattice(8, a);
  const std::array<double, 3> half{5 * a, 5 * a, 5 * a};
  ListUnderTest<TypeParam> t(r, half, interaction, skin);
  int duplicates = 0;
  ASSERT_EQ(t.pairs(duplicates).size(), 0u) << "no grain lists another";
  const int builds = t.list.builds();
  // Two grains 0.6 skin along +y (past the escape distance, their sum past the skin),
  // staying a lattice spacing less 0.6 skin from everyone: no one inside the interaction radius.
  Positions moved = r;
  moved[100][1] += 0.6 * skin;
  moved[300][1] += 0.6 * skin;
  t.upload(moved);
  EXPECT_FALSE(t.list.update(t.exec, t.position));
  EXPECT_EQ(t.list.builds(), builds);
  expect_every_contact_listed(t, moved, "escaped, alone");
  // Neighbours 100 and 101 (along z) each 0.6 skin toward the other: 1.2 skin closer, inside
  // the interaction radius and not listed.
  moved = r;
  moved[100][2] += 0.6 * skin;
  moved[101][2] -= 0.6 * skin;
  t.upload(moved);
  EXPECT_TRUE(t.list.update(t.exec, t.position));
  EXPECT_EQ(t.list.builds(), builds + 1);
  EXPECT_TRUE(t.pairs(duplicates) == brute_force(moved, interaction + skin));
  expect_every_contact_listed(t, moved, "escaped, met");
}

// The check is trusted only so far: a grain that moved more than the grid's cells can
// cover forces a rebuild even alone, and so do checks that add up to more grains than the
// list holds (a build would have been cheaper).
TYPED_TEST(NeighborListTest, EscapeChecksHaveTheirLimits) {
  const double a = 3e-3;  // far apart: nobody ever meets
  const Positions r = lattice(6, a);
  const std::array<double, 3> half{4 * a, 4 * a, 4 * a};
  ListUnderTest<TypeParam> t(r, half, interaction, skin);
  const int builds = t.list.builds();
  const double cell = t.list.grid().shape().cell_size;
  // One grain thrown beyond the reach of the build's cells (cell - interaction radius).
  Positions moved = r;
  moved[7][0] += 1.2 * (cell - interaction);
  moved[8][0] += 0.6 * skin;
  t.upload(moved);
  EXPECT_TRUE(t.list.update(t.exec, t.position)) << "beyond the cells' reach";
  EXPECT_EQ(t.list.builds(), builds + 1);
  // Grains 0.6 skin along a direction of their own, meeting no one. Every grain: more
  // escapes than a check takes (a quarter of the grains), rebuilt.
  auto scatter = [&](int every) {
    Positions out = moved;
    const Positions dir = jittered(moved, 1.0, {0, 0, 0}, 61);
    for (size_t i = 0; i < moved.size(); i += every) {
      const double dx = dir[i][0] - moved[i][0], dy = dir[i][1] - moved[i][1], dz = dir[i][2] - moved[i][2];
      const double len = std::sqrt(dx * dx + dy * dy + dz * dz);
      for (int k = 0; k < 3; ++k) out[i][k] += 0.6 * skin * (k == 0 ? dx : k == 1 ? dy : dz) / len;
    }
    return out;
  };
  t.upload(scatter(1));
  EXPECT_TRUE(t.list.update(t.exec, t.position)) << "more escapes than a check takes";
  EXPECT_EQ(t.list.builds(), builds + 2);
  // Every 8th grain (27 of 216): checked and kept, step after step, until the escapes
  // checked since the build would pass 216: after 8 checks the 9th test rebuilds.
  t.upload(moved);
  t.list.build(t.exec, t.position);
  t.upload(scatter(8));
  for (int k = 0; k < 8; ++k) EXPECT_FALSE(t.list.update(t.exec, t.position)) << "check " << k + 1;
  EXPECT_EQ(t.list.builds(), builds + 3);
  EXPECT_TRUE(t.list.update(t.exec, t.position)) << "over budget";
  EXPECT_EQ(t.list.builds(), builds + 4);
}

// A diverged run stops at the rebuild test with a clear error instead of going on with
// NaN positions (NaN compares false, so no bound would ever fail by itself).
TYPED_TEST(NeighborListTest, ANonFinitePositionStopsTheRun) {
  const Positions r = lattice(4, 3e-3);
  ListUnderTest<TypeParam> t(r, {10e-3, 10e-3, 10e-3}, interaction, skin);
  Positions broken = r;
  broken[5][1] = std::nan("");
  t.upload(broken);
  EXPECT_THROW(t.list.update(t.exec, t.position), std::runtime_error);
}

// The grid's own invariant: every grain appears once, in the bucket of its cell, and its
// slot carries that cell and its position (in single precision).
TYPED_TEST(NeighborListTest, CellGridHoldsEveryGrainOnce) {
  const Case& c = cases[0];
  const Positions r = random_positions(c.n, c.half_extent, c.outside, 31);
  ListUnderTest<TypeParam> t(r, c.half_extent, interaction, skin);
  const auto& grid = t.list.grid();
  auto start = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.bucket_start());
  auto members = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.slot_particle());
  auto cell = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.slot_cell());
  auto at = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), grid.slot_position());
  const GridShape& g = grid.shape();
  std::vector<int> seen(c.n, 0);
  const int buckets = static_cast<int>(grid.bucket_mask()) + 1;
  ASSERT_EQ(start(buckets), c.n);
  for (int b = 0; b < buckets; ++b)
    for (int a = start(b); a < start(b + 1); ++a) {
      const int i = members(a);
      ++seen[i];
      int ix, iy, iz;
      g.cell_coordinates({r[i][0], r[i][1], r[i][2]}, ix, iy, iz);
      EXPECT_EQ(cell(a), g.flat(ix, iy, iz));
      for (int d = 0; d < 3; ++d) EXPECT_EQ(at(a, d), static_cast<float>(r[i][d]));
      EXPECT_EQ(CellGrid<typename TypeParam::memory_space>::bucket_of(cell(a), grid.bucket_mask()),
                static_cast<unsigned>(b));
      if (a > start(b)) {
        EXPECT_LT(members(a - 1), i);  // index order inside a bucket
      }
    }
  for (int i = 0; i < c.n; ++i) EXPECT_EQ(seen[i], 1);
}

// The host's blocked search of a row (kernels/neighbor_row_fill.hpp) writes what the
// one-by-one search a GPU runs writes: the same count and, where the row fits, the same
// neighbours in the same order, for rows too short by any margin and in a grid whose cells
// outnumber its buckets (the sparse case: other cells' grains inside a run's slots).
TEST(NeighborRowFill, TheBlockedSearchWritesTheRowsOfTheOneByOneSearch) {
  using Host = Kokkos::DefaultHostExecutionSpace;
  int fitting = 0, overflowing = 0;
  for (const Case& c : cases) {
    const Positions r = random_positions(c.n, c.half_extent, c.outside, 23);
    ListUnderTest<Host> t(r, c.half_extent, interaction, skin);
    const auto cells = t.list.grid().search();
    const double radius_sq = t.list.list_radius() * t.list.list_radius();
    if (std::string(c.name) == "sparse") {
      EXPECT_GT(cells.shape.cell_count(), static_cast<int>(cells.mask) + 1)
          << "a grid whose buckets hold several cells";
    }
    for (int a = 0; a < c.n; ++a) {
      const int i = cells.slot_particle(a);
      const Vec3 ri{cells.slot_position(a, 0), cells.slot_position(a, 1), cells.slot_position(a, 2)};
      for (const int capacity : {1, 2, 3, 5, 8, 17, 64, 400}) {
        std::vector<int> one(capacity, -7), blocked(capacity, -7);
        const int found = detail::fill_row_one_by_one(cells, i, ri, radius_sq, one.data(), capacity);
        ASSERT_EQ(detail::fill_row_in_blocks(cells, i, ri, radius_sq, blocked.data(), capacity), found)
            << c.name << ", grain " << i << ", " << capacity << " places";
        if (found + 1 > capacity) {
          ++overflowing;
          continue;
        }
        ++fitting;
        for (int k = 0; k < found; ++k)
          ASSERT_EQ(blocked[k], one[k]) << c.name << ", grain " << i << ", place " << k << " of " << found;
      }
    }
  }
  EXPECT_GT(fitting, 1000);
  EXPECT_GT(overflowing, 1000);
}

}  // namespace
}  // namespace millfire::test
