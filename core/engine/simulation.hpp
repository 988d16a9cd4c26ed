#pragma once
// The simulation as the orchestration sees it: one step of the model on a backend chosen
// at run time. The implementation (simulation_impl.hpp) is a template on the Kokkos
// execution space, instantiated for every backend compiled in.
#include <memory>
#include <string>
#include <vector>

#include "kernels/impact_event.hpp"
#include "model/host_state.hpp"
#include "model/parameters.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

// Where a step's time goes, in seconds of wall time (fenced per stage).
struct StageTimes {
  double integration = 0, neighbors = 0, forces = 0, reaction = 0;
  double measurement = 0, render = 0;  // the run's outputs and its footage (filled in by the run)
  bool fenced = false;                 // the step's stages timed apart (a fence after each)
  long steps = 0, neighbor_builds = 0;
};

struct SettlingResult {
  long steps = 0;
  double settling_time = 0;   // s of simulated settling
  double kinetic_energy_per_body = 0;
  bool converged = false;
};

class Simulation {
 public:
  virtual ~Simulation() = default;

  // Stepping.
  virtual SettlingResult settle() = 0;  // vial at rest until the kinetic energy is small
  virtual void step() = 0;              // t -> t + dt
  virtual void steps(long count) = 0;
  virtual double time() const = 0;
  virtual long step_index() const = 0;
  virtual const VialMotion& motion() const = 0;

  // The reaction's start (core/run/ignition_schedule.hpp).
  virtual void ignite(int particle) = 0;             // at the current time
  virtual void track_ball_hits(bool on) = 0;        // max ball-particle force per particle
  virtual int hardest_hit_particle() = 0;           // -1 if none was hit while tracking

  // Copies out, and a restart from one.
  virtual HostState host_state(bool with_velocities = false) const = 0;
  virtual void ball_state(std::vector<double>& position, std::vector<double>& velocity) const = 0;  // xyz interleaved
  virtual std::vector<ImpactEvent> drain_impacts(long& lost) = 0;
  // Continues from a state saved by host_state(true) at step `step` (the reaction state,
  // impact contacts and neighbour list start afresh).
  virtual void restore(const HostState& state, long step) = 0;

  // The backend and what the steps cost.
  virtual std::string backend() const = 0;
  virtual int concurrency() const = 0;
  virtual StageTimes stage_times() const = 0;
  virtual void set_stage_timing(bool fenced) = 0;   // fence after each stage to attribute time
  virtual size_t device_bytes() const = 0;          // memory held in Views
};

// "serial" | "openmp" | "cuda" (those compiled in); empty = the fastest available.
std::unique_ptr<Simulation> make_simulation(const RunConfig& config, const std::string& backend);

// Backends compiled into this binary, fastest first.
std::vector<std::string> available_backends();

}  // namespace millfire
