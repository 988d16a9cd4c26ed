#pragma once
// The step of docs/model.md section 5 on one Kokkos execution space:
//   kick_drift -> neighbours -> forces -> kick -> impacts -> reaction
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>

#include "engine/contact_calibration.hpp"
#include "engine/frame_terms.hpp"
#include "engine/simulation.hpp"
#include "kernels/ball_hits.hpp"
#include "kernels/contact_forces.hpp"
#include "kernels/energy.hpp"
#include "kernels/fused_step.hpp"
#include "kernels/spatial_order.hpp"
#include "model/initial_placement.hpp"

namespace millfire {

ReactionModel reaction_model_from(const ReactionParams& p);
double interaction_radius_of(const RunConfig& c);

template <class ExecSpace>
class SimulationOn final : public Simulation {
  using memory_space = typename ExecSpace::memory_space;

 public:
  explicit SimulationOn(const RunConfig& config, ExecSpace exec = ExecSpace())
      : config_(config), exec_(exec), motion_(make_vial_motion(config.motion)) {
    model_.vial = {0.5 * config.vial.diameter, 0.5 * config.vial.length};
    model_.laws = contact_laws_from(config.contact);
    reaction_model_ = reaction_model_from(config.reaction);
    dt_ = config.run.time_step;
    const int n = config.powder.count, nb = static_cast<int>(config.balls.size());
    state_.powder = BodyViews<memory_space>("millfire::powder", n);
    state_.balls = BodyViews<memory_space>("millfire::balls", nb);
    state_.reaction = ReactionViews<memory_space>(n, config.reaction.initial_temperature);
    original_id_ = Kokkos::View<int*, memory_space>("millfire::powder::original_id", n);
    number_in_index_order(exec_, original_id_);
    upload_placement(place_bodies(config));
    const double interaction = interaction_radius_of(config);
    const double list_radius = interaction + config.neighbors.skin;
    neighbors_ = NeighborList<memory_space>(
        make_grid_shape({model_.vial.half_length, model_.vial.radius, model_.vial.radius}, list_radius), interaction,
        config.neighbors.skin);
    ball_buffer_ = BallReductionBuffer<memory_space>(n, nb);
    impacts_ = ImpactRecorder<memory_space>(nb, 4096);
    if (config.reaction.start == IgnitionStart::hardest_hit)
      hardest_hit_ = Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", n);
    frame_now_ = frame_terms(motion_->at(0));
    build_neighbors();
    compute_forces();
  }

  std::string backend() const override { return ExecSpace::name(); }
  int concurrency() const override { return exec_.concurrency(); }
  double time() const override { return time_; }
  long step_index() const override { return step_; }
  const VialMotion& motion() const override { return *motion_; }

  SettlingResult settle() override {
    const FrameTerms rest = frame_terms(make_resting_motion(motion_->at(0))->at(0));
    const int bodies = std::max(1, state_.powder.size() + state_.balls.size());
    const long max_steps = static_cast<long>(std::ceil(config_.settling.max_time / dt_));
    constexpr long check_every = 200;
    const double drag_factor = std::exp(-config_.settling.drag * dt_);
    SettlingResult r;
    frame_now_ = rest;
    compute_forces();
    while (r.steps < max_steps) {
      EndOfStep end;
      end.impacts = false;
      for (long k = 0; k < check_every; ++k) {
        advance(rest, rest, end);
        damp_velocities(exec_, state_.powder, drag_factor);
        damp_velocities(exec_, state_.balls, drag_factor);
      }
      r.steps += check_every;
      r.kinetic_energy_per_body =
          (kinetic_energy(exec_, state_.powder) + kinetic_energy(exec_, state_.balls)) / bodies;
      if (r.kinetic_energy_per_body < config_.settling.kinetic_energy_per_body && r.steps >= 2 * check_every) {
        r.converged = true;
        break;
      }
    }
    r.settling_time = r.steps * dt_;
    frame_now_ = frame_terms(motion_->at(time_));
    compute_forces();
    return r;
  }

  void step() override { step(false); }
  // Every step but the last leaves the powder's closing kick to the next one's kick-drift
  // where the backend allows (kernels/fused_step.hpp): the state is whole again on return.
  // Not while the ball's hits are tracked: they read the grains' velocities after a step.
  void steps(long count) override {
    for (long k = 0; k < count; ++k) step(can_defer_powder_kick<ExecSpace> && k + 1 < count && !tracking_hits_);
  }

  void ignite(int particle) override {
    auto ignition_time = Kokkos::subview(state_.reaction.ignition_time, index_of(particle));
    Kokkos::deep_copy(exec_, ignition_time, time_);
    exec_.fence();
    reaction_active_ = true;
  }
  void track_ball_hits(bool on) override {
    if (on && hardest_hit_.extent(0) != static_cast<size_t>(state_.powder.size()))
      hardest_hit_ = Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", state_.powder.size());
    if (on && !tracking_hits_) Kokkos::deep_copy(exec_, hardest_hit_, 0.0);
    tracking_hits_ = on;
  }
  int hardest_hit_particle() override {
    const int k = hardest_hit_.extent(0) ? strongest_hit(exec_, hardest_hit_) : -1;
    if (k < 0) return -1;
    int id = 0;
    Kokkos::deep_copy(exec_, id, Kokkos::subview(original_id_, k));
    exec_.fence();
    return id;
  }

  HostState host_state(bool with_velocities) const override {
    exec_.fence();
    HostState h;
    h.time = time_;
    copy_out(state_.powder.position, h.powder_position);
    copy_out(state_.powder.radius, h.powder_radius);
    copy_out(state_.balls.position, h.ball_position);
    copy_out(state_.balls.radius, h.ball_radius);
    copy_out(state_.reaction.ignition_time, h.ignition_time);
    copy_out(state_.reaction.temperature, h.temperature);
    if (with_velocities) {
      copy_out(state_.powder.velocity, h.powder_velocity);
      copy_out(state_.balls.velocity, h.ball_velocity);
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
    copy_in(s.powder_position, state_.powder.position);
    copy_in(s.powder_velocity, state_.powder.velocity);
    copy_in(s.ball_position, state_.balls.position);
    copy_in(s.ball_velocity, state_.balls.velocity);
    step_ = step;
    time_ = step * dt_;
    frame_now_ = frame_terms(motion_->at(time_));
    build_neighbors();
    compute_forces();
    exec_.fence();
  }

  void ball_state(std::vector<double>& position, std::vector<double>& velocity) const override {
    exec_.fence();
    copy_out(state_.balls.position, position);
    copy_out(state_.balls.velocity, velocity);
  }

  std::vector<ImpactEvent> drain_impacts(long& lost) override {
    int count = 0;
    Kokkos::deep_copy(exec_, count, impacts_.event_count);
    exec_.fence();
    const int capacity = static_cast<int>(impacts_.events.extent(0));
    lost = std::max(0, count - capacity);
    std::vector<ImpactEvent> events(std::min(count, capacity));
    if (!events.empty()) {
      auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), impacts_.events);
      std::copy(host.data(), host.data() + events.size(), events.begin());
    }
    Kokkos::deep_copy(exec_, impacts_.event_count, 0);
    return events;
  }

  StageTimes stage_times() const override {
    StageTimes t = times_;
    t.neighbor_builds = neighbors_.builds();
    t.fenced = fenced_;
    return t;
  }
  void set_stage_timing(bool fenced) override { fenced_ = fenced; }
  // What the tests that audit the real step read between steps (not part of the engine's
  // interface): the bodies in their current order, the neighbour list, the contact model.
  const SystemState<memory_space>& device_state() const { return state_; }
  const NeighborList<memory_space>& neighbor_list() const { return neighbors_; }
  const ContactModel& contact_model() const { return model_; }
  long renumberings() const { return renumberings_; }
  // The grain's own number of each current index (kernels/spatial_order.hpp).
  const Kokkos::View<int*, memory_space>& original_id() const { return original_id_; }

  size_t device_bytes() const override {
    size_t bytes = neighbors_.device_bytes() + ordering_.device_bytes() + view_bytes(hardest_hit_, ball_buffer_.partial);
    for (const auto* b : {&state_.powder, &state_.balls})
      bytes += view_bytes(b->position, b->velocity, b->force, b->radius, b->mass);
    const auto& r = state_.reaction;
    return bytes + view_bytes(r.ignition_time, r.conversion, r.temperature, original_id_);
  }

 private:
  // One step; with `defer_powder_kick` the powder's closing kick is left to the next step.
  void step(bool defer_powder_kick) {
    const FrameTerms next = frame_terms(motion_->at(time_ + dt_));
    EndOfStep end;
    end.time = (step_ + 1) * dt_;
    end.reaction = reaction_active_;
    end.model = reaction_model_;
    end.vial = model_.vial;
    end.powder_kick = !defer_powder_kick;
    advance(frame_now_, next, end);
    frame_now_ = next;
    ++step_;
    time_ = end.time;
    Kokkos::Timer timer;
    if (tracking_hits_) track_hardest_ball_hits(exec_, state_, model_, hardest_hit_);
    if (reaction_active_ && step_ % config_.reaction.check_interval_steps == 0)
      spread_ignition(exec_, state_.reaction, neighbors_, state_.powder.position, reaction_model_, time_);
    stage_done(timer, times_.reaction);
    ++times_.steps;
  }
  // One velocity-Verlet step between frames `now` and `next` (docs/model.md section 5); the
  // closing kick also advances Eq. (2) and the impact bookkeeping (kernels/fused_step.hpp).
  // The powder's closing kick is done at the start when the last step left it undone.
  void advance(const FrameTerms& now, const FrameTerms& next, const EndOfStep& end) {
    Kokkos::Timer timer;
    const DisplacementBound moved =
        begin_step(exec_, state_.powder, state_.balls, now, dt_, neighbors_.watch(), powder_kick_pending_);
    powder_kick_pending_ = !end.powder_kick;
    stage_done(timer, times_.integration);
    if (neighbors_.rebuild_if_moved(exec_, state_.powder.position, moved) && reorder_due()) renumber_in_space_order();
    stage_done(timer, times_.neighbors);
    compute_forces();
    stage_done(timer, times_.forces);
    end_step(exec_, state_, next, dt_, end, impacts_);
    stage_done(timer, times_.integration);
  }
  // The list's first build in a state: the powder renumbered in space order first (the
  // placement numbers the grains at random).
  void build_neighbors() {
    if (config_.neighbors.reorder_every_builds > 0)
      renumber_in_space_order();
    else
      neighbors_.build(exec_, state_.powder.position);
  }
  // Every reorder_every_builds-th build, the powder is renumbered along a Morton curve and
  // the list built again (kernels/spatial_order.hpp). The forces are recomputed next, so
  // they need no renumbering.
  bool reorder_due() const {
    const int every = config_.neighbors.reorder_every_builds;
    return every > 0 && neighbors_.builds() - builds_at_reorder_ >= every;
  }
  void renumber_in_space_order() {
    ordering_.order(exec_, state_.powder.position, neighbors_.grid().shape());
    const auto& p = state_.powder;
    const auto& r = state_.reaction;
    ordering_.gather(exec_, p.position, p.velocity, p.radius, p.mass, r.ignition_time, r.conversion, r.temperature,
                     hardest_hit_, original_id_);
    neighbors_.follow_renumbering(exec_, ordering_);
    neighbors_.build(exec_, p.position);
    builds_at_reorder_ = neighbors_.builds();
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
  void compute_forces() {
    compute_powder_forces(exec_, state_, neighbors_, model_);
    compute_ball_forces(exec_, state_, model_, ball_buffer_);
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
    fill(state_.powder, p.powder_position, [&](size_t) { return 0.5 * config_.powder.diameter; },
         [&](size_t) { return config_.powder.mass; });
    fill(state_.balls, p.ball_position, [&](size_t i) { return 0.5 * config_.balls[i].diameter; },
         [&](size_t i) { return config_.balls[i].mass; });
  }
  template <class View>
  static void copy_in(const std::vector<double>& in, const View& v) {
    if (in.size() != v.span()) throw std::invalid_argument("restore: the saved state does not match the config");
    auto host = Kokkos::create_mirror_view(v);
    std::copy(in.begin(), in.end(), host.data());
    Kokkos::deep_copy(v, host);
  }
  template <class View>
  static void copy_out(const View& v, std::vector<double>& out) {
    auto host = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), v);
    out.assign(host.data(), host.data() + host.span());
  }

  RunConfig config_;
  ExecSpace exec_;
  std::unique_ptr<VialMotion> motion_;
  ContactModel model_;
  ReactionModel reaction_model_;
  SystemState<memory_space> state_;
  NeighborList<memory_space> neighbors_;
  BallReductionBuffer<memory_space> ball_buffer_;
  ImpactRecorder<memory_space> impacts_;
  Kokkos::View<double*, memory_space> hardest_hit_;
  Kokkos::View<int*, memory_space> original_id_;  // the grain's own number, by current index
  SpaceOrdering<memory_space> ordering_;
  int builds_at_reorder_ = 0;
  long renumberings_ = 0;
  FrameTerms frame_now_;
  double dt_ = 0, time_ = 0;
  long step_ = 0;
  bool reaction_active_ = false, tracking_hits_ = false, fenced_ = false;
  bool powder_kick_pending_ = false;  // the last step left the powder's closing kick to the next
  StageTimes times_;
};

}  // namespace millfire
