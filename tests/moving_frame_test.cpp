// The fictitious-force formulation (docs/model.md section 2): a free body integrated in the
// vial frame of the rotating spex8000 motion, with
//   dv/dt = G - A - dW x r - 2 W x v - W x (W x r),
// mapped back to the lab (Q r + c), must follow the lab's straight line x0 + v0 t.
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"
#include "engine/simulation.hpp"
#include "model/config.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

struct FreeFlight {
  double position_error = 0;  // max over the flight of |lab position - straight line|, m
  double velocity_error = 0;  // max |lab velocity - v0|, m/s
  double displacement = 0;    // |v0| t at the end, m
  double travel_in_vial = 0;  // max |r(t) - r(0)| in the vial frame: the frame really moves
};

template <class ExecSpace>
FreeFlight fly(const VialMotion& motion, double dt, double duration) {
  const Eigen::Vector3d no_gravity = Eigen::Vector3d::Zero();
  const double t0 = 0.0037;  // any phase of the cycle
  const RigidKinematics k0 = motion.at(t0);
  const Eigen::Vector3d r0(5e-3, 2e-3, -3e-3);  // vial frame
  const Eigen::Vector3d x0 = k0.orientation * r0 + k0.position;
  const Eigen::Vector3d v0(0.3, -0.2, 0.1);  // lab, m/s
  // Vial-frame velocity of a body moving at v0 in the lab: v0 = c' + w x (Q r) + Q u.
  const Eigen::Vector3d u0 =
      k0.orientation.transpose() * (v0 - k0.velocity - k0.angular_velocity.cross(k0.orientation * r0));
  BodySpec body{{r0.x(), r0.y(), r0.z()}, {u0.x(), u0.y(), u0.z()}, 0.3e-3, 7e-7};
  // A vial far larger than the flight: no wall contact. One body has no neighbours, so the
  // list's cells may be coarse (cells of a grain's size would number 2.3e10 over the box).
  KernelSystem<ExecSpace> sys({body}, {}, VialGeometry{1.0, 1.0}, ContactLaws{}, dt, 0.05, 0.01);
  sys.compute_forces();
  const long steps = std::lround(duration / dt);
  FreeFlight f;
  FrameTerms now = frame_terms(k0, no_gravity);
  for (long n = 1; n <= steps; ++n) {
    const double t = t0 + n * dt;
    const RigidKinematics k = motion.at(t);
    const FrameTerms next = frame_terms(k, no_gravity);
    sys.step(now, next);
    now = next;
    if (n % 50 == 0 || n == steps) {
      const auto r = host_rows(sys.state.powder.position)[0];
      const auto u = host_rows(sys.state.powder.velocity)[0];
      const Eigen::Vector3d rv(r[0], r[1], r[2]), uv(u[0], u[1], u[2]);
      const Eigen::Vector3d x = k.orientation * rv + k.position;
      const Eigen::Vector3d v = k.velocity + k.angular_velocity.cross(k.orientation * rv) + k.orientation * uv;
      f.position_error = std::max(f.position_error, (x - (x0 + v0 * (t - t0))).norm());
      f.velocity_error = std::max(f.velocity_error, (v - v0).norm());
      f.travel_in_vial = std::max(f.travel_in_vial, (rv - r0).norm());
    }
  }
  f.displacement = v0.norm() * steps * dt;
  return f;
}

template <class ExecSpace>
class MovingFrame : public ::testing::Test {};
TYPED_TEST_SUITE(MovingFrame, Backends);

// Velocity Verlet is second order: the error after a fixed time scales as dt^2. With the
// spex8000 defaults (|A| ~ 240 m/s^2, |W| ~ 23 rad/s, w = 92 rad/s) and dt = 1 us, the
// global error is ~ (w dt)^2 times the vial-frame excursion (~ 25 mm), i.e. ~ 1e-10 m, or
// ~ 1e-8 of the 7.5 mm lab displacement over 0.02 s; 1e-6 leaves room for the constant.
TYPED_TEST(MovingFrame, FreeBodyFollowsTheLabStraightLine) {
  MotionParams p;  // spex8000 defaults: rotates (yaw) and translates (arc + figure-eight)
  const auto motion = make_vial_motion(p);
  const FreeFlight f = fly<TypeParam>(*motion, 1e-6, 0.02);
  EXPECT_GT(f.travel_in_vial, 10e-3);  // the vial moved a lot under the body
  EXPECT_LT(f.position_error, 1e-6 * f.displacement) << "displacement " << f.displacement << " m";
  EXPECT_LT(f.velocity_error, 1e-6 * 0.374) << "lab speed 0.374 m/s";
}

// The error is that of a second-order method: halving dt divides it by about 4.
TYPED_TEST(MovingFrame, ErrorConvergesAtSecondOrder) {
  MotionParams p;
  const auto motion = make_vial_motion(p);
  const FreeFlight coarse = fly<TypeParam>(*motion, 8e-6, 0.02);
  const FreeFlight fine = fly<TypeParam>(*motion, 4e-6, 0.02);
  std::printf("moving frame: position error %.3e m (dt 8 us), %.3e m (dt 4 us); velocity error %.3e, %.3e m/s\n",
              coarse.position_error, fine.position_error, coarse.velocity_error, fine.velocity_error);
  EXPECT_GT(coarse.position_error / fine.position_error, 3.0);
  EXPECT_GT(coarse.velocity_error / fine.velocity_error, 3.0);
}

// A contact against a moving wall: a grain meets the +x base of the harmonically shaken
// vial (x_c = a sin wt, a = 10 mm, 14.58 Hz) at the phase of the largest acceleration,
// |A| = 84 m/s^2, with e = 0.5 and t_c = 200 us (the clamp on). In the vial frame the
// kernels feel the wall at rest and the fictitious force -m A; in the lab the same contact
// is the grain against a plane that accelerates through the contact. The lab reference is
// integrated here by RK4 at t_c / 20000. Both must give the same lab velocity after the
// contact; the wall's acceleration over the contact (A t_c = 17 mm/s against a 0.1 m/s
// approach) moves the rebound by far more than the tolerance, so a frame term lost in the
// contact would show.
struct WallRebound {
  double lab_velocity = 0;  // after the contact, m/s
  double approach = 0;      // relative to the wall, m/s
};

constexpr double wall_t0 = 0.25 / 14.58;  // wt = pi/2: x_c = a, A = -a w^2
constexpr double wall_tc = 200e-6, wall_e = 0.5, wall_grain_mass = 7e-7, wall_grain_radius = 0.3e-3;
constexpr double wall_half_length = 10e-3, wall_gap = 20e-6;  // the grain starts 20 um from the base

ContactLaws wall_laws() {
  ContactParams contact;
  for (auto& p : contact.pair) {
    p.restitution = wall_e;
    p.contact_duration = wall_tc;
  }
  contact.clamp_attraction = true;
  return contact_laws_from(contact);
}

// The lab: grain at x, plane at c(t) + L/2, force -F(d, dd) with d = x + a_g - X_w.
double lab_rebound(const VialMotion& motion, double x0, double v0, double duration) {
  const ContactLaws laws = wall_laws();
  auto accel = [&](double t, double x, double v) {
    const RigidKinematics k = motion.at(t);
    const double overlap = x + wall_grain_radius - (k.position.x() + wall_half_length);
    if (overlap <= 0) return 0.0;
    return -laws.normal_force(PairType::particle_vial, wall_grain_mass, overlap, v - k.velocity.x(), [] {
      return 0.0;
    }) / wall_grain_mass;
  };
  const double h = wall_tc / 20000;
  double t = wall_t0, x = x0, v = v0;
  for (long n = 0, steps = std::lround(duration / h); n < steps; ++n) {
    const double k1x = v, k1v = accel(t, x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = accel(t + 0.5 * h, x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = accel(t + 0.5 * h, x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = accel(t + h, x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    t += h;
  }
  return v;
}

template <class ExecSpace>
WallRebound wall_rebound(double dt, double& lab_reference) {
  MotionParams p;
  p.model = "harmonic";
  p.stroke_amplitude = 10e-3;
  const auto motion = make_vial_motion(p);
  const Eigen::Vector3d no_gravity = Eigen::Vector3d::Zero();
  const RigidKinematics k0 = motion->at(wall_t0);
  const double r0 = wall_half_length - wall_grain_radius - wall_gap;  // vial frame
  const double approach = 0.1;                                        // m/s towards the base
  const double v0 = k0.velocity.x() + approach;                       // lab
  BodySpec grain{{r0, 0, 0}, {approach, 0, 0}, wall_grain_radius, wall_grain_mass};
  KernelSystem<ExecSpace> sys({grain}, {}, VialGeometry{5e-3, wall_half_length}, wall_laws(), dt, 0.6e-3, 0.1e-3);
  const double duration = 4 * wall_tc;  // the gap (0.2 ms), the contact (~0.2 ms), free flight
  const long steps = std::lround(duration / dt);
  FrameTerms now = frame_terms(k0, no_gravity);
  sys.compute_forces();
  for (long n = 1; n <= steps; ++n) {
    const FrameTerms next = frame_terms(motion->at(wall_t0 + n * dt), no_gravity);
    sys.step(now, next);
    now = next;
  }
  const double u = host_rows(sys.state.powder.velocity)[0][0];
  lab_reference = lab_rebound(*motion, k0.position.x() + r0, v0, steps * dt);
  return {u + motion->at(wall_t0 + steps * dt).velocity.x(), approach};
}

TYPED_TEST(MovingFrame, ContactWithTheMovingWallMatchesTheLabFrame) {
  double lab = 0, lab_coarse = 0;
  const WallRebound fine = wall_rebound<TypeParam>(wall_tc / 200, lab);
  const WallRebound coarse = wall_rebound<TypeParam>(wall_tc / 50, lab_coarse);
  // The wall at rest would send the grain back at -e * approach relative to it; the
  // accelerating wall does not.
  const double wall_velocity_after = make_vial_motion([] {
                                       MotionParams p;
                                       p.model = "harmonic";
                                       p.stroke_amplitude = 10e-3;
                                       return p;
                                     }())
                                         ->at(wall_t0 + 4 * wall_tc)
                                         .velocity.x();
  const double resting_wall_answer = wall_velocity_after - wall_e * fine.approach;
  std::printf(
      "moving wall: lab rebound %.6f m/s (RK4), vial frame %.6f (dt t_c/200), %.6f (t_c/50); a resting "
      "wall's answer %.6f\n",
      lab, fine.lab_velocity, coarse.lab_velocity, resting_wall_answer);
  EXPECT_GT(std::fabs(lab - resting_wall_answer), 0.05 * fine.approach) << "the wall's motion matters here";
  EXPECT_NEAR(fine.lab_velocity, lab, 2e-3 * fine.approach);
  EXPECT_NEAR(coarse.lab_velocity, lab, 4e-3 * fine.approach);  // measured: 1.1e-3 and 1.7e-3 of it
}

// The same through the simulation's own step (SimulationOn, whatever kernels it fuses):
// a ball far from every wall of a large spex8000 vial, at rest in the vial frame at t = 0,
// falls in the lab along x0 + v0 t + g t^2 / 2 with v0 = c'(0) + w(0) x (Q(0) r0).
double simulated_fall_error(const std::string& backend, double dt, double duration, double& displacement) {
  const RunConfig config =
      parse_config("[run]\ntime_step_s = " + std::to_string(dt) +
                       "\n[vial]\nlength_mm = 400\ndiameter_mm = 200\n"
                       "[motion]\nmodel = \"spex8000\"\n"
                       "[[ball]]\nmass_g = 8\ndiameter_mm = 12.4\nposition_mm = [5, 2, -3]\n"
                       "[powder]\ncount = 0\n[reaction]\nenabled = false\n[render]\nenabled = false\n",
                   "free_fall.toml");
  auto sim = make_simulation(config, backend);
  const RigidKinematics k0 = sim->motion().at(0);
  const Eigen::Vector3d r0(5e-3, 2e-3, -3e-3);
  const Eigen::Vector3d x0 = k0.orientation * r0 + k0.position;
  const Eigen::Vector3d v0 = k0.velocity + k0.angular_velocity.cross(k0.orientation * r0);
  const long steps = std::lround(duration / dt);
  double error = 0;
  for (long done = 0; done < steps;) {
    const long chunk = std::min(500L, steps - done);
    sim->steps(chunk);
    done += chunk;
    const std::vector<double> r = sim->copy_state(StateParts::balls).ball_position;
    const double t = sim->time();
    const RigidKinematics k = sim->motion().at(t);
    const Eigen::Vector3d x = k.orientation * Eigen::Vector3d(r[0], r[1], r[2]) + k.position;
    error = std::max(error, (x - (x0 + v0 * t + 0.5 * lab_gravity * t * t)).norm());
    displacement = (v0 * t + 0.5 * lab_gravity * t * t).norm();
  }
  return error;
}

TEST(MovingFrameSimulation, BallInTheSimulationFallsAlongTheLabParabola) {
  for (const std::string& backend : available_backends()) {
    double displacement = 0;
    const double error = simulated_fall_error(backend, 1e-6, 0.02, displacement);
    EXPECT_GT(displacement, 10e-3) << backend;
    EXPECT_LT(error, 1e-6 * displacement) << backend << ": error " << error << " m";
    double coarse_displacement = 0;
    const double coarse = simulated_fall_error(backend, 4e-6, 0.02, coarse_displacement);
    const double fine = simulated_fall_error(backend, 2e-6, 0.02, coarse_displacement);
    EXPECT_GT(coarse / fine, 3.0) << backend << ": second order (" << coarse << " m, " << fine << " m)";
  }
}

}  // namespace
}  // namespace millfire::test
