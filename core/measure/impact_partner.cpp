#include "measure/impact_partner.hpp"

namespace millfire {

namespace {
constexpr std::string_view ball_prefix = "ball_";
}

std::string impact_partner_name(const ImpactEvent& e) {
  return e.between_balls() ? std::string(ball_prefix) + std::to_string(e.other_ball) : wall_names[e.wall];
}

bool names_a_ball(std::string_view partner) { return partner.substr(0, ball_prefix.size()) == ball_prefix; }

bool read_impact_partner(std::string_view partner, ImpactEvent& e) {
  if (names_a_ball(partner)) {
    const std::string_view digits = partner.substr(ball_prefix.size());
    if (digits.empty() || digits.size() > 6 || digits.find_first_not_of("0123456789") != std::string_view::npos)
      return false;
    e.other_ball = std::stoi(std::string(digits));
    return true;
  }
  for (int w = 0; w < wall_count; ++w)
    if (partner == wall_names[w]) {
      e.wall = w, e.other_ball = -1;
      return true;
    }
  return false;
}

}  // namespace millfire
