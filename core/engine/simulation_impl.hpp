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
#include "engine/frame_terms.hpp"
#include "engine/simulation.hpp"
#include "kernels/energy.hpp"
#include "kernels/health.hpp"
#include "kernels/spatial_order.hpp"
#include "kernels/step.hpp"
#include "model/grain_sizes.hpp"
#include "model/initial_placement.hpp"
#include "model/neighbor_reach.hpp"

namespace millfire {

ReactionModel reaction_model_from(const ReactionParams& p);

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
    const long max_steps = static_cast<long>(std::ceil(config_.settling.max_time / dt_));
    constexpr long check_every = 200;
    const double drag_factor = std::exp(-config_.settling.drag * dt_);
    SettlingResult r;
    frame_now_ = rest;
    compute_forces();
    while (r.steps < max_steps) {
      EndOfStep end;
      end.impacts = false;
      try {
        for (long k = 0; k < check_every; ++k) {
          advance(rest, rest, end);
          damp_velocities(exec_, sys_.state.powder, drag_factor);
          damp_velocities(exec_, sys_.state.balls, drag_factor);
        }
        settling_steps_ = r.steps + check_every;
        check_health();
      } catch (const NonFinitePositions&) {
        settling_steps_ = r.steps + check_every;
        check_health();
        throw;
      }
      r.steps += check_every;
      r.kinetic_energy_per_body =
          (kinetic_energy(exec_, sys_.state.powder) + kinetic_energy(exec_, sys_.state.balls) +
           rotational_energy(exec_, sys_.state.powder) + rotational_energy(exec_, sys_.state.balls)) /
          bodies;
      if (r.kinetic_energy_per_body < config_.settling.kinetic_energy_per_body && r.steps >= 2 * check_every) {
        r.converged = true;
        break;
      }
    }
    settling_steps_ = -1;
    r.settling_time = r.steps * dt_;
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
        one_step(Form::template can_defer_powder_kick<ExecSpace> && k + 1 < count && !tracking_hits_);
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
    if (parts == StateParts::balls) {
      copy_out(sys_.state.balls.position, h.ball_position);
      copy_out(sys_.state.balls.velocity, h.ball_velocity);
      return h;
    }
    const bool with_velocities = parts == StateParts::bodies_and_velocities;
    copy_out(sys_.state.powder.position, h.powder_position);
    copy_out(sys_.state.powder.radius, h.powder_radius);
    copy_out(sys_.state.balls.position, h.ball_position);
    copy_out(sys_.state.balls.radius, h.ball_radius);
    copy_out(sys_.state.reaction.ignition_time, h.ignition_time);
    copy_out(sys_.state.reaction.temperature, h.temperature);
    if (with_velocities) {
      copy_out(sys_.state.powder.velocity, h.powder_velocity);
      copy_out(sys_.state.balls.velocity, h.ball_velocity);
    }
    // Back to the grains' own numbers (kernels/spatial_order.hpp).
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_);
    to_original_order(id, h.powder_position, 3);
    to_original_order(id, h.powder_radius, 1);
    to_original_order(id, h.ignition_time, 1);
    to_original_order(id, h.temperature, 1);
    if (with_velocities) to_original_order(id, h.powder_velocity, 3);
    return h;
  }

  void restore(const HostState& s, long step) override {
    number_in_index_order(exec_, original_id_);  // the saved state is in the grains' own order
    copy_in(s.powder_position, sys_.state.powder.position);
    copy_in(s.powder_velocity, sys_.state.powder.velocity);
    copy_in(s.ball_position, sys_.state.balls.position);
    copy_in(s.ball_velocity, sys_.state.balls.velocity);
    step_ = step;
    time_ = step * dt_;
    frame_now_ = frame_terms(motion_->at(time_));
    check_health();  // a state that is not physical is refused before any step
    build_neighbors();
    if (sys_.history.on) {  // the saved state holds no spins or springs: they start at rest
      Kokkos::deep_copy(exec_, sys_.state.powder.spin, 0.0);
      Kokkos::deep_copy(exec_, sys_.state.balls.spin, 0.0);
      sys_.history.clear(exec_, sys_.neighbors.rows());
    }
    compute_forces();
    exec_.fence();
  }

  EngineCheckpoint checkpoint() const override {
    exec_.fence();
    if (sys_.powder_kick_pending) throw std::logic_error("checkpoint: the state is not whole between steps");
    EngineCheckpoint c;
    c.step = step_;
    auto bodies = [](const BodyViews<memory_space>& b, BodiesState& out) {
      copy_out(b.position, out.position);
      copy_out(b.velocity, out.velocity);
      copy_out(b.force, out.force);
      copy_out(b.radius, out.radius);
      copy_out(b.mass, out.mass);
      copy_out(b.spin, out.spin);
      copy_out(b.torque, out.torque);
    };
    bodies(sys_.state.powder, c.powder);
    bodies(sys_.state.balls, c.balls);
    copy_out(original_id_, c.original_id);
    const auto& r = sys_.state.reaction;
    copy_out(r.ignition_time, c.ignition_time);
    copy_out(r.conversion, c.conversion);
    copy_out(r.temperature, c.temperature);
    copy_out(sys_.hardest_hit, c.hardest_hit);
    const auto& i = sys_.impacts;
    copy_out_by_element(i.in_contact, c.impact_in_contact);
    copy_out_by_element(i.time_in, c.impact_time_in);
    copy_out_by_element(i.speed_in, c.impact_speed_in);
    copy_out_by_element(i.free_approach, c.impact_free_approach);
    c.neighbors = sys_.neighbors.saved_state();
    if (sys_.history.on) {
      const auto& h = sys_.history;
      c.springs.pairs = h.pairs_in_row_order();
      copy_out(h.wall, c.springs.wall);
      copy_out(h.ball_particle, c.springs.ball_particle);
      copy_out(h.ball_wall, c.springs.ball_wall);
      copy_out(h.ball_ball, c.springs.ball_ball);
    }
    c.builds_at_reorder = builds_at_reorder_;
    c.renumberings = renumberings_;
    c.steps_since_health = steps_since_health_;
    c.timed_steps = times_.steps;
    c.reaction_active = reaction_active_;
    c.tracking_hits = tracking_hits_;
    return c;
  }

  void resume(const EngineCheckpoint& c) override {
    auto bodies = [](const BodiesState& in, BodyViews<memory_space>& b) {
      copy_in(in.position, b.position);
      copy_in(in.velocity, b.velocity);
      copy_in(in.force, b.force);
      copy_in(in.radius, b.radius);
      copy_in(in.mass, b.mass);
      copy_in(in.spin, b.spin);
      copy_in(in.torque, b.torque);
    };
    bodies(c.powder, sys_.state.powder);
    bodies(c.balls, sys_.state.balls);
    copy_in(c.original_id, original_id_);
    auto& r = sys_.state.reaction;
    copy_in(c.ignition_time, r.ignition_time);
    copy_in(c.conversion, r.conversion);
    copy_in(c.temperature, r.temperature);
    if (c.hardest_hit.size() != sys_.hardest_hit.extent(0))
      sys_.hardest_hit =
          Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", c.hardest_hit.size());
    copy_in(c.hardest_hit, sys_.hardest_hit);
    auto& i = sys_.impacts;
    copy_in_by_element(c.impact_in_contact, i.in_contact);
    copy_in_by_element(c.impact_time_in, i.time_in);
    copy_in_by_element(c.impact_speed_in, i.speed_in);
    copy_in_by_element(c.impact_free_approach, i.free_approach);
    Kokkos::deep_copy(exec_, i.event_count, 0);
    sys_.neighbors.restore(exec_, c.neighbors);
    if (sys_.history.on) {
      auto& h = sys_.history;
      h.restore_pairs(exec_, sys_.neighbors.rows(), c.springs.pairs);
      copy_in(c.springs.wall, h.wall);
      copy_in(c.springs.ball_particle, h.ball_particle);
      copy_in(c.springs.ball_wall, h.ball_wall);
      copy_in(c.springs.ball_ball, h.ball_ball);
      h.mark_touching(exec_);
    } else if (!c.springs.pairs.empty() || !c.springs.wall.empty()) {
      throw std::invalid_argument("restore: the saved state has contact springs and the config no friction");
    }
    sys_.powder_kick_pending = false;
    builds_at_reorder_ = c.builds_at_reorder;
    renumberings_ = c.renumberings;
    steps_since_health_ = c.steps_since_health;
    times_ = StageTimes{};
    times_.steps = c.timed_steps;
    reaction_active_ = c.reaction_active;
    tracking_hits_ = c.tracking_hits;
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
    return t;
  }
  void set_stage_timing(bool fenced) override { fenced_ = fenced; }
  // What the tests that audit the real step read between steps (not part of the engine's
  // interface): the bodies in their current order, the neighbour list, the contact model.
  const SystemState<memory_space>& device_state() const { return sys_.state; }
  const NeighborList<memory_space>& neighbor_list() const { return sys_.neighbors; }
  const ContactModel& contact_model() const { return sys_.model; }
  long renumberings() const { return renumberings_; }
  // How the step's per-body stages are launched (kernels/step.hpp); fused unless a test asks.
  // The grain's own number of each current index (kernels/spatial_order.hpp).
  const Kokkos::View<int*, memory_space>& original_id() const { return original_id_; }

  size_t device_bytes() const {
    size_t bytes = sys_.neighbors.device_bytes() + ordering_.device_bytes() +
                   view_bytes(sys_.hardest_hit, sys_.ball_buffer.partial);
    for (const auto* b : {&sys_.state.powder, &sys_.state.balls})
      bytes += view_bytes(b->position, b->velocity, b->force, b->radius, b->mass, b->spin, b->torque);
    bytes += sys_.history.device_bytes();
    const auto& r = sys_.state.reaction;
    return bytes + view_bytes(r.ignition_time, r.conversion, r.temperature, original_id_);
  }

 private:
  // One step; with `defer_powder_kick` the powder's closing kick is left to the next step.
  void one_step(bool defer_powder_kick) {
    const FrameTerms next = frame_terms(motion_->at(time_ + dt_));
    EndOfStep end;
    end.time = (step_ + 1) * dt_;
    end.reaction = reaction_active_;
    end.model = reaction_model_;
    end.vial = sys_.model.vial;
    end.powder_kick = !defer_powder_kick;
    end.track_hits = tracking_hits_;
    end.spread_ignition = reaction_active_ && (step_ + 1) % config_.reaction.check_interval_steps == 0;
    advance(frame_now_, next, end);
    frame_now_ = next;
    ++step_;
    time_ = end.time;
    ++times_.steps;
  }
  // One velocity-Verlet step between frames `now` and `next` (kernels/step.hpp), timed by
  // stage when asked; a rebuilt list may renumber the grains in space order.
  void advance(const FrameTerms& now, const FrameTerms& next, const EndOfStep& end) {
    struct Hooks {
      SimulationOn& sim;
      Kokkos::Timer timer;
      void done(StepStage stage) {
        StageTimes& t = sim.times_;
        double* bucket[] = {&t.integration, &t.neighbors, &t.forces, &t.integration, &t.reaction};
        sim.stage_done(timer, *bucket[static_cast<int>(stage)]);
      }
      void rebuilt() {
        if (sim.reorder_due()) sim.renumber_in_space_order();
      }
    };
    verlet_step<Form>(exec_, sys_, now, next, dt_, end, Hooks{*this, {}});
  }
  // The list's first build in a state: the powder renumbered in space order first (the
  // placement numbers the grains at random).
  void build_neighbors() {
    if (config_.neighbors.reorder_every_builds > 0)
      renumber_in_space_order();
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
  void renumber_in_space_order() {
    ordering_.order(exec_, sys_.state.powder.position, sys_.neighbors.grid().shape());
    const auto& p = sys_.state.powder;
    const auto& r = sys_.state.reaction;
    ordering_.gather(exec_, p.position, p.velocity, p.radius, p.mass, r.ignition_time, r.conversion, r.temperature,
                     sys_.hardest_hit, original_id_, p.spin);
    sys_.history.gather_per_grain(exec_, ordering_);
    sys_.neighbors.follow_renumbering(exec_, ordering_);
    sys_.neighbors.build(exec_, p.position);
    if (sys_.history.on) sys_.history.follow_renumbering(exec_, sys_.neighbors.rows(), ordering_.last_order());
    builds_at_reorder_ = sys_.neighbors.builds();
    ++renumberings_;
  }
  // The current index of grain `particle` (a linear search: ignite is called once a run).
  int index_of(int particle) const {
    const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_);
    for (size_t k = 0; k < id.extent(0); ++k)
      if (id(k) == particle) return static_cast<int>(k);
    throw std::out_of_range("ignite: no grain " + std::to_string(particle));
  }
  template <class Ids>
  static void to_original_order(const Ids& id, std::vector<double>& values, int width) {
    if (values.empty()) return;
    std::vector<double> own(values.size());
    for (size_t k = 0; k < id.extent(0); ++k)
      for (int c = 0; c < width; ++c) own[static_cast<size_t>(id(k)) * width + c] = values[k * width + c];
    values.swap(own);
  }
  void compute_forces() { millfire::compute_forces(exec_, sys_); }
  void check_health() {
    steps_since_health_ = 0;
    const StateHealth h = state_health(exec_, sys_.state, sys_.model.vial, speed_limit_);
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
  template <class View, class T>
  static void copy_in(const std::vector<T>& in, const View& v) {
    if (in.size() != v.span()) throw std::invalid_argument("restore: the saved state does not match the config");
    auto host = Kokkos::create_mirror_view(v);
    std::copy(in.begin(), in.end(), host.data());
    Kokkos::deep_copy(v, host);
  }
  template <class View, class T>
  static void copy_out(const View& v, std::vector<T>& out) {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    out.assign(host.data(), host.data() + host.span());
  }
  // A (ball, wall) table element by element, whatever the backend's layout.
  template <class View, class T>
  static void copy_out_by_element(const View& v, std::vector<T>& out) {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    out.clear();
    for (size_t b = 0; b < host.extent(0); ++b)
      for (size_t w = 0; w < host.extent(1); ++w) out.push_back(host(b, w));
  }
  template <class View, class T>
  static void copy_in_by_element(const std::vector<T>& in, const View& v) {
    if (in.size() != v.extent(0) * v.extent(1))
      throw std::invalid_argument("restore: the saved state does not match the config");
    auto host = Kokkos::create_mirror_view(v);
    size_t k = 0;
    for (size_t b = 0; b < host.extent(0); ++b)
      for (size_t w = 0; w < host.extent(1); ++w) host(b, w) = in[k++];
    Kokkos::deep_copy(v, host);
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
};

}  // namespace millfire
