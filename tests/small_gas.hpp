#pragma once
// The small gas of the energy tests: 300 grains and a 1 g, 6 mm ball in a 20 x 12 mm vial,
// placed at random (seed 11), every body with Gaussian velocities of 0.3 m/s per component
// (seed 5); every pair type with restitution e and t_c = 50 us.
#include <random>
#include <vector>

#include "model/initial_placement.hpp"
#include "model/parameters.hpp"
#include "test_support.hpp"

namespace millfire::test {

inline RunConfig small_gas_config() {
  RunConfig c;
  c.vial.length = 20e-3;
  c.vial.diameter = 12e-3;
  c.balls.assign(1, BallParams{});
  c.balls[0].mass = 1e-3;
  c.balls[0].diameter = 6e-3;
  c.powder.count = 300;
  c.powder.mass = 7e-7;
  c.powder.diameter = 0.6e-3;
  c.run.seed = 11;
  return c;
}

inline ContactParams small_gas_contacts(double restitution, bool clamp) {
  ContactParams contact;
  for (auto& p : contact.pair) {
    p.restitution = restitution;
    p.contact_duration = 50e-6;
  }
  contact.clamp_attraction = clamp;
  return contact;
}

struct SmallGasBodies {
  std::vector<BodySpec> powder, balls;
};

inline SmallGasBodies small_gas_bodies(const RunConfig& c) {
  const Placement place = place_bodies(c);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> gauss(0.0, 0.3);  // m/s per component
  SmallGasBodies b;
  for (const auto& r : place.powder_position)
    b.powder.push_back({r, {gauss(rng), gauss(rng), gauss(rng)}, 0.5 * c.powder.diameter, c.powder.mass});
  for (const auto& r : place.ball_position)
    b.balls.push_back({r, {gauss(rng), gauss(rng), gauss(rng)}, 0.5 * c.balls[0].diameter, c.balls[0].mass});
  return b;
}

}  // namespace millfire::test
