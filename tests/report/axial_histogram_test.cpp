// Fig. 3's measurement: exact histograms of known positions, and phase binning.
#include <gtest/gtest.h>

#include <cmath>

#include "measure/phase_histograms.hpp"

namespace millfire {
namespace {

HostState grains_at(const std::vector<double>& x) {
  HostState s;
  for (double v : x) s.powder_position.insert(s.powder_position.end(), {v, 1e-3, -2e-3});
  s.temperature.assign(x.size(), 298);
  return s;
}

TEST(AxialHistogram, HandMadeStateIsExact) {
  // 20 bins of 1 mm over [-10, 10] mm; the last two lie beyond the ends and go to the end bins.
  const auto s = grains_at({-9.5e-3, -0.2e-3, -0.7e-3, 0.2e-3, 0.4e-3, 0.7e-3, 9.99e-3, 12e-3, -11e-3});
  const auto h = axial_histogram(s.powder_position, 10e-3, 20);
  std::vector<long> expected(20, 0);
  expected[0] = 2;   // -9.5 mm, -11 mm
  expected[9] = 2;   // -0.2, -0.7 mm
  expected[10] = 3;  // 0.2, 0.4, 0.7 mm
  expected[19] = 2;  // 9.99 mm, 12 mm
  EXPECT_EQ(h, expected);
}

TEST(PhaseBinning, KnownTimeGoesToItsPhase) {
  const double T = 1 / 14.58;
  const std::vector<double> phases{0, 0.25, 0.5, 0.75};
  EXPECT_EQ(phase_index(3.25 * T + 5e-6, T, phases, 0.01), 1);
  EXPECT_EQ(phase_index(7.5 * T, T, phases, 0.01), 2);
  EXPECT_EQ(phase_index(2.75 * T - 5e-6, T, phases, 0.01), 3);
  EXPECT_EQ(phase_index(2.999 * T, T, phases, 0.01), 0);  // around the cycle
  EXPECT_EQ(phase_index(4.6 * T, T, phases, 0.01), -1);   // between phases
  EXPECT_NEAR(next_phase_time(3.3 * T, T, phases), 3.5 * T, 1e-12);
  EXPECT_NEAR(next_phase_time(3.8 * T, T, phases), 4.0 * T, 1e-12);
  EXPECT_NEAR(next_phase_time(3.5 * T, T, phases), 3.5 * T, 1e-12);
}

TEST(PhaseHistograms, AveragesOverCyclesWithTheVialPosition) {
  MotionParams m;
  m.model = "harmonic";
  m.stroke_amplitude = 10e-3;
  const auto motion = make_vial_motion(m);
  const double T = motion->period();
  PhaseHistogramParams p;
  p.start_time = 2 * T;
  PhaseHistograms h(p, 20e-3, T, stroke_axis(*motion));
  EXPECT_NEAR(h.next_time(), 2 * T, 1e-12);
  int fed = 0;
  while (h.next_time() < 6 * T) {           // four cycles, each phase its own known positions
    const double t = h.next_time() + 3e-6;  // the run lands up to one step late
    const int phase = phase_index(t, T, p.phases, 0.01);
    const bool odd_cycle = static_cast<long>(std::floor(t / T)) % 2;
    HostState s = grains_at({-9.5e-3 + 5e-3 * phase, odd_cycle ? 7.5e-3 : -5.5e-3});
    s.time = t;
    h.observe(s, motion->at(t));
    ++fed;
  }
  EXPECT_EQ(fed, 16);
  for (int j = 0; j < 4; ++j) {
    EXPECT_EQ(h.samples(j), 4);
    const auto f = h.fractions(j);
    EXPECT_DOUBLE_EQ(f[5 * j], 0.5);  // bins 0, 5, 10, 15
    EXPECT_DOUBLE_EQ(f[4], 0.25);     // -5.5 mm in half the cycles
    EXPECT_DOUBLE_EQ(f[17], 0.25);    // +7.5 mm in the other half
  }
  // x = a sin(wt): mid-stroke at phases 0 and 1/2, the ends at 1/4 (+a) and 3/4 (-a).
  EXPECT_NEAR(h.mean_stroke_position(0), 0, 1e-5);
  EXPECT_NEAR(h.mean_stroke_position(1), 10e-3, 1e-5);
  EXPECT_NEAR(h.mean_stroke_position(3), -10e-3, 1e-5);
}

TEST(StrokeAxis, Spex8000StrokeIsTheArcNotTheVialAxis) {
  MotionParams m;  // spex8000: the centre's projection on its own axis is always 0
  const auto motion = make_vial_motion(m);
  const StrokeAxis axis = stroke_axis(*motion);
  const RigidKinematics end = motion->at(motion->period() / 4);
  EXPECT_NEAR(end.axis().dot(end.position), 0, 1e-12);
  EXPECT_NEAR(axis.stroke_position(end), m.arm_length * std::sin(m.stroke_amplitude / m.arm_length), 1e-4);
  EXPECT_NEAR(axis.stroke_position(motion->at(3 * motion->period() / 4)),
              -m.arm_length * std::sin(m.stroke_amplitude / m.arm_length), 1e-4);
}

}  // namespace
}  // namespace millfire
