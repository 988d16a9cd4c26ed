#include "measure/impact_partner.hpp"

namespace millfire {

namespace {
constexpr std::string_view ball_prefix = "ball_";
}

std::string impact_partner_name(const ImpactEvent& e) {
  return e.between_balls() ? std::string(ball_prefix) + std::to_string(e.other_ball) : wall_names[e.wall];
}

bool names_a_ball(std::string_view partner) { return partner.substr(0, ball_prefix.size()) == ball_prefix; }

}  // namespace millfire
