#pragma once
// What a ball met in an impact, by the name impacts.csv gives it: one of the vial's walls
// (`side`, `base_minus_x`, `base_plus_x`) or another ball (`ball_<k>`).
#include <string>
#include <string_view>

#include "kernels/impact_event.hpp"

namespace millfire {

// The walls' names, indexed by Wall.
inline constexpr const char* wall_names[wall_count] = {"side", "base_minus_x", "base_plus_x"};

std::string impact_partner_name(const ImpactEvent& e);

// Whether a partner's name is another ball's (else a wall's).
bool names_a_ball(std::string_view partner);

// Sets e.wall or e.other_ball from a partner's name; false for a name that is neither.
bool read_impact_partner(std::string_view partner, ImpactEvent& e);

}  // namespace millfire
