#pragma once
// Two bodies in one contact, stepped by the kernels until they part (the contact tests'
// harness): head-on collisions for every pair type and a sphere thrown at each wall, with
// the measured restitution (separation / approach speed), contact duration (time with
// overlap > 0, from linearly interpolated zero crossings) and peak contact force.
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/frame_terms.hpp"
#include "test_support.hpp"

namespace millfire::test {

inline constexpr double ball_mass = 8e-3, ball_radius = 6.2e-3;    // the paper's ball
inline constexpr double grain_mass = 7e-7, grain_radius = 0.3e-3;  // the paper's grain
inline constexpr double approach_speed = 1.0;                      // m/s
inline const VialGeometry big_vial{50e-3, 100e-3};                 // radius, half-length: walls far away

struct HostBodies {
  std::vector<std::array<double, 3>> powder_r, powder_v, ball_r, ball_v, powder_f, ball_f;
};

// One two-body contact: the bodies, and (from a host copy) the overlap, the normal
// approach speed (d overlap / dt) and the magnitude of the contact force on the first body.
struct Collision {
  std::string name;
  PairType type;
  double reduced_mass;
  std::vector<BodySpec> powder, balls;
  std::function<double(const HostBodies&)> overlap, approach, force;
  double effective_radius = 0;  // R* of the contact, for Hertz's law (as the kernels take it)
};

inline std::array<double, 3> unit(double x, double y, double z) {
  const double n = std::sqrt(x * x + y * y + z * z);
  return {x / n, y / n, z / n};
}
inline double dot3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline std::array<double, 3> sub3(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}

// Body 1 at p1 approaching body 2 at p2 along n, both free spheres.
inline Collision sphere_pair(std::string name, PairType type, BodySpec a, BodySpec b, std::array<double, 3> n,
                             bool a_is_ball, bool b_is_ball, double gap, double speed = approach_speed) {
  const double m_star = a.mass * b.mass / (a.mass + b.mass);
  // Centre of mass at rest at the origin; relative speed `speed` along -n for a.
  const double reach = a.radius + b.radius + gap;
  for (int d = 0; d < 3; ++d) {
    a.position[d] = n[d] * reach * b.mass / (a.mass + b.mass);
    b.position[d] = -n[d] * reach * a.mass / (a.mass + b.mass);
    a.velocity[d] = -n[d] * speed * b.mass / (a.mass + b.mass);
    b.velocity[d] = n[d] * speed * a.mass / (a.mass + b.mass);
  }
  Collision c{std::move(name), type, m_star, {}, {}, {}, {}, {}, 0};
  c.effective_radius = a.radius * b.radius / (a.radius + b.radius);
  (a_is_ball ? c.balls : c.powder).push_back(a);
  (b_is_ball ? c.balls : c.powder).push_back(b);
  const int ia = 0, ib = (a_is_ball == b_is_ball) ? 1 : 0;
  auto r_of = [=](const HostBodies& h, bool ball, int i) { return ball ? h.ball_r[i] : h.powder_r[i]; };
  auto v_of = [=](const HostBodies& h, bool ball, int i) { return ball ? h.ball_v[i] : h.powder_v[i]; };
  c.force = [=](const HostBodies& h) {
    const auto f = a_is_ball ? h.ball_f[ia] : h.powder_f[ia];
    return std::sqrt(dot3(f, f));
  };
  const double radii = a.radius + b.radius;
  c.overlap = [=](const HostBodies& h) {
    const auto d = sub3(r_of(h, a_is_ball, ia), r_of(h, b_is_ball, ib));
    return radii - std::sqrt(dot3(d, d));
  };
  c.approach = [=](const HostBodies& h) {
    const auto d = sub3(r_of(h, a_is_ball, ia), r_of(h, b_is_ball, ib));
    const auto normal = unit(d[0], d[1], d[2]);
    return -dot3(sub3(v_of(h, a_is_ball, ia), v_of(h, b_is_ball, ib)), normal);
  };
  return c;
}

// A sphere moving towards the +x base (axis = 0) or the side wall along +y (axis = 1).
inline Collision wall_hit(std::string name, PairType type, BodySpec s, bool is_ball, int axis, double gap,
                          double speed = approach_speed) {
  const double wall = axis == 0 ? big_vial.half_length : big_vial.radius;
  s.position = {0, 0, 0};
  s.position[axis] = wall - s.radius - gap;
  s.velocity = {0, 0, 0};
  s.velocity[axis] = speed;
  Collision c{std::move(name), type, s.mass, {}, {}, {}, {}, {}, 0};
  c.effective_radius = axis == 0 ? s.radius : s.radius / std::sqrt(1 - s.radius / big_vial.radius);
  (is_ball ? c.balls : c.powder).push_back(s);
  const double a = s.radius;
  c.overlap = [=](const HostBodies& h) {
    const auto& r = is_ball ? h.ball_r[0] : h.powder_r[0];
    return axis == 0 ? a - (wall - std::fabs(r[0])) : a - (wall - std::hypot(r[1], r[2]));
  };
  c.approach = [=](const HostBodies& h) { return (is_ball ? h.ball_v[0] : h.powder_v[0])[axis]; };
  c.force = [=](const HostBodies& h) {
    const auto f = is_ball ? h.ball_f[0] : h.powder_f[0];
    return std::sqrt(dot3(f, f));
  };
  return c;
}

inline std::vector<Collision> all_collisions(double gap, double speed = approach_speed) {
  const BodySpec ball{{}, {}, ball_radius, ball_mass};
  const BodySpec small_ball{{}, {}, 5e-3, 4e-3};
  const BodySpec grain{{}, {}, grain_radius, grain_mass};
  const BodySpec small_grain{{}, {}, 0.2e-3, 3.5e-7};
  return {
      wall_hit("ball_vial_base", PairType::ball_vial, ball, true, 0, gap, speed),
      wall_hit("ball_vial_side", PairType::ball_vial, ball, true, 1, gap, speed),
      wall_hit("particle_vial_base", PairType::particle_vial, grain, false, 0, gap, speed),
      wall_hit("particle_vial_side", PairType::particle_vial, grain, false, 1, gap, speed),
      sphere_pair("ball_particle", PairType::ball_particle, grain, ball, unit(1, -2, 2), false, true, gap, speed),
      sphere_pair("particle_particle", PairType::particle_particle, grain, small_grain, unit(2, 1, -2), false, false,
                  gap, speed),
      sphere_pair("ball_ball", PairType::ball_ball, ball, small_ball, unit(-1, 2, 2), true, true, gap, speed),
  };
}

struct Measured {
  double restitution = 0, contact_duration = 0;
  double peak_force = 0;  // the largest contact force at the end of a step (where Collision::force is given)
  bool complete = false;
};

template <class ExecSpace>
Measured collide(const Collision& c, const ContactLaws& laws, double dt, const FrameTerms& frame) {
  // Interaction radius covering the largest grain pair (0.3 + 0.3 mm).
  KernelSystem<ExecSpace> sys(c.powder, c.balls, big_vial, laws, dt, 2 * grain_radius, 0.1e-3);
  auto host = [&] {
    HostBodies h;
    h.powder_r = host_rows(sys.state.powder.position);
    h.powder_v = host_rows(sys.state.powder.velocity);
    h.ball_r = host_rows(sys.state.balls.position);
    h.ball_v = host_rows(sys.state.balls.velocity);
    if (c.force) {
      h.powder_f = host_rows(sys.state.powder.force);
      h.ball_f = host_rows(sys.state.balls.force);
    }
    return h;
  };
  HostBodies h = host();
  double t = 0, d_prev = c.overlap(h), v_prev = c.approach(h);
  double t_in = -1, t_out = -1, v_in = 0, v_out = 0;
  const long max_steps = 100000;
  long after = 0;
  double peak_force = 0;
  for (long k = 0; k < max_steps && after < 5; ++k) {
    sys.step(frame);
    t += dt;
    h = host();
    const double d = c.overlap(h), v = c.approach(h);
    if (c.force && d > 0) peak_force = std::max(peak_force, c.force(h));
    if (t_in < 0 && d > 0) {
      const double s = -d_prev / (d - d_prev);  // fraction of the step at the crossing
      t_in = t - dt + s * dt;
      v_in = v_prev + s * (v - v_prev);
    } else if (t_in >= 0 && t_out < 0 && d <= 0) {
      const double s = d_prev / (d_prev - d);
      t_out = t - dt + s * dt;
      v_out = -(v_prev + s * (v - v_prev));
    }
    if (t_out >= 0) ++after;
    d_prev = d;
    v_prev = v;
  }
  Measured m;
  m.complete = t_in >= 0 && t_out >= 0;
  m.contact_duration = t_out - t_in;
  m.restitution = v_out / v_in;
  m.peak_force = peak_force;
  return m;
}

}  // namespace millfire::test
