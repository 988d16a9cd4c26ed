// Renumbering the powder in space order (kernels/spatial_order.hpp) is invisible from the
// host: with the renumbering at every list build, the same run gives every grain (by its
// own number) the same trajectory as without it, to the rounding of the reordered force
// sums; the ignited grain and the grain the ball hit hardest are the same grains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "config.hpp"
#include "config_override.hpp"
#include "simulation.hpp"

namespace millfire::test {
namespace {

struct Outcome {
  HostState state;
  int hardest_hit = -1;
};

Outcome run_small_case(int reorder_every_builds) {
  const std::string text = apply_overrides(read_text_file(MILLFIRE_SOURCE_DIR "/configs/small_test.toml"),
                                           {"neighbors.reorder_every_builds=" + std::to_string(reorder_every_builds)});
  const RunConfig config = parse_config(text, "small_test.toml");
  auto sim = make_simulation(config, "serial");
  sim->settle();  // a bed: grains in contact, the force sums' order matters
  sim->track_ball_hits(true);
  sim->steps(500);
  sim->ignite(17);
  sim->steps(2000);
  Outcome o;
  o.hardest_hit = sim->hardest_hit_particle();
  o.state = sim->host_state(true);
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

}  // namespace
}  // namespace millfire::test
