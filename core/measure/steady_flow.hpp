#pragma once
// Time to steady periodic flow (the paper: "after a relaxation time of about 1 s, the
// granular gas reaches a steady state, characterised by a high degree of periodicity").
// Once per cycle, at one fixed phase, from t = 0: the normalised axial histogram h_k of
// the powder (coarse bins). A single cycle's histogram fluctuates a lot even in the steady
// state (the grains move collectively: in the paper's case with 1000 grains the
// cycle-to-cycle L1 change stays at 0.2-0.55, three times the noise of independent
// sampling, from 0.1 s to 1.5 s), so the criterion compares cycle averages with the final
// state instead (equilibration detection):
//   R   = mean of h_k over the second half of the sampled cycles (the final state);
//   A_k = mean of h_k .. h_{k+W-1} (W cycles from cycle k);
//   D_k = L1(A_k, R) (0: same distribution, 2: disjoint);
//   limit = max(threshold, the largest D_k of the second half): the final state's own
//           fluctuation band;
//   steady from t_k, k the first cycle with D_j <= limit for every j >= k.
// By construction a run of length T_run can only tell times up to about T_run / 2: it
// needs at least min_cycles cycles (else no value).
#include <filesystem>
#include <vector>

#include "../run_observer.hpp"

namespace millfire {

struct SteadyFlowParams {
  double phase = 0.25;     // fraction of the period (spex8000/harmonic: the reversal at the +x end)
  int bins = 12;           // coarse: ~5 mm over the paper's vial
  int window = 4;          // W, cycles averaged
  double threshold = 0.05; // L1 distance always counted as steady
  int min_cycles = 16;     // fewer sampled cycles: no verdict
};

// Sum over bins of |a_b - b_b|.
double l1_distance(const std::vector<double>& a, const std::vector<double>& b);
// Expected L1 distance between two histograms of n independent samples of distribution p:
// sum_b sqrt(2 p_b (1 - p_b) / n) sqrt(2 / pi) (normal approximation of each bin).
double sampling_noise_l1(const std::vector<double>& p, long n);

struct SteadyFlowAnalysis {
  std::vector<double> change;          // L1(h_k, h_{k-1}); NaN for k = 0 (for information)
  std::vector<double> distance;        // D_k; NaN where the window runs past the end
  double limit = NAN;
  double time = -1;                    // s; -1: not determined (too few cycles)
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
