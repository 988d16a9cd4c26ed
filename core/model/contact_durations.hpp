#pragma once
// The contact time scales of a config (docs/model.md section 4), without Kokkos: the config
// checker is host code (and is compiled by the host compiler in a CUDA build).
#include <string>
#include <vector>

#include "model/parameters.hpp"

namespace millfire {

// The damped oscillator of a linear contact with restitution e and duration t_c (docs/model.md
// section 4): damping ratio beta = -ln e / sqrt(pi^2 + ln^2 e), undamped frequency
// w0 = pi / (t_c sqrt(1 - beta^2)); k_n = m* w0^2, g_n = 2 beta m* w0.
struct LinearOscillator {
  double beta = 0, w0 = 0;
};
LinearOscillator linear_oscillator(double restitution, double contact_duration);
double restitution_of(double k_n, double g_n, double reduced_mass);       // e
double contact_duration_of(double k_n, double g_n, double reduced_mass);  // t_c (inf if overdamped)
// k_n and g_n of one pair type for a pair of reduced mass m*.
void pair_constants(const PairParams& p, double reduced_mass, double& k_n, double& g_n);

// Hertz's law F = (4/3) E* sqrt(R* d) d: an undamped impact of reduced mass m* at speed v.
struct HertzImpact {
  double max_overlap = 0, duration = 0, peak_force = 0;  // m, s, N
};
HertzImpact hertz_impact(double effective_modulus, double effective_radius, double reduced_mass, double speed);
// The Hertz dashpot's factor 2 sqrt(5/6) |beta(e)|: F_d = factor sqrt(S_n m*) dd, S_n = 2 E* sqrt(R* d).
double hertz_damping_factor(double restitution);
// The radius of curvature that a sphere of radius a sees against the vial's side (radius
// R, concave): the geometric mean of its two principal relative radii, a and a R/(R - a).
double vial_side_radius(double a, double vial_radius);
// A Hertz contact is shorter the faster the impact (t_c ~ v^(-1/5)): dt is checked against
// an impact at this speed, above the fastest impacts of a shaker mill.
inline constexpr double hertz_check_speed = 10;  // m/s

struct DurationCheck {
  PairType type = PairType::ball_vial;
  const char* pair_name() const { return millfire::pair_name(type); }
  double contact_duration = 0;  // shortest t_c of this pair type among the bodies of the config, s
  double stiffness = 0, damping = 0, reduced_mass = 0;  // of that shortest pair (Hertz: at its deepest overlap)
  bool hertz = false;
  // The widest cohesive contact of this pair type among the config's bodies: its area grows
  // as 2 pi r d (kernels/cohesion_law.hpp), r = R* of the largest spheres, a against a wall.
  double widest_contact_radius = 0;
};
// One entry per pair type that occurs in the config.
std::vector<DurationCheck> contact_duration_checks(const RunConfig& config);

}  // namespace millfire
