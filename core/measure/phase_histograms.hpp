#pragma once
// Fig. 3: the powder's distribution along the vial axis (vial-frame x) at four moments of
// the vial cycle, averaged over the steady-state cycles, with the vial's stroke position
// at each moment. Phases are fractions of the period counted from t = 0: for spex8000
// and harmonic (stroke ~ sin(wt)) phase 0 and 1/2 are the mid-strokes (moving towards +x,
// then -x) and 1/4, 3/4 the reversals at the +x and -x ends of the stroke.
#include <filesystem>
#include <vector>

#include "measure/run_observer.hpp"
#include "measure/stroke_axis.hpp"

namespace millfire {

struct PhaseHistogramParams {
  std::vector<double> phases{0.0, 0.25, 0.5, 0.75};  // fractions of the vial period
  double bin_width = 1e-3;                           // m along the vial axis (58 bins over the paper's 58 mm vial)
  double start_time = -1;                            // s; < 0: output.steady_state_start_s
  double phase_tolerance = 0.01;                     // fraction of a period: a sample further off its phase is dropped
};

// Counts of vial-frame x (xyz-interleaved positions) in `bins` equal bins over
// [-half_length, half_length]; positions beyond the ends go to the end bins.
std::vector<long> axial_histogram(const std::vector<double>& xyz, double half_length, int bins);

// Index of the phase (in `phases`, fractions of `period`) within `tolerance` (a fraction of
// the period, measured around the cycle) of time t; -1 if none.
int phase_index(double t, double period, const std::vector<double>& phases, double tolerance);

// The first time >= t at which the cycle is at one of `phases`.
double next_phase_time(double t, double period, const std::vector<double>& phases);

class PhaseHistograms final : public RunObserver {
 public:
  PhaseHistograms(const PhaseHistogramParams& params, double vial_length, double period, StrokeAxis stroke);
  double next_time() const override { return next_; }
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;  // axial_histograms.csv
  void save(ArchiveWriter& out) override {
    out.put(next_);
    out.put(counts_);
    out.put(samples_);
    out.put(grains_);
    out.put(stroke_sum_);
  }
  void load(ArchiveReader& in) override {
    in.get(next_);
    in.get(counts_);
    in.get(samples_);
    in.get(grains_);
    in.get(stroke_sum_);
  }

  int bins() const { return bins_; }
  long samples(int phase) const { return samples_[phase]; }
  // Fraction of the grains in each bin, averaged over the samples of one phase.
  std::vector<double> fractions(int phase) const;
  double mean_stroke_position(int phase) const;  // m

 private:
  PhaseHistogramParams params_;
  double half_length_, period_;
  StrokeAxis stroke_;
  int bins_;
  double next_;
  std::vector<std::vector<long>> counts_;  // per phase, per bin (summed over samples)
  std::vector<long> samples_, grains_;     // per phase
  std::vector<double> stroke_sum_;         // per phase, m
};

}  // namespace millfire
