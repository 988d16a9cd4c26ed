#pragma once
// The members of SimulationOn (engine/simulation_on.hpp), for the files that compile it on
// a backend (engine/simulation_on_<backend>.cpp) or in a form of their own (a test's).
#include <Kokkos_Core.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/contact_calibration.hpp"
#include "engine/divergence.hpp"
#include "engine/engine_state.hpp"
#include "engine/frame_terms.hpp"
#include "engine/settling.hpp"
#include "engine/simulation_on.hpp"
#include "engine/state_transfer.hpp"
#include "kernels/energy.hpp"
#include "kernels/health.hpp"
#include "kernels/spring_energy.hpp"
#include "model/grain_sizes.hpp"
#include "model/neighbor_reach.hpp"

namespace millfire {

template <class ExecSpace, class Form>
SimulationOn<ExecSpace, Form>::SimulationOn(const RunConfig& config, ExecSpace exec)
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
  if (config.reaction.start == IgnitionStart::hardest_hit)
    sys_.hardest_hit = Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", n);
  if (config.output.dissipation_interval > 0) {
    sys_.dissipation = DissipationTally<memory_space>(n, nb, dt_);
    sys_.frame_work = FrameWork<memory_space>(n, nb);
  }
  sys_.impacts = ImpactRecorder<memory_space>(nb, 4096, sys_.dissipation);
  if (config.thermal.enabled) {
    sys_.thermal = ThermalState<memory_space>(n, nb, thermal_model_from(config));
    const auto k = Kokkos::create_mirror_view(sys_.thermal.balls_conductivity);
    const auto c_p = Kokkos::create_mirror_view(sys_.thermal.balls_heat_capacity);
    for (int b = 0; b < nb; ++b) {
      const Material& m = config.materials.at(config.balls[b].material);
      k(b) = m.thermal_conductivity;
      c_p(b) = m.heat_capacity;
    }
    Kokkos::deep_copy(sys_.thermal.balls_conductivity, k);
    Kokkos::deep_copy(sys_.thermal.balls_heat_capacity, c_p);
  }
  frame_now_ = frame_terms(motion_->at(0));
  speed_limit_ = speed_limit_of(*motion_, config.vial);
  build_neighbors();
  prepare_rotation(exec_, sys_, dt_);
  compute_forces();
  start_frame_work_now();
}

template <class ExecSpace, class Form>
BackendInfo SimulationOn<ExecSpace, Form>::backend() const {
  return {ExecSpace::name(), exec_.concurrency(), device_bytes()};
}

template <class ExecSpace, class Form>
SettlingResult SimulationOn<ExecSpace, Form>::settle() {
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
  // The run's dissipation is the milling's: the settling's is not counted.
  Kokkos::deep_copy(exec_, sys_.dissipation.powder, 0.0);
  Kokkos::deep_copy(exec_, sys_.dissipation.balls, 0.0);
  Kokkos::deep_copy(exec_, sys_.dissipation.powder_frictional, 0.0);
  Kokkos::deep_copy(exec_, sys_.dissipation.balls_frictional, 0.0);
  restart_stress_events(exec_, sys_.dissipation.stress);
  frame_now_ = frame_terms(motion_->at(time_));
  compute_forces();
  start_frame_work_now();
  return r;
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::steps(long count) {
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

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::ignite(int particle) {
  auto ignition_time = Kokkos::subview(sys_.state.reaction.ignition_time, index_of(particle));
  Kokkos::deep_copy(exec_, ignition_time, time_);
  exec_.fence();
  reaction_active_ = true;
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::track_ball_hits(bool on) {
  if (on && sys_.hardest_hit.extent(0) != static_cast<size_t>(sys_.state.powder.size()))
    sys_.hardest_hit =
        Kokkos::View<double*, memory_space>("millfire::reaction::ball_hit_force", sys_.state.powder.size());
  if (on && !tracking_hits_) Kokkos::deep_copy(exec_, sys_.hardest_hit, 0.0);
  tracking_hits_ = on;
}

template <class ExecSpace, class Form>
int SimulationOn<ExecSpace, Form>::hardest_hit_particle() {
  const int k = sys_.hardest_hit.extent(0) ? strongest_hit(exec_, sys_.hardest_hit) : -1;
  if (k < 0) return -1;
  int id = 0;
  Kokkos::deep_copy(exec_, id, Kokkos::subview(original_id_, k));
  exec_.fence();
  return id;
}

template <class ExecSpace, class Form>
HostState SimulationOn<ExecSpace, Form>::copy_state(StateParts parts) const {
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
    want("balls.temperature", h.ball_temperature);
    want("vial.temperature", h.vial_temperature);
  }
  if (parts == StateParts::bodies_and_velocities) {
    want("powder.velocity", h.powder_velocity);
    want("balls.velocity", h.ball_velocity);
    want("powder.spin", h.powder_spin);
    want("balls.spin", h.ball_spin);
    want("powder.dissipated", h.powder_dissipated);
    want("balls.dissipated", h.ball_dissipated);
    want("powder.stress_events", h.powder_stress);
    want("stress.spectrum", h.stress_spectrum);
  }
  visit_state_fields(sys_, original_id_, to_host);
  return h;
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::start_from(const HostState& s, long step) {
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
  start_frame_work_now();
  exec_.fence();
}

template <class ExecSpace, class Form>
EngineCheckpoint SimulationOn<ExecSpace, Form>::checkpoint() const {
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

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::resume(const EngineCheckpoint& c) {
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

template <class ExecSpace, class Form>
std::vector<ImpactEvent> SimulationOn<ExecSpace, Form>::drain_impacts(long& lost) {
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

template <class ExecSpace, class Form>
DissipatedEnergy SimulationOn<ExecSpace, Form>::dissipated_energy() const {
  DissipatedEnergy e;
  if (!sys_.dissipation.on()) return e;
  const DissipationTotals t = dissipation_totals(exec_, sys_.dissipation);
  e.accounted = true;
  e.grain_grain = t.grains[static_cast<int>(GrainPartner::grain)];
  e.grain_vial = t.grains[static_cast<int>(GrainPartner::vial)];
  e.grain_ball = t.grains[static_cast<int>(GrainPartner::ball)];
  e.ball_vial = t.balls[static_cast<int>(BallPartner::vial)];
  e.ball_ball = t.balls[static_cast<int>(BallPartner::ball)];
  e.ball_grain = t.balls[static_cast<int>(BallPartner::grain)];
  // The grains' frictional tables hold whole contacts; a ball holds its half of each.
  e.particle_particle_frictional = t.grains_frictional[static_cast<int>(GrainPartner::grain)];
  e.particle_vial_frictional = t.grains_frictional[static_cast<int>(GrainPartner::vial)];
  e.ball_particle_frictional = t.grains_frictional[static_cast<int>(GrainPartner::ball)];
  e.ball_vial_frictional = 2 * t.balls_frictional[static_cast<int>(BallFrictionalPartner::vial)];
  e.ball_ball_frictional = t.balls_frictional[static_cast<int>(BallFrictionalPartner::ball)];
  if (sys_.deferred_kick.pending) throw std::logic_error("dissipated_energy: the state is not whole between steps");
  e.frame_work = frame_work_total(exec_, sys_.state, sys_.frame_work, kick_drift_terms(frame_now_, dt_));
  // Summed on one thread where the space allows: the same bits whatever the threads.
  on_one_thread_if_host([&](const auto& exec) {
    const EnergyTally now = energy(exec, sys_.state, sys_.neighbors, sys_.model, frame_now_.gravity);
    e.kinetic = now.kinetic;
    e.elastic = now.elastic + tangential_spring_energy(exec, sys_.state, sys_.neighbors, sys_.model, sys_.history);
  });
  return e;
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::start_frame_work_now() {
  start_frame_work(exec_, sys_.state, sys_.frame_work, kick_drift_terms(frame_now_, dt_));
}

template <class ExecSpace, class Form>
std::pair<int, double> SimulationOn<ExecSpace, Form>::most_dosed_grain(double named_from) const {
  const MostDosed m = most_dosed(exec_, sys_.dissipation, named_from);
  if (m.index < 0) return {-1, m.dose};
  int id = 0;
  Kokkos::deep_copy(exec_, id, Kokkos::subview(original_id_, m.index));
  exec_.fence();
  return {id, m.dose};
}

template <class ExecSpace, class Form>
StageTimes SimulationOn<ExecSpace, Form>::stage_times() const {
  StageTimes t = times_;
  t.neighbor_builds = sys_.neighbors.builds();
  t.fenced = fenced_;
  t.governed_steps = governor_.steps();
  t.steps_on_one_thread = governor_.steps_on_one_thread();
  return t;
}

template <class ExecSpace, class Form>
size_t SimulationOn<ExecSpace, Form>::device_bytes() const {
  FieldBytes fields;
  visit_state_fields(sys_, original_id_, fields);
  return fields.bytes + sys_.neighbors.device_bytes() + ordering_.device_bytes() + sys_.history.layout_bytes() +
         view_bytes(sys_.ball_buffer.partial, sys_.impacts.events, sys_.impacts.event_count);
}

template <class ExecSpace, class Form>
template <class Step>
void SimulationOn<ExecSpace, Form>::on_chosen_team(Step&& step) {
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

template <class ExecSpace, class Form>
template <class F>
void SimulationOn<ExecSpace, Form>::on_one_thread_if_host(F&& f) const {
  if constexpr (can_run_on_one_thread<ExecSpace>)
    f(Kokkos::Serial());
  else
    f(exec_);
}

template <class ExecSpace, class Form>
template <class F>
void SimulationOn<ExecSpace, Form>::with_team(F&& f) {
  if constexpr (can_run_on_one_thread<ExecSpace>) {
    if (host_threads_ == HostThreads::adaptive && governor_.team() == HostTeam::one_thread) return f(Kokkos::Serial());
  }
  f(exec_);
}

template <class ExecSpace, class Form>
template <class Exec>
void SimulationOn<ExecSpace, Form>::one_step(const Exec& exec, bool defer_powder_kick) {
  const FrameTerms next = frame_terms(motion_->at(time_ + dt_));
  EndOfStep end;
  end.time = (step_ + 1) * dt_;
  end.reaction = reaction_active_;
  end.model = reaction_model_;
  end.vial = sys_.model.vial;
  end.powder_kick = !defer_powder_kick;
  end.track_hits = tracking_hits_;
  end.spread_ignition = reaction_active_ && (step_ + 1) % config_.reaction.check_interval_steps == 0;
  end.heat = config_.thermal.enabled;
  advance(exec, frame_now_, next, end);
  frame_now_ = next;
  ++step_;
  time_ = end.time;
  ++times_.steps;
}

template <class ExecSpace, class Form>
template <class Exec>
void SimulationOn<ExecSpace, Form>::advance(const Exec& exec, const FrameTerms& now, const FrameTerms& next,
                                            const EndOfStep& end) {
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

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::build_neighbors() {
  if (config_.neighbors.reorder_every_builds > 0)
    renumber_in_space_order(exec_);
  else
    sys_.neighbors.build(exec_, sys_.state.powder.position);
}

template <class ExecSpace, class Form>
bool SimulationOn<ExecSpace, Form>::reorder_due() const {
  const int every = config_.neighbors.reorder_every_builds;
  return every > 0 && sys_.neighbors.builds() - builds_at_reorder_ >= every;
}

template <class ExecSpace, class Form>
template <class Exec>
void SimulationOn<ExecSpace, Form>::renumber_in_space_order(const Exec& exec) {
  ordering_.order(exec, sys_.state.powder.position, sys_.neighbors.grid().shape());
  visit_state_fields(sys_, original_id_, FieldsFollowRenumbering<Exec, SpaceOrdering<memory_space>>{exec, ordering_});
  sys_.neighbors.follow_renumbering(exec, ordering_);
  sys_.neighbors.build(exec, sys_.state.powder.position);
  if (sys_.history.on) sys_.history.follow_renumbering(exec, sys_.neighbors.rows(), ordering_.last_order());
  builds_at_reorder_ = sys_.neighbors.builds();
  ++renumberings_;
}

template <class ExecSpace, class Form>
template <class Self, class Visitor>
void SimulationOn<ExecSpace, Form>::visit_counters(Self& self, Visitor&& visitor) {
  visitor("builds_at_reorder", self.builds_at_reorder_);
  visitor("renumberings", self.renumberings_);
  visitor("steps_since_health", self.steps_since_health_);
  visitor("timed_steps", self.times_.steps);
  visitor("reaction_active", self.reaction_active_);
  visitor("tracking_hits", self.tracking_hits_);
}

template <class ExecSpace, class Form>
template <class View>
void SimulationOn<ExecSpace, Form>::start_spins(const std::vector<double>& spin, const View& v, const char* name,
                                                const std::string& context) {
  if (spin.empty())
    Kokkos::deep_copy(exec_, v, 0.0);
  else
    copy_from_host(spin, v, name, context);
}

template <class ExecSpace, class Form>
int SimulationOn<ExecSpace, Form>::index_of(int particle) const {
  const auto id = Kokkos::create_mirror_view_and_copy(Kokkos::HostSpace(), original_id_);
  for (size_t k = 0; k < id.extent(0); ++k)
    if (id(k) == particle) return static_cast<int>(k);
  throw std::out_of_range("ignite: no grain " + std::to_string(particle));
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::check_health() {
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

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::stage_done(Kokkos::Timer& timer, double& bucket) {
  if (!fenced_) return;
  exec_.fence();
  bucket += timer.seconds();
  timer.reset();
}

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::upload_placement(const Placement& p) {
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

template <class ExecSpace, class Form>
void SimulationOn<ExecSpace, Form>::compute_forces() {
  millfire::compute_forces(exec_, sys_);
}

}  // namespace millfire
