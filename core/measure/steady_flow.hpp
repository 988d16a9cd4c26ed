#pragma once
// Time to steady periodic flow (the paper: "after a relaxation time of about 1 s, the
// granular gas reaches a steady state, characterised by a high degree of periodicity").
// Once per cycle, at one fixed phase, from t = 0: the normalised axial histogram h_k of
// the powder (coarse bins). A single cycle's histogram fluctuates a lot even in the steady
// state (the grains move collectively: in the paper's case the cycle-to-cycle L1 change
// stays at 0.2-0.55, three times the noise of independent sampling), so the criterion
// measures drifts in units of the run's own cycle-to-cycle scatter:
//   s_b^2 = sum_k (h_k,b - h_k-1,b)^2 / (2 (K - 1)), the scatter of bin b (differences of
//           consecutive cycles: a slow drift barely enters it);
//   the end still drifts when the least-squares slopes of h_b over the last 2W cycles,
//           Q = sum_b slope_b^2 S_tt / s_b^2, exceed the chi-square point (bins - 1 degrees
//           of freedom, probability 1e-5): then "not reached";
//   else R = the mean of the last W cycles, A_k = the mean of cycles k .. k+W-1, and
//           Q_k = sum_b (A_k,b - R_b)^2 / (2 s_b^2 / W) against the same point: window k
//           agrees with the end below it, or when L1(A_k, R) is below the threshold;
//   steady from t_k, k the first cycle such that every window from k to K - 2W agrees
//           (not reached when the window K - 2W does not).
// A flow settling at 0.8 s of a 1.2 s run gives about 0.8 s; a powder still migrating along
// the vial at the end, "not reached". A run must outlast the settling by 2W cycles for the
// time to be found, and a drift smaller than the scatter over the last 2W cycles cannot be
// told from none.
#include <filesystem>
#include <vector>

#include "measure/run_observer.hpp"

namespace millfire {

struct SteadyFlowParams {
  double phase = 0.25;      // fraction of the period (spex8000/harmonic: the reversal at the +x end)
  int bins = 12;            // coarse: ~5 mm over the paper's vial
  int window = 3;           // W, cycles averaged
  double threshold = 0.05;  // L1 distance always counted as agreeing
  int min_cycles = 8;       // fewer sampled cycles: no verdict
};

// Sum over bins of |a_b - b_b|.
double l1_distance(const std::vector<double>& a, const std::vector<double>& b);
// Expected L1 distance between two histograms of n independent samples of distribution p:
// sum_b sqrt(2 p_b (1 - p_b) / n) sqrt(2 / pi) (normal approximation of each bin).
double sampling_noise_l1(const std::vector<double>& p, long n);

struct SteadyFlowAnalysis {
  std::vector<double> change;    // L1(h_k, h_{k-1}); NaN for k = 0 (for information)
  std::vector<double> distance;  // L1(A_k, R); NaN where the window reaches the last W cycles
  std::vector<double> drift;     // Q_k over the chi-square point: above 1, the window differs from the end
  double end_drift = NAN;        // Q of the last 2W cycles' slopes over the same point: above 1, "not reached"
  double limit = 1;
  bool judged = false;   // enough cycles for a verdict
  bool reached = false;  // steady flow found
  double time = -1;      // s; -1: not reached or not judged
  int first_steady_cycle = -1;
};
SteadyFlowAnalysis steady_flow_analysis(const std::vector<double>& times,
                                        const std::vector<std::vector<double>>& histograms,
                                        const SteadyFlowParams& params);

class SteadyFlow final : public RunObserver {
 public:
  SteadyFlow(const SteadyFlowParams& params, double vial_length, double period);
  double next_time() const override { return (cycle_ + params_.phase) * period_; }
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;  // steady_flow.csv, steady_flow.json
  void save(ArchiveWriter& out) override {
    out.put(cycle_);
    out.put(times_);
    out.put(histograms_);
  }
  void load(ArchiveReader& in) override {
    in.get(cycle_);
    in.get(times_);
    in.get(histograms_);
  }

  SteadyFlowAnalysis analysis() const { return steady_flow_analysis(times_, histograms_, params_); }
  size_t cycles() const { return times_.size(); }

 private:
  SteadyFlowParams params_;
  double half_length_, period_;
  long cycle_ = 0;
  std::vector<double> times_;
  std::vector<std::vector<double>> histograms_;
};

}  // namespace millfire
