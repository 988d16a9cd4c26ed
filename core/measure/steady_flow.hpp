#pragma once
// Time to steady periodic flow (the paper: "after a relaxation time of about 1 s, the
// granular gas reaches a steady state, characterised by a high degree of periodicity").
// Once per cycle, at one fixed phase, from t = 0: the axial histogram of the powder
// (normalised, coarse bins); its cycle-to-cycle change d_k = L1(h_k, h_{k-1}) (0: same
// distribution, 2: disjoint). A change counts as "small" when d_k is below
// max(threshold, noise_factor * noise_k), noise_k being the L1 change expected from
// sampling N grains alone (the flow is chaotic: the same distribution gives a different
// histogram every cycle). The flow is steady from the first sample of the first run of
// `consecutive` small changes in a row.
#include <filesystem>
#include <vector>

#include "../run_observer.hpp"

namespace millfire {

struct SteadyFlowParams {
  double phase = 0.25;       // fraction of the period (spex8000/harmonic: the reversal at the +x end)
  int bins = 12;             // coarse: ~5 mm over the paper's vial, so sampling noise stays small
  double threshold = 0.10;   // L1 change always counted as small
  double noise_factor = 3;   // ... or up to this many times the sampling noise
  int consecutive = 2;       // small changes in a row
};

// Sum over bins of |a_b - b_b|.
double l1_distance(const std::vector<double>& a, const std::vector<double>& b);
// Expected L1 distance between two histograms of n independent samples of distribution p:
// sum_b sqrt(2 p_b (1 - p_b) / n) sqrt(2 / pi) (normal approximation of each bin).
double sampling_noise_l1(const std::vector<double>& p, long n);

struct SteadyFlowSample {
  double time = 0;        // s
  double change = NAN;    // d_k (NaN for the first sample)
  double limit = NAN;     // max(threshold, noise_factor * noise_k)
  bool small() const { return change <= limit; }
};
// The time of steady flow by the criterion above; -1 if not reached.
double steady_flow_time(const std::vector<SteadyFlowSample>& samples, int consecutive);

class SteadyFlow final : public RunObserver {
 public:
  SteadyFlow(const SteadyFlowParams& params, double vial_length, double period);
  double next_time() const override { return (cycle_ + params_.phase) * period_; }
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;  // steady_flow.csv, steady_flow.json

  const std::vector<SteadyFlowSample>& samples() const { return samples_; }
  double time_to_steady_flow() const { return steady_flow_time(samples_, params_.consecutive); }

 private:
  SteadyFlowParams params_;
  double half_length_, period_;
  long cycle_ = 0;
  std::vector<double> previous_;
  std::vector<SteadyFlowSample> samples_;
};

}  // namespace millfire
