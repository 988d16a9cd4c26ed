#pragma once
// The shaken case of the tests that audit the real step: 800 grains and a 1 g, 6 mm ball in
// a 20 x 12 mm vial on the spex8000 motion (the paper's stroke: the powder is thrown against
// the bases and packs there), the list renumbered every second build, an ignition distance
// that reaches past the touching neighbours.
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

}  // namespace millfire::test
