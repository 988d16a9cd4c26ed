#include "model/contact_durations.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "model/grain_sizes.hpp"

namespace millfire {

void pair_constants(const PairParams& p, double m, double& k_n, double& g_n) {
  if (p.form == PairForm::stiffness_damping) {
    k_n = p.stiffness;
    g_n = p.damping;
    return;
  }
  const LinearOscillator o = linear_oscillator(p.restitution, p.contact_duration);
  k_n = m * o.w0 * o.w0;
  g_n = 2 * o.beta * m * o.w0;
}

LinearOscillator linear_oscillator(double restitution, double contact_duration) {
  const double log_e = std::log(restitution);
  LinearOscillator o;
  o.beta = -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
  o.w0 = M_PI / (contact_duration * std::sqrt(1 - o.beta * o.beta));
  return o;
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

HertzImpact hertz_impact(double effective_modulus, double effective_radius, double reduced_mass, double speed) {
  // m* d'' = -K d^(3/2), K = (4/3) E* sqrt(R*): the energy gives the deepest overlap, and the
  // time in contact is 2 (d_max / v) integral_0^1 dx / sqrt(1 - x^(5/2)).
  const double K = 4.0 / 3.0 * effective_modulus * std::sqrt(effective_radius);
  HertzImpact h;
  h.max_overlap = std::pow(5 * reduced_mass * speed * speed / (4 * K), 0.4);
  const double integral = std::sqrt(M_PI) * std::tgamma(1.4) / std::tgamma(0.9);
  h.duration = 2 * integral * h.max_overlap / speed;
  h.peak_force = K * std::pow(h.max_overlap, 1.5);
  return h;
}

double hertz_damping_factor(double restitution) {
  const double log_e = std::log(restitution);
  return 2 * std::sqrt(5.0 / 6.0) * -log_e / std::sqrt(M_PI * M_PI + log_e * log_e);
}

double vial_side_radius(double a, double vial_radius) { return a / std::sqrt(1 - a / vial_radius); }

namespace {
// The bodies of one Hertz contact: reduced mass, effective radius, effective modulus.
struct HertzBodies {
  double m, R, E;
};

// A Hertz ball pair type's contacts, each ball (each pair of balls for ball_ball) with its
// own mass, radius and material: the shortest of them is the one to check.
std::vector<HertzBodies> hertz_ball_contacts(const RunConfig& c, PairType t, double grain, double a_grain) {
  const BallMaterials& materials = c.contact.ball_materials;
  const std::vector<int>& of = materials.of_ball;
  if (of.size() != c.balls.size())
    throw std::logic_error("contact durations: the balls' materials are not resolved (resolve_hertz_moduli)");
  const double vial_radius = 0.5 * c.vial.diameter;
  std::vector<HertzBodies> out;
  for (size_t i = 0; i < c.balls.size(); ++i) {
    const double m = c.balls[i].mass, a = 0.5 * c.balls[i].diameter;
    if (t == PairType::ball_vial)
      out.push_back({m, vial_side_radius(a, vial_radius), materials.with_vial[of[i]].effective_modulus});
    if (t == PairType::ball_particle)
      out.push_back(
          {m * grain / (m + grain), a * a_grain / (a + a_grain), materials.with_powder[of[i]].effective_modulus});
    for (size_t j = i + 1; t == PairType::ball_ball && j < c.balls.size(); ++j) {
      const double mj = c.balls[j].mass, aj = 0.5 * c.balls[j].diameter;
      out.push_back({m * mj / (m + mj), a * aj / (a + aj), materials.with_ball[of[i]][of[j]].effective_modulus});
    }
  }
  return out;
}
}  // namespace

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
  // The smallest grain: the lightest, with the shortest contacts.
  const double smallest_grain = grain_size_range(c.powder).smallest;
  const double grain = grain_mass(c.powder, smallest_grain);
  // Radii for Hertz pairs: the largest effective radius of each pair type, which gives its
  // shortest contact (t_c ~ (m*^2 / (R* E*^2 v))^(1/5)); the side wall's, above the base's.
  // (A Hertz ball pair type takes each ball's own mass, radius and material instead.)
  double largest_ball = 0;
  for (auto& b : c.balls) largest_ball = std::max(largest_ball, 0.5 * b.diameter);
  const double a_grain = 0.5 * smallest_grain, vial_radius = 0.5 * c.vial.diameter;
  auto r_star = [](double a, double b) { return a * b / (a + b); };
  const double a_largest = 0.5 * grain_size_range(c.powder).largest;
  struct Case {
    PairType type;
    bool present;
    double m, R, widest;
  };
  const Case cases[] = {
      {PairType::ball_vial, !c.balls.empty(), lightest_ball, vial_side_radius(largest_ball, vial_radius), largest_ball},
      {PairType::particle_vial, powder, grain, vial_side_radius(a_grain, vial_radius), a_largest},
      {PairType::ball_particle, powder && !c.balls.empty(), m_star(grain, lightest_ball), r_star(a_grain, largest_ball),
       r_star(a_largest, largest_ball)},
      {PairType::particle_particle, c.powder.count > 1, m_star(grain, grain), r_star(a_grain, a_grain),
       r_star(a_largest, a_largest)},
      {PairType::ball_ball, c.balls.size() > 1, m_star(lightest_ball, second_lightest_ball),
       r_star(largest_ball, largest_ball), r_star(largest_ball, largest_ball)},
  };
  std::vector<DurationCheck> checks;
  for (const Case& k : cases) {
    if (!k.present) continue;
    DurationCheck d;
    d.type = k.type;
    d.widest_contact_radius = k.widest;
    d.reduced_mass = k.m;
    const PairParams& p = c.contact[k.type];
    if (p.form == PairForm::hertz) {
      std::vector<HertzBodies> bodies{{k.m, k.R, p.effective_modulus}};
      if (has_ball(k.type)) bodies = hertz_ball_contacts(c, k.type, grain, a_grain);
      d.hertz = true;
      d.contact_duration = std::numeric_limits<double>::infinity();
      for (const HertzBodies& b : bodies) {
        const HertzImpact h = hertz_impact(b.E, b.R, b.m, hertz_check_speed);
        if (h.duration >= d.contact_duration) continue;
        d.contact_duration = h.duration;
        d.reduced_mass = b.m;
        d.stiffness = 1.5 * h.peak_force / h.max_overlap;  // S_n = dF/dd at the deepest overlap
        d.damping = hertz_damping_factor(p.restitution) * std::sqrt(d.stiffness * b.m);
      }
      checks.push_back(d);
      continue;
    }
    pair_constants(c.contact[k.type], k.m, d.stiffness, d.damping);
    d.contact_duration = contact_duration_of(d.stiffness, d.damping, k.m);
    // An overdamped raw law still needs dt well below the spring's own time scale.
    if (!std::isfinite(d.contact_duration)) d.contact_duration = M_PI * std::sqrt(k.m / d.stiffness);
    checks.push_back(d);
  }
  return checks;
}

}  // namespace millfire
