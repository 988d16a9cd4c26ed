#pragma once
// One ball impact, as the kernels record it (kernels/ball_impacts.hpp) and the host reads
// it: a plain struct, so that host code needs no Kokkos header to use it. A ball meets
// either one of the vial's walls or another ball.
#include <limits>

namespace millfire {

// The vial's walls (kernels/vial_geometry.hpp): the cylinder's side and its two bases.
enum class Wall : int { side = 0, base_minus_x = 1, base_plus_x = 2 };
constexpr int wall_count = 3;

struct ImpactEvent {
  double time_in = 0, time_out = 0;  // s
  double normal_speed_in = 0;        // approach speed before the touch, m/s (> 0)
  double normal_speed_out = 0;       // separation speed after the release, m/s
  // While the dissipation is accounted (kernels/dissipation.hpp; else NaN): what the contact
  // dissipated, J (the ball's wall shares or, between balls, its ball shares, over the
  // contact, doubled), and what the ball's contacts with grains dissipated meanwhile, J.
  // `tangential_dissipated` is the part of `dissipated` that the tangential and rolling
  // friction took (0 without friction).
  double dissipated = std::numeric_limits<double>::quiet_NaN();
  double tangential_dissipated = std::numeric_limits<double>::quiet_NaN();
  double powder_dissipated = std::numeric_limits<double>::quiet_NaN();
  // The powder the impact trapped: the most grains touching the ball at once over the steps
  // of the contact (-1 while the dissipation is not accounted).
  int trapped_grains = -1;
  int ball = 0;
  int wall = 0;         // a Wall, when other_ball < 0
  int other_ball = -1;  // the ball met (> ball), or -1: a wall
  bool between_balls() const { return other_ball >= 0; }
};

}  // namespace millfire
