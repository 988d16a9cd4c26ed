#pragma once
// The ball's impacts by what their geometry and energies show (docs/report.md, "Impact
// classes"): a wall impact is
//   cushioned  when the ball's contacts with grains dissipated, over the impact, at least
//              `cushion_fraction` of what the wall contact did (needs the accounting);
//   side       else, on the cylinder's side: a glancing contact;
//   crossing   else, on a base, when the ball's previous base impact (of any speed) was on
//              the other base, or it had none: the ball came across the vial, head on;
//   repeat     on a base, when its previous base impact was on the same base: after the
//              rebound the base caught up with the ball again.
// Impacts between balls are a class of their own.
#include <array>
#include <cmath>
#include <vector>

#include "kernels/impact_event.hpp"

namespace millfire {

enum class ImpactClass : int { crossing = 0, repeat = 1, side = 2, cushioned = 3, between_balls = 4 };
inline constexpr int impact_class_count = 5;
inline constexpr double cushion_fraction = 0.1;

// "crossing", "repeat", "side", "cushioned", "between_balls".
const char* impact_class_name(ImpactClass c);

// Classifies a ball's impacts one at a time, in the order they close: a ball's base impacts
// close in the order they open (it touches one base at a time), so this is the order that
// decides crossing from repeat.
class ImpactClassifier {
 public:
  ImpactClass next(const ImpactEvent& e);

 private:
  std::vector<int> last_base_;  // per ball: the wall of its last base impact, -1: none
};

// The class of every event, in the events' order (they may come in any order: the ball's
// previous base impact is the one that opened last before it).
std::vector<ImpactClass> impact_classes(const std::vector<ImpactEvent>& events);

// A set of impacts' figures: their number, the mean and sd of the approach speed and of the
// restitution, and the mean energies, J: dissipated, the part of it friction took, and what
// the ball's contacts with grains took meanwhile; and the mean count of the grains trapped
// (NaN: no impact, or not accounted).
struct ImpactClassFigures {
  long impacts = 0;
  double mean_speed = NAN, speed_spread = NAN, mean_restitution = NAN, restitution_spread = NAN;
  double mean_dissipated = NAN, mean_tangential_dissipated = NAN, mean_powder_dissipated = NAN;
  double mean_trapped_grains = NAN;
};
// Summed in the order given; the spreads from the deviations from the means (a second pass:
// the mean of the squares less the square of the mean cancels to rounding, which a
// contracted multiply-add leaves at sqrt(ulp) ~ 1e-8 of the mean where the spread is zero).
ImpactClassFigures impact_figures(const std::vector<const ImpactEvent*>& impacts);

// Each class's counted impacts (opened at or after the means' start, at the threshold speed
// or faster).
using ImpactClassTable = std::array<ImpactClassFigures, impact_class_count>;
ImpactClassTable impact_class_figures(const std::vector<ImpactEvent>& events, double from_time, double speed_threshold);

}  // namespace millfire
