#pragma once
// The shaken case of the tests that audit the real step: 800 grains and a 1 g, 6 mm ball in
// a 20 x 12 mm vial on the spex8000 motion (the paper's stroke: the powder is thrown against
// the bases and packs there), the list renumbered every second build, an ignition distance
// that reaches past the touching neighbours.
#include <cstring>
#include <vector>

#include "model/config.hpp"

namespace millfire::test {

inline RunConfig shaken_case() {
  return parse_config(R"(
[run]
time_step_s = 5e-6
seed = 3
[vial]
length_mm = 20
diameter_mm = 12
[motion]
model = "spex8000"
[[ball]]
mass_g = 1
diameter_mm = 6
[powder]
count = 800
mass_g = 7e-4
diameter_mm = 0.6
[neighbors]
reorder_every_builds = 2
[reaction]
ignition_distance_mm = 0.7
[render]
enabled = false
)",
                      "shaken_case.toml");
}

// The shaken case with 400 grains, a shorter stroke and a faster Eq. (2), so that in 15 ms
// the ball hits a wall and the fire spreads.
inline RunConfig burning_shaken_case() {
  RunConfig c = shaken_case();
  c.run.seed = 5;
  c.powder.count = 400;
  c.motion.stroke_amplitude = 10e-3;
  c.reaction.time_unit = 1e-4;
  c.reaction.check_interval_steps = 5;
  return c;
}

// How many values of a and b differ in any bit (the sizes' sum when the sizes differ).
inline size_t differing(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return a.size() + b.size();
  size_t n = 0;
  for (size_t k = 0; k < a.size(); ++k) n += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return n;
}

}  // namespace millfire::test
