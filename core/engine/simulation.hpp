#pragma once
// The simulation as the orchestration sees it: one step of the model on a backend chosen
// at run time. The implementation (engine/simulation_on.hpp) is a template on the Kokkos
// execution space, compiled once for every backend compiled in.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "engine/engine_checkpoint.hpp"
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
  // The OpenMP backend's steps that its thread governor timed, settling included, and those
  // of them that it ran on one thread (engine/thread_governor.hpp); 0 and 0 elsewhere.
  long governed_steps = 0, steps_on_one_thread = 0;
};

// How the OpenMP backend uses its threads. `adaptive`: on every step all of them, except
// while one thread measures faster (another process takes cores, and the team waits for it
// at every barrier); the steps then run through the Serial backend, which gives the same
// bits. `fixed`: all of them on every step. The other backends have one way.
enum class HostThreads { adaptive, fixed };

struct SettlingResult {
  long steps = 0;
  double settling_time = 0;  // s of simulated settling
  double kinetic_energy_per_body = 0;
  bool converged = false;
};

// Which parts of the state a copy to the host holds (the grains' arrays are what costs).
enum class StateParts {
  bodies,                 // positions and radii of grains and balls, the grains' ignition times and temperatures
  bodies_and_velocities,  // and every velocity and spin (what start_from() takes), and each body's dissipation
  balls,                  // the balls' positions and velocities only
};

// The backend a simulation runs on.
struct BackendInfo {
  std::string name;         // Kokkos' name of the execution space
  int concurrency = 0;      // threads, or a GPU's concurrent work items
  size_t device_bytes = 0;  // memory held in Views
};

// The engine's boundary: no Kokkos type crosses it, only the plain host structs above and
// in model/host_state.hpp and kernels/impact_event.hpp.
class Simulation {
 public:
  virtual ~Simulation() = default;

  // Stepping.
  virtual SettlingResult settle() = 0;  // vial at rest until the kinetic energy is small
  virtual void steps(long count) = 0;   // t -> t + count dt
  void step() { steps(1); }
  virtual double time() const = 0;
  virtual long step_index() const = 0;
  virtual const VialMotion& motion() const = 0;

  // The reaction's start (run/ignition_schedule.hpp).
  virtual void ignite(int particle) = 0;      // at the current time
  virtual void track_ball_hits(bool on) = 0;  // max ball-particle force per particle
  virtual int hardest_hit_particle() = 0;     // -1 if none was hit while tracking

  // Copies out, in the grains' own numbering, and a restart from one.
  virtual HostState copy_state(StateParts parts = StateParts::bodies) const = 0;
  virtual std::vector<ImpactEvent> drain_impacts(long& lost) = 0;  // the impacts closed since the last drain
  // The contacts' dissipated energy so far (output.dissipation_interval_ms > 0; else not
  // accounted): the same bits on every backend.
  virtual DissipatedEnergy dissipated_energy() const = 0;
  // The grain (its own number) of the largest dose so far and that dose, J; -1 where not
  // accounted, or where the dose is below `named_from` (reaction.start = "dose":
  // run/ignition_schedule.hpp; the grain costs a second pass over the doses).
  virtual std::pair<int, double> most_dosed_grain(double named_from = 0) const = 0;
  // Whether some grain has been ignited.
  virtual bool reaction_started() const = 0;
  // A new start at step `step` from the bodies' positions and velocities and, with
  // friction, their spins (at rest where `state` has none), as copied with
  // StateParts::bodies_and_velocities or made by hand. Every contact's spring starts
  // released and the neighbour list is built afresh; the radii, masses, reaction and
  // impact state stay as the engine has them (a new engine's: as placed, unburnt, no
  // contact open). To continue a run bit for bit, resume() its checkpoint.
  virtual void start_from(const HostState& state, long step) = 0;
  // The whole state between two steps (the impacts drained first), and a continuation from
  // it that takes the same steps as the run it came from; only on the same backend are
  // those steps the same bits.
  virtual EngineCheckpoint checkpoint() const = 0;
  virtual void resume(const EngineCheckpoint& state) = 0;

  // The backend and what the steps cost.
  virtual BackendInfo backend() const = 0;
  virtual StageTimes stage_times() const = 0;
  virtual void set_stage_timing(bool fenced) = 0;          // fence after each stage to attribute time
  virtual void set_host_threads(HostThreads threads) = 0;  // adaptive unless set
};

// "serial" | "openmp" | "cuda" (those compiled in); empty = the fastest available.
std::unique_ptr<Simulation> make_simulation(const RunConfig& config, const std::string& backend);

// Backends compiled into this binary, fastest first.
std::vector<std::string> available_backends();

}  // namespace millfire
