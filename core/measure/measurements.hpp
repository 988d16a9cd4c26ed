#pragma once
// What a run measures (docs/model.md section 8), computed on the host from the rare events and
// the final ignition times: nothing here touches the step path.
#include <cmath>
#include <vector>

#include "kernels/impact_event.hpp"
#include "measure/impact_classes.hpp"
#include "model/parameters.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

// The balls' impacts on the vial (the paper's impacts), and apart from them those between
// two balls.
struct ImpactStatistics {
  long impacts = 0;  // counted ones on a wall: t_in >= from_time, speed >= speed_threshold
  double mean_speed = 0, mean_restitution = 0;
  double speed_spread = 0, restitution_spread = 0;  // standard deviations
  long side_impacts = 0, base_impacts = 0;
  long ball_ball_impacts = 0;       // counted ones between two balls
  double ball_ball_mean_speed = 0;  // their mean relative normal speed before the touch, m/s
  // The counted impacts' mean dissipated energy and that of the ball's contacts with grains
  // meanwhile, J (NaN: not accounted, or no impact).
  double mean_dissipated = NAN, mean_powder_dissipated = NAN;
  double mean_tangential_dissipated = NAN;  // the part of mean_dissipated that friction took
  double mean_trapped_grains = NAN;         // the grains an impact trapped, on average (NaN: not accounted)
  ImpactClassTable classes;                 // the same impacts, and those between balls, by class
};
// Over the impacts that open at or after `from_time` (the steady flow's start) at
// `speed_threshold` or faster (between balls: relative speed).
ImpactStatistics impact_statistics(const std::vector<ImpactEvent>& events, double from_time, double speed_threshold);

// Times at which the vial's axial velocity changes sign, in [begin, end].
std::vector<double> vial_reversals(const VialMotion& motion, double begin, double end, double resolution);

struct ReactionFigures {
  int particles = 0, ignited = 0;
  double first_ignition = -1;               // s
  double time_to_50 = -1, time_to_95 = -1;  // s after the first ignition (-1: not reached)
  double cycles_to_95 = -1;                 // time_to_95 * frequency
};
ReactionFigures reaction_figures(const std::vector<double>& ignition_time, double frequency);

// How evenly the powder is milled: the grains' doses (each grain's shares of its contacts'
// dissipation, summed: kernels/dissipation.hpp) over the grains, J.
struct DoseDistribution {
  int grains = 0;
  double mean = 0, median = 0, p90 = 0, p99 = 0, max = 0;
  double variation = 0;  // standard deviation / mean (0 where the mean is 0)
};
// From the grains' shares, three per grain (HostState::powder_dissipated).
DoseDistribution dose_distribution(const std::vector<double>& shares);
// The same figures of any value per grain (a dose rate, W).
DoseDistribution distribution_of(std::vector<double> values);
// Each grain's dose: its three shares summed.
std::vector<double> grain_doses(const std::vector<double>& shares);
// When the most-dosed grain at `end_time` (of two alike, the first) would reach the critical
// dose D_c, s: its dose then extrapolated at its steady-flow rate, end + (D_c - D) / r;
// without rates, at its mean rate over the run (end * D_c / max_dose). -1 where neither
// can be formed.
double predicted_dose_ignition(const std::vector<double>& doses, const std::vector<double>& rates, double end_time,
                               double critical_dose, double max_dose);

// Number of particles ignited at or before each t in `times` (ignition_time < 0 = never).
std::vector<int> ignited_by(const std::vector<double>& ignition_time, const std::vector<double>& times);

// The times of reaction.csv's rows: every output.reaction_interval_ms, from one interval
// before reaction.ignition_start_time_s to end_time.
std::vector<double> reaction_sample_times(const RunConfig& config, double end_time);

// The fraction of new-ignition peaks within a quarter cycle after a vial reversal
// (core/measure/ignition_peaks.hpp), from the grains' ignition times sampled as reaction.csv
// is; NaN without a peak.
double ignition_peak_fraction(const RunConfig& config, const std::vector<double>& ignition_time,
                              const std::vector<double>& reversals, double end_time);

}  // namespace millfire
