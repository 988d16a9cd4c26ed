#pragma once
// The simulation on one Kokkos execution space: the bodies placed and settled, then the step
// of kernels/step.hpp between the vial's frames, the grains renumbered in space order now
// and then, and the copies out to the host.
// Its members are defined in engine/simulation_on_impl.hpp and compiled once per backend
// (engine/simulation_on_<backend>.cpp): a file that includes this header links to them.
#include <Kokkos_Core.hpp>
#include <memory>
#include <type_traits>

#include "engine/simulation.hpp"
#include "engine/thread_governor.hpp"
#include "kernels/frame_terms.hpp"
#include "kernels/spatial_order.hpp"
#include "kernels/step.hpp"
#include "model/initial_placement.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

ReactionModel reaction_model_from(const ReactionParams& p);
// The heat's constants (the config validated with thermal.enabled: every material known).
ThermalModel thermal_model_from(const RunConfig& config);

// Whether the steps of this space may run on one thread, through Kokkos' Serial backend on
// the same host memory (engine/thread_governor.hpp).
template <class ExecSpace>
inline constexpr bool can_run_on_one_thread =
#if defined(KOKKOS_ENABLE_OPENMP) && defined(KOKKOS_ENABLE_SERIAL)
    std::is_same_v<ExecSpace, Kokkos::OpenMP>;
#else
    false;
#endif

// Form: the launch grouping of the step's per-body stages (kernels/step.hpp).
template <class ExecSpace, class Form = FusedLaunches>
class SimulationOn final : public Simulation {
  using memory_space = typename ExecSpace::memory_space;

 public:
  explicit SimulationOn(const RunConfig& config, ExecSpace exec = ExecSpace());

  BackendInfo backend() const override;
  double time() const override { return time_; }
  long step_index() const override { return step_; }
  const VialMotion& motion() const override { return *motion_; }

  SettlingResult settle() override;
  // Every step but the last leaves the powder's closing kick to the next one's kick-drift
  // where the backend allows (kernels/fused_step.hpp): the state is whole again on return.
  // Not while the ball's hits are tracked: they read the grains' velocities after a step.
  // Every health_every steps the state is checked (kernels/health.hpp): a run that left the
  // physical stops with RunDiverged.
  void steps(long count) override;

  void ignite(int particle) override;
  void track_ball_hits(bool on) override;
  int hardest_hit_particle() override;

  HostState copy_state(StateParts parts) const override;
  void start_from(const HostState& s, long step) override;
  EngineCheckpoint checkpoint() const override;
  void resume(const EngineCheckpoint& c) override;
  std::vector<ImpactEvent> drain_impacts(long& lost) override;
  DissipatedEnergy dissipated_energy() const override;
  std::pair<int, double> most_dosed_grain(double named_from = 0) const override;
  bool reaction_started() const override { return reaction_active_; }

  StageTimes stage_times() const override;
  void set_stage_timing(bool fenced) override { fenced_ = fenced; }
  void set_host_threads(HostThreads threads) override { host_threads_ = threads; }
  // What the tests that audit the real step read between steps (not part of the engine's
  // interface): the bodies in their current order, the neighbour list, the contact model.
  const SystemState<memory_space>& device_state() const { return sys_.state; }
  const NeighborList<memory_space>& neighbor_list() const { return sys_.neighbors; }
  const ContactModel& contact_model() const { return sys_.model; }
  long renumberings() const { return renumberings_; }
  // The thread governor's timing (engine/thread_governor.hpp), from the next step on.
  void set_governor_timing(const GovernorTiming& timing) { governor_ = ThreadGovernor(timing); }
  const ThreadGovernor& governor() const { return governor_; }
  // The grain's own number of each current index (kernels/spatial_order.hpp).
  const Kokkos::View<int*, memory_space>& original_id() const { return original_id_; }
  size_t device_bytes() const;

 private:
  // step(exec) on the team the governor chose, all threads or one (engine/thread_governor.hpp),
  // timed for its next choice; on exec_ alone where the space has no such choice or the
  // threads are fixed.
  template <class Step>
  void on_chosen_team(Step&& step);
  // f(Kokkos::Serial) where the steps may run on one thread, else f(exec_).
  template <class F>
  void on_one_thread_if_host(F&& f) const;
  // f(exec) on the team that runs the steps now.
  template <class F>
  void with_team(F&& f);
  // One step; with `defer_powder_kick` the powder's closing kick is left to the next step.
  template <class Exec>
  void one_step(const Exec& exec, bool defer_powder_kick);
  // One velocity-Verlet step between frames `now` and `next` (kernels/step.hpp), timed by
  // stage when asked; a rebuilt list may renumber the grains in space order.
  template <class Exec>
  void advance(const Exec& exec, const FrameTerms& now, const FrameTerms& next, const EndOfStep& end);
  // The list's first build in a state: the powder renumbered in space order first (the
  // placement numbers the grains at random).
  void build_neighbors();
  // Every reorder_every_builds-th build, the powder is renumbered along a Morton curve and
  // the list built again (kernels/spatial_order.hpp). The forces are recomputed next, so
  // they need no renumbering.
  bool reorder_due() const;
  template <class Exec>
  void renumber_in_space_order(const Exec& exec);
  // The engine's counters, saved in a checkpoint by name.
  template <class Self, class Visitor>
  static void visit_counters(Self& self, Visitor&& visitor);
  // The spins a start takes, or at rest where the state has none.
  template <class View>
  void start_spins(const std::vector<double>& spin, const View& v, const char* name, const std::string& context);
  // The checkpoint's name of the grain pairs' springs, in the list's row order.
  static constexpr const char* pair_springs = "springs.pair";
  // The current index of grain `particle` (a linear search: ignite is called once a run).
  int index_of(int particle) const;
  void compute_forces();
  // Each body's frame work started at the present (whole) state (kernels/frame_work.hpp).
  void start_frame_work_now();
  void check_health();
  void stage_done(Kokkos::Timer& timer, double& bucket);
  void upload_placement(const Placement& p);

  RunConfig config_;
  ExecSpace exec_;
  std::unique_ptr<VialMotion> motion_;
  ReactionModel reaction_model_;
  StepSystem<memory_space> sys_;
  Kokkos::View<int*, memory_space> original_id_;  // the grain's own number, by current index
  SpaceOrdering<memory_space> ordering_;
  int builds_at_reorder_ = 0;
  long renumberings_ = 0;
  FrameTerms frame_now_;
  double dt_ = 0, time_ = 0;
  static constexpr long health_every = 100;
  double speed_limit_ = 0;  // m/s (engine/divergence.hpp)
  long steps_since_health_ = 0;
  long settling_steps_ = -1;  // while settling, the steps so far
  long step_ = 0;
  bool reaction_active_ = false, tracking_hits_ = false, fenced_ = false;
  StageTimes times_;
  HostThreads host_threads_ = HostThreads::adaptive;
  ThreadGovernor governor_;
};

#ifdef KOKKOS_ENABLE_SERIAL
extern template class SimulationOn<Kokkos::Serial>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
extern template class SimulationOn<Kokkos::OpenMP>;
#endif
#ifdef KOKKOS_ENABLE_CUDA
extern template class SimulationOn<Kokkos::Cuda>;
#endif

}  // namespace millfire
