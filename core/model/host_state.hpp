#pragma once
// A host copy of the state, for output and observers (no Kokkos: host code includes it).
#include <vector>

namespace millfire {

// The bodies' state in the grains' own numbering: a copy out of the engine, or a start
// for one (Simulation::start_from).
struct HostState {
  double time = 0;
  std::vector<double> powder_position, powder_velocity, powder_radius;  // xyz interleaved, vial frame
  std::vector<double> ignition_time, temperature;
  std::vector<double> ball_position, ball_velocity, ball_radius;
  std::vector<double> ball_temperature;        // K, with the heat on (else empty)
  std::vector<double> vial_temperature;        // with the heat on: the vial's conducted rise and its temperature, K
  std::vector<double> powder_spin, ball_spin;  // xyz interleaved, rad/s; with friction only
  // Each body's shares of the energy its contacts dissipated since the run began, J, three
  // per body (a grain's with grains, the vial, balls; a ball's with the vial, balls,
  // grains: kernels/dissipation.hpp); empty where not accounted.
  std::vector<double> powder_dissipated, ball_dissipated;
  // The grains' closed stress events since the run began, two per grain (the events, their
  // stress energies summed, J), and their spectrum, two per bin (the events, the energy in
  // units of the bin's: kernels/stress_events.hpp); empty where not accounted.
  std::vector<double> powder_stress, stress_spectrum;
};

// The energy the contacts dissipated since the run began (settling excluded), J: the sums
// of the bodies' shares, each contact's energy half on each of its bodies, a wall's half on
// the vial.
struct DissipatedEnergy {
  bool accounted = false;
  double grain_grain = 0, grain_vial = 0, grain_ball = 0;  // the grains' shares, by partner
  double ball_vial = 0, ball_ball = 0, ball_grain = 0;     // the balls' shares, by partner
  // The work the vial's motion did on the charge over the same span (gravity's and the
  // frame's fictitious forces' in the vial frame: kernels/frame_work.hpp), J.
  double frame_work = 0;
  // The mechanical energy at the same time, J: kinetic (translation and spin, vial frame) and
  // elastic (the normal and tangential springs and the cohesion; not the EPSD rolling
  // springs'), so that frame work - dissipated is their change, to the integrator's error.
  double kinetic = 0, elastic = 0;
  // The frictional part (tangential and rolling) of each pair type's dissipation, J (zero
  // without friction): both bodies' shares.
  double particle_particle_frictional = 0, particle_vial_frictional = 0, ball_particle_frictional = 0;
  double ball_vial_frictional = 0, ball_ball_frictional = 0;
  // By pair type, both bodies' shares.
  double particle_particle() const { return grain_grain; }
  double particle_vial() const { return 2 * grain_vial; }
  double ball_particle() const { return grain_ball + ball_grain; }
  double ball_vial_pairs() const { return 2 * ball_vial; }
  double ball_ball_pairs() const { return ball_ball; }
  double total() const {
    return particle_particle() + particle_vial() + ball_particle() + ball_vial_pairs() + ball_ball_pairs();
  }
  double powder() const { return grain_grain + grain_vial + grain_ball; }  // the grains' shares: their dose
  double balls() const { return ball_vial + ball_ball + ball_grain; }
  double vial() const { return grain_vial + ball_vial; }
};

}  // namespace millfire
