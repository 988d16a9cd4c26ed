#include "run/run_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "io/kill_point.hpp"
#include "io/vtp_writer.hpp"
#include "measure/impact_partner.hpp"
#include "measure/impact_spectrum.hpp"
#include "measure/steady_doses.hpp"
#include "measure/steady_flow.hpp"
#include "measure/stress_figures.hpp"
#include "measure/stroke_axis.hpp"
#include "model/config.hpp"
#include "run/checkpoint.hpp"
#include "run/observers.hpp"

namespace millfire {
namespace {
struct Stopwatch {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  double seconds() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }
  void reset() { start = std::chrono::steady_clock::now(); }
};
}  // namespace

namespace fs = std::filesystem;

namespace {
long steps_of(double interval, double dt) { return std::max(1L, static_cast<long>(std::llround(interval / dt))); }
}  // namespace

RunOutputs::RunOutputs(const RunConfig& config, const RunOptions& options, const Simulation& sim)
    : config_(config), options_(options), writing_(!options.out_dir.empty()), stroke_(stroke_axis(sim.motion())) {
  const double dt = config.run.time_step;
  trajectory_every_ = steps_of(config.output.trajectory_interval, dt);
  snapshot_every_ = config.output.snapshot_interval > 0 ? steps_of(config.output.snapshot_interval, dt) : 0;
  dissipation_every_ = config.output.dissipation_interval > 0 ? steps_of(config.output.dissipation_interval, dt) : 0;
  if (options.start_engine && options.start_dissipation) dissipation_series_ = *options.start_dissipation;
  if (!writing_) {
    // Without a run directory (a sweep's runs) the steady flow is still measured: the impact
    // means start there, and the sweep reports its time.
    observers_.push_back(std::make_unique<SteadyFlow>(SteadyFlowParams{}, config.vial.length, sim.motion().period()));
    if (config.output.dissipation_interval > 0 && config.powder.count > 0)
      observers_.push_back(std::make_unique<SteadyFlowDoses>(config.output.steady_state_start));
    return;
  }
  // Everything goes to the run's own staging, which replaces the run directory at the end;
  // a resumed run takes over the unfinished run's files as its staging.
  if (options.resume) {
    directory_ = std::make_unique<StagedDirectory>(options.out_dir, options.resume->directory);
    options_.out_dir = directory_->path();
    // The run is unfinished again: a summary of where it stopped does not stay beside it.
    for (const char* name : {"summary.json", "summary.txt"}) fs::remove(options_.out_dir / name);
    observers_ = make_observers(config, sim.motion(), options_.out_dir, options.render);
    load_state(options.resume->checkpoint.outputs);
    return;
  }
  directory_ = std::make_unique<StagedDirectory>(options.out_dir);
  options_.out_dir = directory_->path();
  if (snapshot_every_) fs::create_directories(options_.out_dir / "snapshots");
  write_file_atomically(options_.out_dir / "config.resolved.toml", resolved_config_toml(config));
  trajectory_ = std::make_unique<AtomicFile>(options_.out_dir / "trajectory.csv");
  std::string header = "time_s,vial_x_m,vial_y_m,vial_z_m,vial_stroke_position_m,vial_axial_velocity_m_per_s";
  for (size_t b = 0; b < config.balls.size(); ++b)
    header +=
        fmt::format(",ball{0}_x_m,ball{0}_y_m,ball{0}_z_m,ball{0}_vx_m_per_s,ball{0}_vy_m_per_s,ball{0}_vz_m_per_s", b);
  trajectory_->write(header + "\n");
  impacts_ = std::make_unique<AtomicFile>(options_.out_dir / "impacts.csv");
  impacts_->write(
      "time_in_s,time_out_s,ball,partner,normal_speed_in_m_per_s,normal_speed_out_m_per_s,restitution,dissipated_J,"
      "tangential_dissipated_J,powder_dissipated_J,trapped_grains,class\n");
  if (dissipation_every_) {
    dissipation_ = std::make_unique<AtomicFile>(options_.out_dir / "dissipation.csv");
    dissipation_->write(DissipationSeries::csv_header() + dissipation_series_.csv_rows());
  }
  observers_ = make_observers(config, sim.motion(), options_.out_dir, options.render);
}

RunOutputs::~RunOutputs() = default;

SteadyFlowAnalysis RunOutputs::steady_flow() const {
  for (const auto& o : observers_)
    if (const auto* flow = dynamic_cast<const SteadyFlow*>(o.get())) return flow->analysis();
  return {};
}

const SteadyFlowDoses* RunOutputs::steady_flow_doses() const {
  for (const auto& o : observers_)
    if (const auto* doses = dynamic_cast<const SteadyFlowDoses*>(o.get())) return doses;
  return nullptr;
}

void RunOutputs::begin(Simulation& sim) {
  if (dissipation_every_) {
    sample_final_dissipation(sim);  // unless a continued run's samples end here
    next_dissipation_ = sim.step_index() + dissipation_every_;
  }
  if (!writing_) {
    notify_observers(sim);
    return;
  }
  write_trajectory_row(sim);
  next_trajectory_ = trajectory_every_;
  notify_observers(sim);
  if (snapshot_every_) {
    write_snapshot(sim);
    next_snapshot_ = snapshot_every_;
  }
  next_drain_ = drain_every_;
}

long RunOutputs::steps_until_due(const Simulation& sim) const {
  const long k = sim.step_index();
  long next = next_drain_;
  if (dissipation_every_) next = std::min(next, next_dissipation_);
  if (writing_) {
    next = std::min(next, next_trajectory_);
    if (snapshot_every_) next = std::min(next, next_snapshot_);
  }
  const double dt = config_.run.time_step;
  for (const auto& o : observers_) {
    const double t = o->next_time();
    if (std::isfinite(t)) next = std::min(next, std::max(k + 1, static_cast<long>(std::ceil(t / dt - 1e-9))));
  }
  return std::max(1L, next - k);
}

void RunOutputs::after_steps(Simulation& sim, std::vector<ImpactEvent>& impacts) {
  const Stopwatch timer;
  const long k = sim.step_index();
  if (k >= next_drain_) {
    take_impacts(sim, impacts);
    next_drain_ = k + drain_every_;
  }
  if (dissipation_every_ && k >= next_dissipation_) {
    sample_dissipation(sim);
    next_dissipation_ = k + dissipation_every_;
  }
  if (!writing_) {
    notify_observers(sim);
    return;
  }
  if (k >= next_trajectory_) {
    write_trajectory_row(sim);
    next_trajectory_ = k + trajectory_every_;
  }
  if (snapshot_every_ && k >= next_snapshot_) {
    write_snapshot(sim);
    next_snapshot_ = k + snapshot_every_;
  }
  output_seconds_ += timer.seconds();
  notify_observers(sim);
}

void RunOutputs::take_impacts(Simulation& sim, std::vector<ImpactEvent>& impacts) {
  long lost = 0;
  auto fresh = sim.drain_impacts(lost);
  impacts_lost_ += lost;
  for (; classified_ < impacts.size(); ++classified_) classifier_.next(impacts[classified_]);
  for (const auto& e : fresh) {
    const ImpactClass c = classifier_.next(e);
    ++classified_;
    if (writing_)
      impacts_->write(fmt::format(
          "{:.7f},{:.7f},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{}\n", e.time_in, e.time_out, e.ball,
          impact_partner_name(e), e.normal_speed_in, e.normal_speed_out,
          e.normal_speed_in > 0 ? e.normal_speed_out / e.normal_speed_in : 0.0, e.dissipated, e.tangential_dissipated,
          e.powder_dissipated, e.trapped_grains >= 0 ? std::to_string(e.trapped_grains) : "nan", impact_class_name(c)));
  }
  impacts.insert(impacts.end(), fresh.begin(), fresh.end());
}

void RunOutputs::notify_observers(const Simulation& sim) {
  bool due = false;
  bool doses = false;
  for (const auto& o : observers_)
    if (o->next_time() <= sim.time() + 1e-12) due = true, doses = doses || o->needs_doses();
  if (!due) return;
  Stopwatch timer;
  // One copy for every observer due now.
  const HostState state = sim.copy_state(doses ? StateParts::bodies_and_velocities : StateParts::bodies);
  const RigidKinematics vial = sim.motion().at(sim.time());
  output_seconds_ += timer.seconds();
  for (const auto& o : observers_)
    if (o->next_time() <= sim.time() + 1e-12) {
      timer.reset();
      o->observe(state, vial);
      (o->renders() ? render_seconds_ : output_seconds_) += timer.seconds();
    }
}

void RunOutputs::write_trajectory_row(const Simulation& sim) {
  const RigidKinematics vial = sim.motion().at(sim.time());
  const HostState balls = sim.copy_state(StateParts::balls);
  const std::vector<double>&r = balls.ball_position, &v = balls.ball_velocity;
  std::string row =
      fmt::format("{:.7f},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}", sim.time(), vial.position.x(), vial.position.y(),
                  vial.position.z(), stroke_.stroke_position(vial), vial.axial_velocity());
  for (size_t b = 0; b < r.size() / 3; ++b)
    row += fmt::format(",{:.7g},{:.7g},{:.7g},{:.7g},{:.7g},{:.7g}", r[3 * b], r[3 * b + 1], r[3 * b + 2], v[3 * b],
                       v[3 * b + 1], v[3 * b + 2]);
  trajectory_->write(row + "\n");
}

void RunOutputs::sample_dissipation(const Simulation& sim) {
  const std::string row = dissipation_series_.add(sim.time(), sim.dissipated_energy());
  if (dissipation_) dissipation_->write(row);
}

void RunOutputs::sample_final_dissipation(const Simulation& sim) {
  if (dissipation_every_ && (dissipation_series_.empty() || dissipation_series_.last_time() < sim.time()))
    sample_dissipation(sim);
}

void RunOutputs::write_snapshot(const Simulation& sim) {
  const std::string name = fmt::format("snapshot_{:06d}.vtp", snapshots_.size());
  write_vtp_snapshot(options_.out_dir / "snapshots" / name, sim.copy_state(StateParts::bodies_and_velocities));
  snapshots_.emplace_back(sim.time(), "snapshots/" + name);
}

void RunOutputs::write_reaction_table(const Simulation& sim, const HostState& s, double end_time) {
  const auto& r = config_.reaction;
  const std::vector<double> times = reaction_sample_times(config_, end_time);
  const auto reacting = ignited_by(s.ignition_time, times);
  AtomicFile f(options_.out_dir / "reaction.csv");
  f.write("time_s,reacting,new_ignitions,mean_temperature_K,vial_stroke_position_m,vial_axial_velocity_m_per_s\n");
  const double T0 = r.initial_temperature, dT = r.maximum_temperature - r.initial_temperature;
  const double n = std::max<size_t>(1, s.ignition_time.size());
  for (size_t row = 0; row < times.size(); ++row) {
    const double t = times[row];
    double sum = 0;  // mean temperature, from Eq. (2) and the ignition times (exact, no per-step copy)
    for (double ti : s.ignition_time)
      if (ti >= 0 && ti <= t + 1e-12)
        sum += dT * (1 - std::exp(-r.rate_constant * std::pow((t - ti) / r.time_unit, r.avrami_exponent)));
    const RigidKinematics vial = sim.motion().at(t);
    f.write(fmt::format("{:.7f},{},{},{:.6g},{:.7g},{:.7g}\n", t, reacting[row],
                        reacting[row] - (row ? reacting[row - 1] : 0), T0 + sum / n, stroke_.stroke_position(vial),
                        vial.axial_velocity()));
  }
  f.commit();
}

bool RunOutputs::can_checkpoint() const {
  if (!writing_) return false;
  for (const auto& o : observers_)
    if (!o->can_save()) return false;
  return true;
}

std::string RunOutputs::saved_state() {
  ArchiveWriter out;
  out.put(trajectory_->length());
  out.put(impacts_->length());
  out.put(dissipation_ ? dissipation_->length() : std::uintmax_t{0});
  out.put(next_trajectory_), out.put(next_snapshot_), out.put(next_drain_), out.put(impacts_lost_);
  out.put(next_dissipation_);
  dissipation_series_.save(out);
  out.put(render_seconds_), out.put(output_seconds_);
  std::vector<double> times;
  std::vector<std::string> names;
  for (const auto& [t, name] : snapshots_) times.push_back(t), names.push_back(name);
  out.put(times), out.put(names);
  out.put(static_cast<long>(observers_.size()));
  for (const auto& o : observers_) o->save(out);
  return out.bytes();
}

void RunOutputs::load_state(const std::string& record) {
  ArchiveReader in(record);
  const auto trajectory_length = in.get<std::uintmax_t>();
  const auto impacts_length = in.get<std::uintmax_t>();
  const auto dissipation_length = in.get<std::uintmax_t>();
  trajectory_ = std::make_unique<AtomicFile>(options_.out_dir / "trajectory.csv", trajectory_length);
  impacts_ = std::make_unique<AtomicFile>(options_.out_dir / "impacts.csv", impacts_length);
  if (dissipation_every_)
    dissipation_ = std::make_unique<AtomicFile>(options_.out_dir / "dissipation.csv", dissipation_length);
  in.get(next_trajectory_), in.get(next_snapshot_), in.get(next_drain_), in.get(impacts_lost_);
  in.get(next_dissipation_);
  dissipation_series_.load(in);
  in.get(render_seconds_), in.get(output_seconds_);
  std::vector<double> times;
  std::vector<std::string> names;
  in.get(times), in.get(names);
  if (times.size() != names.size()) throw ArchiveCorrupt("the snapshot list is damaged");
  for (size_t k = 0; k < times.size(); ++k) snapshots_.emplace_back(times[k], names[k]);
  // Snapshots written after the checkpoint are written again; none of them may linger.
  if (snapshot_every_ && fs::is_directory(options_.out_dir / "snapshots")) {
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(options_.out_dir / "snapshots"))
      if (std::none_of(names.begin(), names.end(),
                       [&](const std::string& n) { return fs::path(n).filename() == e.path().filename(); }))
        stale.push_back(e.path());
    for (const auto& p : stale) fs::remove(p);
  }
  if (in.get<long>() != static_cast<long>(observers_.size()))
    throw CheckpointRefused("the checkpoint's observers are not the config's (footage on one side only?)");
  for (const auto& o : observers_) o->load(in);
  if (!in.at_end()) throw ArchiveCorrupt("the outputs' record is longer than expected");
}

void RunOutputs::write_checkpoint(const std::string& bytes) {
  write_file_atomically(options_.out_dir / checkpoint_file_name, bytes);
}

void RunOutputs::abandon(const RunSummary& summary) {
  if (!writing_) return;
  write_file_atomically(options_.out_dir / "summary.txt", summary_text(config_, summary));
  write_file_atomically(options_.out_dir / "summary.json", summary_json(config_, summary));
  kill_point("finish:summary-written");
  directory_->commit();
}

void RunOutputs::write_impact_spectrum(const std::vector<ImpactEvent>& impacts, const RunSummary& summary) {
  if (!writing_ || !summary.dissipation_accounted) return;
  write_file_atomically(
      options_.out_dir / "impact_spectrum.csv",
      impact_spectrum_csv(impact_spectrum(impacts, summary.impacts_from, config_.output.impact_speed_threshold)));
}

void RunOutputs::write_stress_spectrum(const HostState& tallies, const RunSummary& summary) {
  if (!writing_ || !summary.dissipation_accounted) return;
  const SteadyFlowDoses* start = steady_flow_doses();
  const bool from_start = start && start->spans_to(summary.end_time);  // as run.cpp's measure takes the span
  write_file_atomically(options_.out_dir / "stress_spectrum.csv",
                        stress_spectrum_csv(stress_spectrum(
                            from_start ? start->stress_spectrum() : std::vector<double>{}, tallies.stress_spectrum)));
}

void RunOutputs::finish(Simulation& sim, const HostState& final_state, RunSummary& summary) {
  if (!writing_) return;
  kill_point("finish:begin");
  if (snapshot_every_ && (snapshots_.empty() || snapshots_.back().first < sim.time())) write_snapshot(sim);
  trajectory_->commit();
  impacts_->commit();
  if (dissipation_) dissipation_->commit();
  if (snapshot_every_) write_pvd_collection(options_.out_dir / "snapshots.pvd", snapshots_);
  if (config_.reaction.enabled && summary.reaction.first_ignition >= 0) {
    write_reaction_table(sim, final_state, summary.end_time);
    std::string rev = "reversal_time_s\n";
    for (double t : summary.reversals) rev += fmt::format("{:.7f}\n", t);
    write_file_atomically(options_.out_dir / "reversals.csv", rev);
  }
  for (const auto& o : observers_) {
    const Stopwatch timer;
    o->finish(options_.out_dir);
    (o->renders() ? render_seconds_ : output_seconds_) += timer.seconds();
  }
  summary.stages.measurement = output_seconds_;
  summary.stages.render = render_seconds_;
  write_file_atomically(options_.out_dir / "summary.txt", summary_text(config_, summary));
  write_file_atomically(options_.out_dir / "summary.json", summary_json(config_, summary));  // last: "complete"
  kill_point("finish:summary-written");
  if (summary.complete) std::filesystem::remove(options_.out_dir / checkpoint_file_name);  // nothing to resume
  kill_point("finish:checkpoint-removed");
  directory_->commit();
}

}  // namespace millfire
