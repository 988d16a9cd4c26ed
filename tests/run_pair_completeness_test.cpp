// No pair missed in a real run (docs/model.md section 5): the shaken spex8000 case with a few
// hundred grains, the ball and the reaction on, stepped by the simulation's own step
// (SimulationOn, with its fused kernels, the list's rebuild test, the escape check and the
// renumbering along the Morton curve), is checked after every step against brute force:
// every pair of grains closer than the interaction radius (overlapping, or within the
// ignition distance) must be in both grains' rows of the neighbour list.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "engine/simulation_on.hpp"
#include "model/neighbor_reach.hpp"
#include "shaken_case.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

struct Audit {
  long steps = 0, near_pairs = 0, overlapping_pairs = 0, missed = 0;
  std::string first_miss;
};

template <class ExecSpace>
void audit_step(const SimulationOn<ExecSpace>& sim, double interaction_radius, Audit& audit) {
  const auto& powder = sim.device_state().powder;
  const auto r = host_rows(powder.position);
  const auto a = host_values(powder.radius);
  const auto rows = sim.neighbor_list().rows();
  const auto start = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.start);
  const auto count = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.count);
  const auto entries = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), rows.entries);
  const int n = static_cast<int>(r.size());
  auto listed = [&](int i, int j) {
    for (int k = 0; k < count(i); ++k)
      if (entries(start(i) + k) == j) return true;
    return false;
  };
  // Brute force, swept along x: every pair whose x-distance is below the radius is tested.
  std::vector<int> by_x(n);
  for (int i = 0; i < n; ++i) by_x[i] = i;
  std::sort(by_x.begin(), by_x.end(), [&](int p, int q) { return r[p][0] < r[q][0]; });
  for (int u = 0; u < n; ++u)
    for (int w = u + 1; w < n && r[by_x[w]][0] - r[by_x[u]][0] < interaction_radius; ++w) {
      const int i = by_x[u], j = by_x[w];
      const double dx = r[i][0] - r[j][0], dy = r[i][1] - r[j][1], dz = r[i][2] - r[j][2];
      const double dist_sq = dx * dx + dy * dy + dz * dz;
      if (dist_sq >= interaction_radius * interaction_radius) continue;
      ++audit.near_pairs;
      if (dist_sq < (a[i] + a[j]) * (a[i] + a[j])) ++audit.overlapping_pairs;
      if (!listed(i, j) || !listed(j, i)) {
        if (audit.missed++ == 0)
          audit.first_miss = "step " + std::to_string(sim.step_index()) + ": grains " + std::to_string(i) + " and " +
                             std::to_string(j) + " at " + std::to_string(std::sqrt(dist_sq) * 1e3) + " mm";
      }
    }
  ++audit.steps;
}

// The audit of the state as it is and after each of `steps` steps.
template <class ExecSpace>
Audit audit_run(SimulationOn<ExecSpace>& sim, double interaction_radius, long steps) {
  Audit audit;
  audit_step(sim, interaction_radius, audit);
  for (long k = 0; k < steps; ++k) {
    sim.step();
    audit_step(sim, interaction_radius, audit);
  }
  return audit;
}

template <class ExecSpace>
class RunPairCompleteness : public ::testing::Test {};
TYPED_TEST_SUITE(RunPairCompleteness, Backends);

TYPED_TEST(RunPairCompleteness, EveryNearPairIsListedAtEveryStepOfAShakenRun) {
  const RunConfig config = shaken_case();
  SimulationOn<TypeParam> sim(config);
  sim.ignite(0);
  const double interaction = interaction_radius_of(config);
  ASSERT_DOUBLE_EQ(interaction, 0.7e-3);
  const long steps = 6000;  // 30 ms: the powder leaves its placement and packs against a base
  const Audit audit = audit_run(sim, interaction, steps);
  const auto& list = sim.neighbor_list();
  std::printf(
      "shaken run: %ld steps audited, %ld near pairs (%ld overlapping), %d builds, %ld renumberings, %ld "
      "rebuild tests passed by the escape check\n",
      audit.steps, audit.near_pairs, audit.overlapping_pairs, list.builds(), sim.renumberings(),
      list.kept_by_escape_check());
  EXPECT_EQ(audit.missed, 0) << "first: " << audit.first_miss;
  // The audit saw what it is for: contacts and near pairs at every stage, the list rebuilt
  // and renumbered many times, and the escape check keeping the list.
  EXPECT_GT(audit.overlapping_pairs, 10 * steps);
  EXPECT_GT(audit.near_pairs, 100 * steps);
  EXPECT_GT(list.builds(), 20);
  EXPECT_GT(sim.renumberings(), 10);
  EXPECT_GT(list.kept_by_escape_check(), 0);
}

// The same with a polydisperse powder of diameters 0.3 and 0.9 mm (1:3, half of each by
// number): the list reaches over the largest pair, 0.9 mm, and misses no pair of any sizes.
TYPED_TEST(RunPairCompleteness, EveryNearPairIsListedWithGrainsOfOneToThreeDiameters) {
  RunConfig config = shaken_case();
  config.powder.count = 600;
  config.powder.distribution = SizeDistribution::table;
  config.powder.table_diameters = {0.3e-3, 0.9e-3};
  config.powder.table_number_fractions = {1, 1};
  validate(config);
  SimulationOn<TypeParam> sim(config);
  sim.ignite(0);
  const double interaction = interaction_radius_of(config);
  ASSERT_DOUBLE_EQ(interaction, 0.9e-3);
  const auto radii = host_values(sim.device_state().powder.radius);
  const long big = std::count(radii.begin(), radii.end(), 0.45e-3),
             small = std::count(radii.begin(), radii.end(), 0.15e-3);
  EXPECT_EQ(big + small, 600);
  EXPECT_GT(big, 250);
  EXPECT_GT(small, 250);
  const long steps = 3000;
  const Audit audit = audit_run(sim, interaction, steps);
  const auto& list = sim.neighbor_list();
  std::printf(
      "polydisperse shaken run: %ld big and %ld small grains, %ld steps audited, %ld near pairs (%ld "
      "overlapping), %d builds, %ld renumberings\n",
      big, small, audit.steps, audit.near_pairs, audit.overlapping_pairs, list.builds(), sim.renumberings());
  EXPECT_EQ(audit.missed, 0) << "first: " << audit.first_miss;
  EXPECT_GT(audit.overlapping_pairs, 10 * steps);
  EXPECT_GT(list.builds(), 10);
}

}  // namespace
}  // namespace millfire::test
