#include "engine/divergence.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "model/contact_durations.hpp"

namespace millfire {

double speed_limit_of(const VialMotion& motion, const VialParams& vial) {
  const double reach = std::hypot(0.5 * vial.length, 0.5 * vial.diameter);
  double fastest = 0;
  constexpr int samples = 512;
  for (int k = 0; k < samples; ++k) {
    const RigidKinematics v = motion.at(motion.period() * k / samples);
    fastest = std::max(fastest, v.velocity.norm() + v.angular_velocity.norm() * reach);
  }
  return 100 * std::max(1.0, fastest);
}

namespace {

std::string what_went_wrong(const HealthFindings& h, const char* bodies) {
  if (h.non_finite > 0) return fmt::format("{} {} reached a NaN or infinite value", h.non_finite, bodies);
  if (h.outside > 0)
    return fmt::format("{} {} left the vial by more than their radius (the farthest {:.3g} mm beyond the wall)",
                       h.outside, bodies, 1e3 * h.farthest_out);
  return fmt::format("{} {} moved faster than any contact can throw them (up to {:.3g} m/s)", h.too_fast, bodies,
                     h.fastest);
}

bool involves(const std::string& pair, bool grains, bool balls) {
  const bool ball_pair = pair.find("ball") != std::string::npos;
  const bool grain_pair = pair.find("particle") != std::string::npos;
  return (grains && grain_pair) || (balls && ball_pair);
}

}  // namespace

std::string divergence_message(const RunConfig& c, const HealthFindings& grains, const HealthFindings& balls,
                               const std::string& when) {
  std::string what = grains.sound() ? what_went_wrong(balls, "ball(s)") : what_went_wrong(grains, "grain(s)");
  if (!grains.sound() && !balls.sound()) what += "; " + what_went_wrong(balls, "ball(s)");
  // The pair type nearest its limits (docs/model.md section 4): dt <= t_c/5 and dt g/m* <= 1.
  const double dt = c.run.time_step;
  std::string nearest;
  double worst = -1, period_share = 0, damping_share = 0;
  for (const auto& check : contact_duration_checks(c)) {
    if (!involves(check.pair_name(), !grains.sound(), !balls.sound())) continue;
    const double p = dt / (check.contact_duration / 5), d = dt * check.damping / check.reduced_mass;
    if (std::max(p, d) > worst) {
      worst = std::max(p, d);
      nearest = check.pair_name();
      period_share = dt / check.contact_duration;
      damping_share = d;
    }
  }
  std::string line = fmt::format("run diverged {}: {}", when, what);
  if (!nearest.empty())
    line += fmt::format(
        "; contact.{} is nearest its limits for run.time_step_s = {:g} (dt = {:.3g} t_c, dt g_n/m* = "
        "{:.3g}): lower run.time_step_s, or make contact.{} softer or less damped",
        nearest, dt, period_share, damping_share, nearest);
  else
    line += fmt::format(": lower run.time_step_s = {:g}", dt);
  return line;
}

}  // namespace millfire
