#pragma once
// Shared by the kernel tests: the compiled backends (tests are written once and run on
// each, as in Cabana) and a small system of given bodies driven by the step of
// kernels/step.hpp in its plain form, without the simulation's placement, settling and
// renumbering around it.
#include <gtest/gtest.h>

#include <Kokkos_Core.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "kernels/energy.hpp"
#include "kernels/step.hpp"

namespace millfire::test {

// Every backend compiled in: a CUDA build runs each kernel test on the GPU as well.
using Backends = ::testing::Types<
#ifdef KOKKOS_ENABLE_CUDA
    Kokkos::Cuda,
#endif
#ifdef KOKKOS_ENABLE_OPENMP
    Kokkos::OpenMP,
#endif
    Kokkos::Serial>;

struct BodySpec {
  std::array<double, 3> position{}, velocity{};
  double radius = 0, mass = 0;
};

template <class ExecSpace>
struct KernelSystem : StepSystem<typename ExecSpace::memory_space> {
  using memory_space = typename ExecSpace::memory_space;
  using StepSystem<memory_space>::state;
  using StepSystem<memory_space>::neighbors;
  using StepSystem<memory_space>::model;
  using StepSystem<memory_space>::ball_buffer;
  ExecSpace exec;
  double dt = 0;

  // interaction_radius must cover every particle-particle contact distance (a_i + a_j).
  KernelSystem(const std::vector<BodySpec>& powder, const std::vector<BodySpec>& balls, const VialGeometry& vial,
               const ContactLaws& laws, double time_step, double interaction_radius, double skin);
  static BodyViews<memory_space> upload(const std::string& name, const std::vector<BodySpec>& bodies);
  void compute_forces();  // with friction, the springs only read (HistoryUpdate::hold)
  // One velocity-Verlet step from frame `now` (at t) to frame `next` (at t + dt): no
  // reaction, no impact bookkeeping.
  void step(const FrameTerms& now, const FrameTerms& next);
  void step(const FrameTerms& frame) { step(frame, frame); }
  EnergyTally energy_now(Vec3 gravity);
  // Each body's dissipation accounted from the next step on (kernels/dissipation.hpp), and
  // the sums of the shares so far.
  void account_dissipation();
  DissipationTotals dissipated() const;
  // The frame's work accounted from the state now (frame `now`) on (kernels/frame_work.hpp),
  // and the work so far at the state now.
  void account_frame_work(const FrameTerms& now);
  double frame_work_so_far(const FrameTerms& now) const;
  // The tangential springs' stored energy now (kernels/spring_energy.hpp).
  double tangential_spring_energy_now() const;
};

// Its members are compiled once per backend, in tests/kernel_system.cpp.
#ifdef KOKKOS_ENABLE_CUDA
extern template struct KernelSystem<Kokkos::Cuda>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
extern template struct KernelSystem<Kokkos::OpenMP>;
#endif
extern template struct KernelSystem<Kokkos::Serial>;

// Host copies of an (n, 3) view and of a scalar view.
template <class View>
std::vector<std::array<double, 3>> host_rows(const View& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  std::vector<std::array<double, 3>> out(h.extent(0));
  for (size_t i = 0; i < h.extent(0); ++i) out[i] = {h(i, 0), h(i, 1), h(i, 2)};
  return out;
}
template <class View>
std::vector<double> host_values(const View& v) {
  auto h = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
  return std::vector<double>(h.data(), h.data() + h.extent(0));
}

// The largest |a_k - b_k| (infinite when the sizes differ).
inline double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return INFINITY;
  double m = 0;
  for (size_t k = 0; k < a.size(); ++k) m = std::max(m, std::fabs(a[k] - b[k]));
  return m;
}

}  // namespace millfire::test
