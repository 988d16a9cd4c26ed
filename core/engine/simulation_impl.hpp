#pragma once
// The simulation on one Kokkos execution space: the bodies placed and settled, then the step
// of kernels/step.hpp between the vial's frames, the grains renumbered in space order now
// and then, and the copies out to the host.
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "engine/divergence.hpp"
#include "engine/engine_state.hpp"
#include "engine/frame_terms.hpp"
#include "engine/settling.hpp"
#include "engine/simulation.hpp"
#include "engine/state_transfer.hpp"
#include "engine/thread_governor.hpp"
#include "kernels/energy.hpp"
#include "kernels/health.hpp"
#include "kernels/spatial_order.hpp"
#include "kernels/step.hpp"
#include "model/grain_sizes.hpp"
#include "model/initial_placement.hpp"
#include "model/neighbor_reach.hpp"

namespace millfire {

ReactionModel reaction_model_from(const ReactionParams& p);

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
  explicit SimulationOn(const RunConfig& config, ExecSpace exec = ExecSpace())
      : config_(config), exec_(exec), motion_(make_vial_motion(config.motion)) {
    sys_.model.vial = {0.5 * config.vial.diameter, 0.5 * config.vial.length};
    sys_.model.laws = contact_laws_from(config.contact);
    reaction_model_ = reaction_model_from(config.reaction);
    dt_ = config.run.time_step;
    const int n = config.powder.count, nb = static_cast<int>(config.balls.size());
    sys_.state.powder = BodyViews<memory_space>("millfire::powder", n);
    sys_.state.balls = BodyViews<memory_space>("millfire::balls", nb);
    sys_.state.reaction = ReactionViews<memory_space>(n, config.reaction.initial_temperature);
    original_id_ = Kokkos::View<int*, memory_space>("millfire::powder::original_id", n);
    number_in_index_order(exec_, original_id_);
    upload_placement(place_bodies(config));
    const double interaction = interaction_radius_of(config);
    const double list_radius = interaction + config.neighbors.skin;
    sys_.neighbors = NeighborList<memory_space>(
        make_grid_shape({sys_.model.vial.half_length, sys_.model.vial.radius, sys_.model.vial.radius}, list_radius),
        interaction, config.neighbors.skin);
    sys_.ball_buffer = BallReductionBuffer<memory_space>(n, nb);
    sys_.impacts = ImpactRecorder<memory_space>(nb, 4096);
    if (config.reaction.start == IgnitionStart::hardest_hit)
      sys_.hardest_hit = Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", n);
    frame_now_ = frame_terms(motion_->at(0));
    speed_limit_ = speed_limit_of(*motion_, config.vial);
    build_neighbors();
    prepare_rotation(exec_, sys_, dt_);
    compute_forces();
  }

  BackendInfo backend() const override { return {ExecSpace::name(), exec_.concurrency(), device_bytes()}; }
  double time() const override { return time_; }
  long step_index() const override { return step_; }
  const VialMotion& motion() const override { return *motion_; }

  SettlingResult settle() override {
    const FrameTerms rest = frame_terms(make_resting_motion(motion_->at(0))->at(0));
    const int bodies = std::max(1, sys_.state.powder.size() + sys_.state.balls.size());
    const double drag_factor = std::exp(-config_.settling.drag * dt_);
    frame_now_ = rest;
    compute_forces();
    auto damped_steps = [&](long done, long count) {
      EndOfStep end;
      end.impacts = false;
      try {
        for (long k = 0; k < count; ++k)
          on_chosen_team([&](const auto& exec) {
            advance(exec, rest, rest, end);
            damp_velocities(exec, sys_.state.powder, drag_factor);
            damp_velocities(exec, sys_.state.balls, drag_factor);
          });
        settling_steps_ = done + count;
        check_health();
      } catch (const NonFinitePositions&) {
        settling_steps_ = done + count;
        check_health();
        throw;
      }
    };
    // Summed on one thread where the space allows (the Serial backend on the same memory):
    // the sum's rounding then follows the bodies' order alone, and the settling ends at the
    // same step whatever the threads and the machine's load.
    auto energy_per_body = [&] {
      double energy = 0;
      on_one_thread_if_host([&](const auto& exec) {
        energy = kinetic_energy(exec, sys_.state.powder) + kinetic_energy(exec, sys_.state.balls) +
                 rotational_energy(exec, sys_.state.powder) + rotational_energy(exec, sys_.state.balls);
      });
      return energy / bodies;
    };
    const SettlingResult r = settle_bed(config_.settling, dt_, damped_steps, energy_per_body);
    settling_steps_ = -1;
    frame_now_ = frame_terms(motion_->at(time_));
    compute_forces();
    return r;
  }

  // Every step but the last leaves the powder's closing kick to the next one's kick-drift
  // where the backend allows (kernels/fused_step.hpp): the state is whole again on return.
  // Not while the ball's hits are tracked: they read the grains' velocities after a step.
  // Every health_every steps the state is checked (kernels/health.hpp): a run that left the
  // physical stops with RunDiverged.
  void steps(long count) override {
    try {
      for (long k = 0; k < count; ++k) {
        const bool defer_powder_kick =
            Form::template can_defer_powder_kick<ExecSpace> && k + 1 < count && !tracking_hits_;
        on_chosen_team([&](const auto& exec) { one_step(exec, defer_powder_kick); });
        if (++steps_since_health_ >= health_every) check_health();
      }
    } catch (const NonFinitePositions&) {  // the list's rebuild test saw them first
      check_health();
      throw;
    }
  }

  void ignite(int particle) override {
    auto ignition_time = Kokkos::subview(sys_.state.reaction.ignition_time, index_of(particle));
    Kokkos::deep_copy(exec_, ignition_time, time_);
    exec_.fence();
    reaction_active_ = true;
  }
  void track_ball_hits(bool on) override {
    if (on && sys_.hardest_hit.extent(0) != static_cast<size_t>(sys_.state.powder.size()))
      sys_.hardest_hit =
          Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", sys_.state.powder.size());
    if (on && !tracking_hits_) Kokkos::deep_copy(exec_, sys_.hardest_hit, 0.0);
    tracking_hits_ = on;
  }
  int hardest_hit_particle() override {
    const int k = sys_.hardest_hit.extent(0) ? strongest_hit(exec_, sys_.hardest_hit) : -1;
    if (k < 0) return -1;
    int id = 0;
    Kokkos::deep_copy(exec_, id, Kokkos::subview(original_id_, k));
    exec_.fence();
    return id;
  }

  HostState copy_state(StateParts parts) const override {
    exec_.fence();
    HostState h;
    h.time = time_;
    using host_ids = decltype(Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_));
    const host_ids id = parts == StateParts::balls
                            ? host_ids()  // no grain is copied
                            : Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_);
    FieldsToHost<host_ids> to_host{{}, id};
    auto want = [&](const char* name, std::vector<double>& out) { to_host.wanted.push_back({name, &out}); };
    if (parts == StateParts::balls) {
      want("balls.position", h.ball_position);
      want("balls.velocity", h.ball_velocity);
    } else {
      want("powder.position", h.powder_position);
      want("powder.radius", h.powder_radius);
      want("balls.position", h.ball_position);
      want("balls.radius", h.ball_radius);
      want("powder.ignition_time", h.ignition_time);
      want("powder.temperature", h.temperature);
    }
    if (parts == StateParts::bodies_and_velocities) {
      want("powder.velocity", h.powder_velocity);
      want("balls.velocity", h.ball_velocity);
      want("powder.spin", h.powder_spin);
      want("balls.spin", h.ball_spin);
    }
    visit_state_fields(sys_, original_id_, to_host);
    return h;
  }

  void start_from(const HostState& s, long step) override {
    number_in_index_order(exec_, original_id_);  // the state is in the grains' own order
    const std::string context = "start_from: the state is of another config";
    copy_from_host(s.powder_position, sys_.state.powder.position, "powder.position", context);
    copy_from_host(s.powder_velocity, sys_.state.powder.velocity, "powder.velocity", context);
    copy_from_host(s.ball_position, sys_.state.balls.position, "balls.position", context);
    copy_from_host(s.ball_velocity, sys_.state.balls.velocity, "balls.velocity", context);
    start_spins(s.powder_spin, sys_.state.powder.spin, "powder.spin", context);  // none without friction
    start_spins(s.ball_spin, sys_.state.balls.spin, "balls.spin", context);
    step_ = step;
    time_ = step * dt_;
    frame_now_ = frame_terms(motion_->at(time_));
    check_health();  // a state that is not physical is refused before any step
    build_neighbors();
    if (sys_.history.on) sys_.history.clear(exec_, sys_.neighbors.rows());
    compute_forces();
    exec_.fence();
  }

  EngineCheckpoint checkpoint() const override {
    exec_.fence();
    if (sys_.deferred_kick.pending) throw std::logic_error("checkpoint: the state is not whole between steps");
    EngineCheckpoint c;
    c.step = step_;
    visit_state_fields(sys_, original_id_, FieldsToCheckpoint{c});
    if (sys_.history.on) c.reals[pair_springs] = sys_.history.pairs_in_row_order();
    c.neighbors = sys_.neighbors.saved_state();
    visit_counters(*this, [&](const char* name, const auto& value) { c.counters[name] = static_cast<long>(value); });
    return c;
  }

  void resume(const EngineCheckpoint& c) override {
    const auto& hits = c.real("powder.ball_hit_force");  // allocated while the hits are tracked
    if (hits.size() != sys_.hardest_hit.extent(0))
      sys_.hardest_hit = Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", hits.size());
    FieldsFromCheckpoint from{c, {}};
    visit_state_fields(sys_, original_id_, from);
    from.refuse_the_rest({pair_springs});
    Kokkos::deep_copy(exec_, sys_.impacts.event_count, 0);
    sys_.neighbors.restore(exec_, c.neighbors);
    if (sys_.history.on) {
      sys_.history.restore_pairs(exec_, sys_.neighbors.rows(), c.real(pair_springs));
      sys_.history.mark_touching(exec_);
    } else if (!c.real(pair_springs).empty()) {
      throw std::invalid_argument("resume: the checkpoint has contact springs and the config no friction");
    }
    sys_.deferred_kick.pending = false;
    times_ = StageTimes{};
    visit_counters(*this, [&](const char* name, auto& value) {
      const auto at = c.counters.find(name);
      if (at == c.counters.end()) throw std::invalid_argument(std::string("resume: the checkpoint has no ") + name);
      value = static_cast<std::decay_t<decltype(value)>>(at->second);
    });
    step_ = c.step;
    time_ = step_ * dt_;
    frame_now_ = frame_terms(motion_->at(time_));
    exec_.fence();
  }

  std::vector<ImpactEvent> drain_impacts(long& lost) override {
    int count = 0;
    Kokkos::deep_copy(exec_, count, sys_.impacts.event_count);
    exec_.fence();
    const int capacity = static_cast<int>(sys_.impacts.events.extent(0));
    lost = std::max(0, count - capacity);
    std::vector<ImpactEvent> events(std::min(count, capacity));
    if (!events.empty()) {
      auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), sys_.impacts.events);
      std::copy(host.data(), host.data() + events.size(), events.begin());
    }
    Kokkos::deep_copy(exec_, sys_.impacts.event_count, 0);
    return events;
  }

  StageTimes stage_times() const override {
    StageTimes t = times_;
    t.neighbor_builds = sys_.neighbors.builds();
    t.fenced = fenced_;
    t.governed_steps = governor_.steps();
    t.steps_on_one_thread = governor_.steps_on_one_thread();
    return t;
  }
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
  // How the step's per-body stages are launched (kernels/step.hpp); fused unless a test asks.
  // The grain's own number of each current index (kernels/spatial_order.hpp).
  const Kokkos::View<int*, memory_space>& original_id() const { return original_id_; }

  size_t device_bytes() const {
    FieldBytes fields;
    visit_state_fields(sys_, original_id_, fields);
    return fields.bytes + sys_.neighbors.device_bytes() + ordering_.device_bytes() + sys_.history.layout_bytes() +
           view_bytes(sys_.ball_buffer.partial, sys_.impacts.events, sys_.impacts.event_count);
  }

 private:
  // step(exec) on the team the governor chose, all threads or one (engine/thread_governor.hpp),
  // timed for its next choice; on exec_ alone where the space has no such choice or the
  // threads are fixed.
  template <class Step>
  void on_chosen_team(Step&& step) {
    if constexpr (can_run_on_one_thread<ExecSpace>) {
      if (host_threads_ == HostThreads::adaptive) {
        const Kokkos::Timer timer;
        with_team(step);
        governor_.after_step(timer.seconds());
        return;
      }
    }
    step(exec_);
  }
  // f(Kokkos::Serial) where the steps may run on one thread, else f(exec_).
  template <class F>
  void on_one_thread_if_host(F&& f) {
    if constexpr (can_run_on_one_thread<ExecSpace>)
      f(Kokkos::Serial());
    else
      f(exec_);
  }
  // f(exec) on the team that runs the steps now.
  template <class F>
  void with_team(F&& f) {
    if constexpr (can_run_on_one_thread<ExecSpace>) {
      if (host_threads_ == HostThreads::adaptive && governor_.team() == HostTeam::one_thread)
        return f(Kokkos::Serial());
    }
    f(exec_);
  }
  // One step; with `defer_powder_kick` the powder's closing kick is left to the next step.
  template <class Exec>
  void one_step(const Exec& exec, bool defer_powder_kick) {
    const FrameTerms next = frame_terms(motion_->at(time_ + dt_));
    EndOfStep end;
    end.time = (step_ + 1) * dt_;
    end.reaction = reaction_active_;
    end.model = reaction_model_;
    end.vial = sys_.model.vial;
    end.powder_kick = !defer_powder_kick;
    end.track_hits = tracking_hits_;
    end.spread_ignition = reaction_active_ && (step_ + 1) % config_.reaction.check_interval_steps == 0;
    advance(exec, frame_now_, next, end);
    frame_now_ = next;
    ++step_;
    time_ = end.time;
    ++times_.steps;
  }
  // One velocity-Verlet step between frames `now` and `next` (kernels/step.hpp), timed by
  // stage when asked; a rebuilt list may renumber the grains in space order.
  template <class Exec>
  void advance(const Exec& exec, const FrameTerms& now, const FrameTerms& next, const EndOfStep& end) {
    struct Hooks {
      SimulationOn& sim;
      const Exec& exec;
      Kokkos::Timer timer;
      void done(StepStage stage) {
        StageTimes& t = sim.times_;
        double* bucket[] = {&t.integration, &t.neighbors, &t.forces, &t.integration, &t.reaction};
        sim.stage_done(timer, *bucket[static_cast<int>(stage)]);
      }
      void rebuilt() {
        if (sim.reorder_due()) sim.renumber_in_space_order(exec);
      }
    };
    verlet_step<Form>(exec, sys_, now, next, dt_, end, Hooks{*this, exec, {}});
  }
  // The list's first build in a state: the powder renumbered in space order first (the
  // placement numbers the grains at random).
  void build_neighbors() {
    if (config_.neighbors.reorder_every_builds > 0)
      renumber_in_space_order(exec_);
    else
      sys_.neighbors.build(exec_, sys_.state.powder.position);
  }
  // Every reorder_every_builds-th build, the powder is renumbered along a Morton curve and
  // the list built again (kernels/spatial_order.hpp). The forces are recomputed next, so
  // they need no renumbering.
  bool reorder_due() const {
    const int every = config_.neighbors.reorder_every_builds;
    return every > 0 && sys_.neighbors.builds() - builds_at_reorder_ >= every;
  }
  template <class Exec>
  void renumber_in_space_order(const Exec& exec) {
    ordering_.order(exec, sys_.state.powder.position, sys_.neighbors.grid().shape());
    visit_state_fields(sys_, original_id_, FieldsFollowRenumbering<Exec, SpaceOrdering<memory_space>>{exec, ordering_});
    sys_.neighbors.follow_renumbering(exec, ordering_);
    sys_.neighbors.build(exec, sys_.state.powder.position);
    if (sys_.history.on) sys_.history.follow_renumbering(exec, sys_.neighbors.rows(), ordering_.last_order());
    builds_at_reorder_ = sys_.neighbors.builds();
    ++renumberings_;
  }
  // The engine's counters, saved in a checkpoint by name.
  template <class Self, class Visitor>
  static void visit_counters(Self& self, Visitor&& visitor) {
    visitor("builds_at_reorder", self.builds_at_reorder_);
    visitor("renumberings", self.renumberings_);
    visitor("steps_since_health", self.steps_since_health_);
    visitor("timed_steps", self.times_.steps);
    visitor("reaction_active", self.reaction_active_);
    visitor("tracking_hits", self.tracking_hits_);
  }
  // The spins a start takes, or at rest where the state has none.
  template <class View>
  void start_spins(const std::vector<double>& spin, const View& v, const char* name, const std::string& context) {
    if (spin.empty())
      Kokkos::deep_copy(exec_, v, 0.0);
    else
      copy_from_host(spin, v, name, context);
  }
  // The checkpoint's name of the grain pairs' springs, in the list's row order.
  static constexpr const char* pair_springs = "springs.pair";
  // The current index of grain `particle` (a linear search: ignite is called once a run).
  int index_of(int particle) const {
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_);
    for (size_t k = 0; k < id.extent(0); ++k)
      if (id(k) == particle) return static_cast<int>(k);
    throw std::out_of_range("ignite: no grain " + std::to_string(particle));
  }
  void compute_forces() { millfire::compute_forces(exec_, sys_); }
  void check_health() {
    steps_since_health_ = 0;
    StateHealth h;
    with_team([&](const auto& exec) { h = state_health(exec, sys_.state, sys_.model.vial, speed_limit_); });
    if (h.sound()) return;
    auto findings = [](const BodyHealth& b) {
      return HealthFindings{b.non_finite, b.outside, b.too_fast, b.farthest_out, b.fastest};
    };
    char when[96];
    if (settling_steps_ >= 0)
      std::snprintf(when, sizeof when, "while settling, after %ld steps", settling_steps_);
    else
      std::snprintf(when, sizeof when, "at step %ld (t = %.6g s)", step_, time_);
    throw RunDiverged(divergence_message(config_, findings(h.powder), findings(h.balls), when), step_, time_);
  }
  void stage_done(Kokkos::Timer& timer, double& bucket) {
    if (!fenced_) return;
    exec_.fence();
    bucket += timer.seconds();
    timer.reset();
  }
  void upload_placement(const Placement& p) {
    auto fill = [&](BodyViews<memory_space>& b, const std::vector<std::array<double, 3>>& at, auto radius_of,
                    auto mass_of) {
      auto pos = Kokkos::create_mirror_view(b.position);
      auto rad = Kokkos::create_mirror_view(b.radius);
      auto mass = Kokkos::create_mirror_view(b.mass);
      for (size_t i = 0; i < at.size(); ++i) {
        for (int d = 0; d < 3; ++d) pos(i, d) = at[i][d];
        rad(i) = radius_of(i);
        mass(i) = mass_of(i);
      }
      Kokkos::deep_copy(b.position, pos);
      Kokkos::deep_copy(b.radius, rad);
      Kokkos::deep_copy(b.mass, mass);
    };
    fill(
        sys_.state.powder, p.powder_position, [&](size_t i) { return p.powder_radius[i]; },
        [&](size_t i) { return grain_mass(config_.powder, 2 * p.powder_radius[i]); });
    fill(
        sys_.state.balls, p.ball_position, [&](size_t i) { return 0.5 * config_.balls[i].diameter; },
        [&](size_t i) { return config_.balls[i].mass; });
  }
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

}  // namespace millfire
