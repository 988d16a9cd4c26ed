// The energy balance of a damped gas in the shaken, rotating vial frame (docs/model.md sections
// 2, 4 and 5). With E = kinetic (vial frame) + elastic (1/2 k_n d^2 per contact),
//   dE/dt = P_frame - D,
//   P_frame = sum_i m_i (G - A - dW x r_i - 2 W x v_i - W x (W x r_i)) . v_i
//             (the work of gravity and of the frame's fictitious forces; the walls rest in
//             the vial frame, so their work is this frame work seen from the lab),
//   D = sum over contacts of (k_n d - F) dd'   with dd' = -dd the opening rate, i.e.
//     g_n dd^2 while the force is the spring-dashpot's, and -k_n d dd (the spring's energy
//     that leaves with the clamped force) while the clamp holds it at zero.
// Everything on the right is evaluated here on the host, by brute force over every pair
// and wall, from the state after each step, and integrated by the trapezoidal rule. The
// residual (E_N - E_0) - (W_frame - D_total) is the integrator's error: first order in dt,
// because a contact's force jumps at the touch (g_n dd != 0 at d = 0) and the dashpot reads
// the half-step velocity, so halving dt must halve it.
//
// And a contact against a moving wall: a grain thrown at the +x base of the harmonically
// shaken vial, integrated in the vial frame by the kernels, against the same contact
// integrated in the lab frame against the moving plane.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"  // core: frame_terms(RigidKinematics)
#include "host_reference_step.hpp"
#include "model/vial_motion.hpp"
#include "small_gas.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

// What the host sees of the state after a step: kinetic + elastic energy, the frame's
// power and the contacts' dissipation rate (tests/host_reference_step.hpp's brute-force
// contacts and frame acceleration).
struct Balance {
  double energy = 0, frame_power = 0, dissipation_rate = 0;
  int contacts = 0;
};

template <class ExecSpace>
Balance balance_now(const KernelSystem<ExecSpace>& sys, const FrameTerms& frame) {
  auto bodies_of = [](const BodyViews<typename ExecSpace::memory_space>& v) {
    const auto r = host_rows(v.position), u = host_rows(v.velocity);
    const auto a = host_values(v.radius), m = host_values(v.mass);
    std::vector<HostBody> out(r.size());
    for (size_t i = 0; i < r.size(); ++i) {
      out[i].r = {r[i][0], r[i][1], r[i][2]};
      out[i].v = {u[i][0], u[i][1], u[i][2]};
      out[i].radius = a[i];
      out[i].mass = m[i];
    }
    return out;
  };
  std::vector<HostBody> powder = bodies_of(sys.state.powder), balls = bodies_of(sys.state.balls);
  Balance b;
  for (const auto* set : {&powder, &balls})
    for (const HostBody& x : *set) {
      b.energy += 0.5 * x.mass * x.v.squaredNorm();
      b.frame_power += x.mass * frame_acceleration(frame, x.r, x.v).dot(x.v);
    }
  // Each contact's spring energy and its dissipation rate (k d - F) * (-dd).
  const ContactLaws& laws = sys.model.laws;
  visit_contacts(powder, balls, sys.model.vial,
                 [&](PairType type, double m_star, double overlap, double overlap_rate, const Eigen::Vector3d&,
                     HostBody*, HostBody*) {
                   const double k = laws[type].k_n(m_star);
                   const double force =
                       laws.normal_force(type, m_star, overlap, overlap_rate, [] { return 0.0; });  // linear laws
                   b.energy += 0.5 * k * overlap * overlap;
                   b.dissipation_rate += (force - k * overlap) * overlap_rate;
                   ++b.contacts;
                 });
  return b;
}

struct BalanceRun {
  double energy_change = 0, frame_work = 0, dissipated = 0;
  double accounted = 0;             // the dissipation the force kernels accounted (kernels/dissipation.hpp)
  double accounted_frame_work = 0;  // the frame work the kick passes accounted (kernels/frame_work.hpp)
  double largest_springs = 0;       // the tangential springs' largest energy seen (with friction)
  long contact_samples = 0;
  double residual() const { return energy_change - (frame_work - dissipated); }
  double accounted_residual() const { return energy_change - (accounted_frame_work - accounted); }
};

// 300 grains and a ball in a 20 x 12 mm vial on the rotating spex8000 motion, e = 0.5 and
// t_c = 50 us for every pair type (with `contact`'s friction), the clamp on, stepped for
// 5 ms at time step dt from a phase of strong acceleration, the dissipation and the frame
// work accounted. watch(sys, frame, n, last) sees the state before the first step (n = 0)
// and after each (`last` after the last); the run's accounted totals are returned.
template <class ExecSpace, class Watch>
BalanceRun shaken(double dt, const ContactParams& contact, Watch&& watch) {
  const RunConfig c = small_gas_config();
  MotionParams motion;
  motion.model = "spex8000";
  motion.stroke_amplitude = 10e-3;
  const auto vial_motion = make_vial_motion(motion);
  const auto [powder, balls] = small_gas_bodies(c);
  KernelSystem<ExecSpace> sys(powder, balls, {0.5 * c.vial.diameter, 0.5 * c.vial.length}, contact_laws_from(contact),
                              dt, c.powder.diameter, 0.1e-3);
  sys.account_dissipation();
  const double t0 = 0.011;
  const long steps = std::lround(5e-3 / dt);
  FrameTerms now = frame_terms(vial_motion->at(t0));
  sys.account_frame_work(now);
  watch(sys, now, 0, false);
  for (long n = 1; n <= steps; ++n) {
    const FrameTerms next = frame_terms(vial_motion->at(t0 + n * dt));
    sys.step(now, next);
    now = next;
    watch(sys, now, n, n == steps);
  }
  BalanceRun run;
  const DissipationTotals d = sys.dissipated();
  run.accounted = d.grains[0] + 2 * d.grains[1] + d.grains[2] + 2 * d.balls[0] + d.balls[1] + d.balls[2];
  run.accounted_frame_work = sys.frame_work_so_far(now);
  return run;
}

// The frictionless gas, its balance also by the host's brute force.
template <class ExecSpace>
BalanceRun shaken_gas(double dt) {
  Balance before;
  double e0 = 0, frame_work = 0, dissipated = 0;
  long contact_samples = 0;
  BalanceRun run = shaken<ExecSpace>(dt, small_gas_contacts(0.5, true),
                                     [&](const KernelSystem<ExecSpace>& sys, const FrameTerms& now, long n, bool) {
                                       const Balance after = balance_now(sys, now);
                                       if (n == 0) {
                                         e0 = after.energy;
                                       } else {
                                         frame_work += 0.5 * dt * (before.frame_power + after.frame_power);
                                         dissipated += 0.5 * dt * (before.dissipation_rate + after.dissipation_rate);
                                         contact_samples += after.contacts;
                                       }
                                       before = after;
                                     });
  run.energy_change = before.energy - e0;
  run.frame_work = frame_work;
  run.dissipated = dissipated;
  run.contact_samples = contact_samples;
  return run;
}

// The same gas with friction 0.4 and a constant rolling resistance (mu_r = 0.05) on every
// pair type, its balance from the kernels' sums alone: E = kinetic (translation and spin)
// + elastic (the normal springs) + the tangential springs' k_t |xi|^2 / 2
// (kernels/spring_energy.hpp), against the accounted frame work and dissipation.
template <class ExecSpace>
BalanceRun shaken_frictional_gas(double dt) {
  ContactParams contact = small_gas_contacts(0.5, true);
  for (PairParams& p : contact.pair) {
    p.friction = 0.4;
    p.rolling_friction = 0.05;
  }
  double e0 = 0, e1 = 0, springs = 0;
  BalanceRun run =
      shaken<ExecSpace>(dt, contact, [&](KernelSystem<ExecSpace>& sys, const FrameTerms& now, long n, bool last) {
        if (n == 0 || last) {
          const EnergyTally e = sys.energy_now(now.gravity);
          (n == 0 ? e0 : e1) = e.kinetic + e.elastic + sys.tangential_spring_energy_now();
        }
        if (n > 0 && n % 50 == 0) springs = std::max(springs, sys.tangential_spring_energy_now());
      });
  run.energy_change = e1 - e0;
  run.largest_springs = springs;
  return run;
}

template <class ExecSpace>
class EnergyBalance : public ::testing::Test {};
TYPED_TEST_SUITE(EnergyBalance, Backends);

TYPED_TEST(EnergyBalance, ChangeEqualsFrameWorkMinusDissipationToFirstOrderInDt) {
  const double dts[] = {5e-6, 2.5e-6, 1.25e-6};  // t_c / 10, / 20, / 40
  double residual[3];
  for (int k = 0; k < 3; ++k) {
    const BalanceRun r = shaken_gas<TypeParam>(dts[k]);
    residual[k] = std::fabs(r.residual());
    std::printf(
        "dt = %.3g us: dE = %.4e J, frame work %.4e J, dissipated %.4e J, residual %.3e J (%.2e of the "
        "dissipation)\n",
        1e6 * dts[k], r.energy_change, r.frame_work, r.dissipated, r.residual(), residual[k] / r.dissipated);
    // Not a trivial balance: the frame pumps energy in and the contacts take it out, each
    // far more than the residual.
    EXPECT_GT(r.dissipated, 0);
    EXPECT_GT(r.contact_samples, 1000);
    // The tolerance shrinks as dt: 12 % of the dissipation at t_c / 10 (9.4 % measured),
    // 6 % at t_c / 20 (4.4 %), 3 % at t_c / 40 (1.8 %).
    EXPECT_LT(residual[k], 0.12 * (dts[k] / 5e-6) * r.dissipated) << "dt = " << dts[k];
  }
  // First order: each halving of dt at least about halves the residual.
  EXPECT_LT(residual[1], 0.6 * residual[0]);
  EXPECT_LT(residual[2], 0.6 * residual[1]);
}

// The frame work the kick passes account, body by body at each step's start, is the host's
// trapezoidal sum of the same powers (the Coriolis force's, zero, aside): the same to
// round-off.
TYPED_TEST(EnergyBalance, TheKickPassesAccountTheHostsFrameWork) {
  const BalanceRun r = shaken_gas<TypeParam>(5e-6);
  std::printf("frame work: accounted %.9e J, host's brute force %.9e J\n", r.accounted_frame_work, r.frame_work);
  EXPECT_GT(std::fabs(r.frame_work), 10 * std::fabs(r.residual()));  // not a trivial work
  EXPECT_NEAR(r.accounted_frame_work, r.frame_work, 1e-10 * std::fabs(r.frame_work) + 1e-15);
}

// The same balance with the dissipation the force kernels accounted, contact by contact at
// each step's force evaluation, and the frame work the kick passes accounted: it closes as
// tightly, and as fast with dt.
TYPED_TEST(EnergyBalance, TheKernelsAccountedDissipationClosesItToFirstOrderInDt) {
  const double dts[] = {5e-6, 2.5e-6, 1.25e-6};
  double residual[3];
  for (int k = 0; k < 3; ++k) {
    const BalanceRun r = shaken_gas<TypeParam>(dts[k]);
    residual[k] = std::fabs(r.accounted_residual());
    std::printf(
        "dt = %.3g us: accounted %.4e J (host's brute force %.4e J), frame work %.4e J (%.4e J), residual %.3e J "
        "(%.2e of the dissipation)\n",
        1e6 * dts[k], r.accounted, r.dissipated, r.accounted_frame_work, r.frame_work, r.accounted_residual(),
        residual[k] / r.accounted);
    EXPECT_GT(r.accounted, 0);
    EXPECT_LT(residual[k], 0.12 * (dts[k] / 5e-6) * r.accounted) << "dt = " << dts[k];
  }
  EXPECT_LT(residual[1], 0.6 * residual[0]);
  EXPECT_LT(residual[2], 0.6 * residual[1]);
}

// With friction and rolling resistance the balance closes as tightly, and as fast with dt.
TYPED_TEST(EnergyBalance, WithFrictionAndRollingTheAccountedBalanceClosesToFirstOrderInDt) {
  const double dts[] = {5e-6, 2.5e-6, 1.25e-6};
  double residual[3];
  for (int k = 0; k < 3; ++k) {
    const BalanceRun r = shaken_frictional_gas<TypeParam>(dts[k]);
    residual[k] = std::fabs(r.accounted_residual());
    std::printf(
        "dt = %.3g us: dE = %.4e J, frame work %.4e J, accounted %.4e J, springs up to %.3e J, residual %.3e J "
        "(%.2e of the dissipation)\n",
        1e6 * dts[k], r.energy_change, r.accounted_frame_work, r.accounted, r.largest_springs, r.accounted_residual(),
        residual[k] / r.accounted);
    EXPECT_GT(r.accounted, 0);
    EXPECT_GT(r.largest_springs, 0);  // the tangential springs hold energy
    // 15 % of the dissipation at t_c / 10 (11.1 % measured), 7.5 % at t_c / 20 (4.4 %),
    // 3.75 % at t_c / 40 (2.35 %).
    EXPECT_LT(residual[k], 0.15 * (dts[k] / 5e-6) * r.accounted) << "dt = " << dts[k];
  }
  EXPECT_LT(residual[1], 0.6 * residual[0]);
  EXPECT_LT(residual[2], 0.6 * residual[1]);
}

}  // namespace
}  // namespace millfire::test
