#include "model/contact_durations.hpp"

#include <cmath>
#include <limits>

namespace millfire {

void pair_constants(const PairParams& p, double m, double& k_n, double& g_n) {
  if (p.form == PairForm::stiffness_damping) {
    k_n = p.stiffness;
    g_n = p.damping;
    return;
  }
  const double log_e = std::log(p.restitution);
  const double beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
  const double w0 = M_PI / (p.contact_duration * std::sqrt(1 - beta * beta));
  k_n = m * w0 * w0;
  g_n = 2 * beta * m * w0;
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
  struct Case { int type; bool present; double m; };  // type: index into pair_names
  const Case cases[] = {
      {0 /* ball_vial */, !c.balls.empty(), lightest_ball},
      {1 /* particle_vial */, powder, grain},
      {2 /* ball_particle */, powder && !c.balls.empty(), m_star(grain, lightest_ball)},
      {3 /* particle_particle */, c.powder.count > 1, m_star(grain, grain)},
      {4 /* ball_ball */, c.balls.size() > 1, m_star(lightest_ball, second_lightest_ball)},
  };
  std::vector<DurationCheck> checks;
  for (const Case& k : cases) {
    if (!k.present) continue;
    DurationCheck d;
    d.pair_name = pair_names[k.type];
    d.reduced_mass = k.m;
    pair_constants(c.contact.pair[k.type], k.m, d.stiffness, d.damping);
    d.contact_duration = contact_duration_of(d.stiffness, d.damping, k.m);
    // An overdamped raw law still needs dt well below the spring's own time scale.
    if (!std::isfinite(d.contact_duration)) d.contact_duration = M_PI * std::sqrt(k.m / d.stiffness);
    checks.push_back(d);
  }
  return checks;
}

}  // namespace millfire
