// Energy conservation without damping (docs/model.md sections 4-5): with e = 1 for every pair
// type (g_n = 0) the step is symplectic velocity Verlet, so kinetic + gravitational +
// spring energy stays within O((w0 dt)^2) of its initial value over any number of steps.
// A dilute elastic gas of 300 grains and a ball in a vial at rest under gravity.
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"  // core: frame_terms(RigidKinematics)
#include "model/vial_motion.hpp"
#include "small_gas.hpp"
#include "test_support.hpp"

namespace millfire::test {
namespace {

struct EnergyHistory {
  double initial = 0, initial_kinetic = 0, max_deviation = 0, final_total = 0;
  double max_kinetic_change = 0;  // how much energy moved between kinds: the test is not trivial
  int samples_with_contacts = 0;
};

template <class ExecSpace>
EnergyHistory run_gas(const ContactParams& contact, double dt, long steps) {
  const RunConfig c = small_gas_config();
  const auto [powder, balls] = small_gas_bodies(c);

  const RigidKinematics rest = make_resting_motion(make_vial_motion(MotionParams{})->at(0))->at(0);
  const FrameTerms frame = frame_terms(rest);  // gravity only
  KernelSystem<ExecSpace> sys(powder, balls, {0.5 * c.vial.diameter, 0.5 * c.vial.length}, contact_laws_from(contact),
                              dt, c.powder.diameter, 0.1e-3);
  EnergyHistory h;
  const EnergyTally e0 = sys.energy_now(frame.gravity);
  h.initial = e0.total();
  h.initial_kinetic = e0.kinetic;
  for (long k = 1; k <= steps; ++k) {
    sys.step(frame);
    if (k % 50 == 0) {
      const EnergyTally e = sys.energy_now(frame.gravity);
      h.max_deviation = std::max(h.max_deviation, std::fabs(e.total() - h.initial));
      h.max_kinetic_change = std::max(h.max_kinetic_change, std::fabs(e.kinetic - h.initial_kinetic));
      if (e.elastic > 0) ++h.samples_with_contacts;
      h.final_total = e.total();
    }
  }
  return h;
}

template <class ExecSpace>
class EnergyConservation : public ::testing::Test {};
TYPED_TEST_SUITE(EnergyConservation, Backends);

// The scale is the initial kinetic energy: the gravitational energy's zero (the vial
// centre) is arbitrary, so the total alone could be near zero.
TYPED_TEST(EnergyConservation, ElasticGasConservesTotalEnergyOver10000Steps) {
  const EnergyHistory h = run_gas<TypeParam>(small_gas_contacts(1.0, false), 50e-6 / 50, 10000);  // dt = t_c / 50
  ASSERT_GT(h.initial_kinetic, 0);
  std::printf("elastic gas: max |E - E0| = %.3e of the initial kinetic energy %.3e J; max kinetic change %.3e\n",
              h.max_deviation / h.initial_kinetic, h.initial_kinetic, h.max_kinetic_change / h.initial_kinetic);
  EXPECT_LT(h.max_deviation, 1e-3 * h.initial_kinetic)
      << "initial total " << h.initial << " J, kinetic " << h.initial_kinetic << " J";
  // Something happened: contacts were seen and energy moved between kinetic and the rest.
  EXPECT_GT(h.samples_with_contacts, 10);
  EXPECT_GT(h.max_kinetic_change, 3e-3 * h.initial_kinetic);
}

// The same gas with e = 0.5 in the resting vial loses energy, never gains it: its total at
// the end is below the start by a good part of the kinetic energy (the balance with its
// dissipation term is tests/energy_balance_test.cpp).
TYPED_TEST(EnergyConservation, DampedGasLosesEnergy) {
  const EnergyHistory h = run_gas<TypeParam>(small_gas_contacts(0.5, false), 50e-6 / 50, 5000);
  std::printf("damped gas: E - E0 = %.3e of the initial kinetic energy\n",
              (h.final_total - h.initial) / h.initial_kinetic);
  EXPECT_LT(h.final_total - h.initial, -0.05 * h.initial_kinetic);
}

// Hertz's law without damping is as conservative: its elastic energy is (2/5) K d^(5/2).
// E* = 3e7 Pa gives the grains' contacts at 0.5 m/s t_c = 55 us, stepped at 1 us.
TYPED_TEST(EnergyConservation, ElasticHertzGasConservesTotalEnergyOver10000Steps) {
  ContactParams hertz = small_gas_contacts(1.0, false);
  for (auto& p : hertz.pair) {
    p.form = PairForm::hertz;
    p.effective_modulus = 3e7;
  }
  const EnergyHistory h = run_gas<TypeParam>(hertz, 1e-6, 10000);
  ASSERT_GT(h.initial_kinetic, 0);
  std::printf("elastic Hertz gas: max |E - E0| = %.3e of the initial kinetic energy; max kinetic change %.3e\n",
              h.max_deviation / h.initial_kinetic, h.max_kinetic_change / h.initial_kinetic);
  EXPECT_LT(h.max_deviation, 1e-3 * h.initial_kinetic);
  EXPECT_GT(h.samples_with_contacts, 10);
  EXPECT_GT(h.max_kinetic_change, 3e-3 * h.initial_kinetic);
}

}  // namespace
}  // namespace millfire::test
