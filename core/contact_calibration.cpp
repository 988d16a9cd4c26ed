#include "contact_calibration.hpp"

#include <cmath>
#include <limits>

namespace millfire {

PairLaw pair_law_from(const PairParams& p) {
  PairLaw law;
  if (p.form == PairForm::stiffness_damping) {
    law.stiffness = p.stiffness;
    law.damping = p.damping;
    return law;
  }
  const double log_e = std::log(p.restitution);
  const double beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
  const double w0 = M_PI / (p.contact_duration * std::sqrt(1 - beta * beta));
  law.stiffness_per_mass = w0 * w0;
  law.damping_per_mass = 2 * beta * w0;
  return law;
}

ContactLaws contact_laws_from(const ContactParams& p) {
  ContactLaws laws;
  for (int t = 0; t < static_cast<int>(PairType::count); ++t) laws.law[t] = pair_law_from(p.pair[t]);
  laws.clamp_attraction = p.clamp_attraction;
  return laws;
}

double restitution_of(double k_n, double g_n, double m) {
  const double w0 = std::sqrt(k_n / m);
  const double beta = g_n / (2 * m * w0);
  if (beta >= 1) return 0;
  return std::exp(-M_PI * beta / std::sqrt(1 - beta * beta));
}

double contact_duration_of(double k_n, double g_n, double m) {
  const double w0 = std::sqrt(k_n / m);
  const double beta = g_n / (2 * m * w0);
  if (beta >= 1) return std::numeric_limits<double>::infinity();
  return M_PI / (w0 * std::sqrt(1 - beta * beta));
}

std::vector<DurationCheck> contact_duration_checks(const RunConfig& c) {
  // Reduced masses that occur, per pair type; the smallest gives the shortest contact.
  const double wall = std::numeric_limits<double>::infinity();
  auto m_star = [&](double a, double b) { return b == wall ? a : a * b / (a + b); };
  double lightest_ball = wall, second_lightest_ball = wall;
  for (auto& b : c.balls) {
    if (b.mass < lightest_ball) {
      second_lightest_ball = lightest_ball;
      lightest_ball = b.mass;
    } else if (b.mass < second_lightest_ball) {
      second_lightest_ball = b.mass;
    }
  }
  const bool powder = c.powder.count > 0;
  const double grain = c.powder.mass;
  struct Case { PairType type; bool present; double m; };
  const Case cases[] = {
      {PairType::ball_vial, !c.balls.empty(), lightest_ball},
      {PairType::particle_vial, powder, grain},
      {PairType::ball_particle, powder && !c.balls.empty(), m_star(grain, lightest_ball)},
      {PairType::particle_particle, c.powder.count > 1, m_star(grain, grain)},
      {PairType::ball_ball, c.balls.size() > 1, m_star(lightest_ball, second_lightest_ball)},
  };
  std::vector<DurationCheck> checks;
  for (const Case& k : cases) {
    if (!k.present) continue;
    const PairLaw law = pair_law_from(c.contact.pair[static_cast<int>(k.type)]);
    DurationCheck d;
    d.pair_name = pair_names[static_cast<int>(k.type)];
    d.reduced_mass = k.m;
    d.stiffness = law.k_n(k.m);
    d.damping = law.g_n(k.m);
    d.contact_duration = contact_duration_of(d.stiffness, d.damping, k.m);
    // An overdamped raw law still needs dt well below the spring's own time scale.
    if (!std::isfinite(d.contact_duration)) d.contact_duration = M_PI * std::sqrt(k.m / d.stiffness);
    checks.push_back(d);
  }
  return checks;
}

}  // namespace millfire
