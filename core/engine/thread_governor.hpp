#pragma once
// Whether the OpenMP backend's next steps run on all its threads or on the calling thread
// alone, chosen by measuring both. A step is a handful of short kernels, each ending at a
// barrier: when another process takes a core, one of the team's threads waits for the
// scheduler at every barrier, and the team runs slower than one thread would (4.5x slower
// than alone on 2 cores beside one busy process, where one thread is not slowed at all:
// docs/performance.md). One thread runs the same kernels through Kokkos' Serial backend on
// the same memory; Serial and OpenMP give the same bits, so the choice changes no result.
//
// The steps are timed (only they) in windows of about `window_s` of wall time. The team that runs is
// compared now and then with a probe window of the other; the faster by a margin runs
// on. A probe that changes nothing waits twice as long for the next, up to
// `longest_wait_windows`; a window of the running team much slower than its last
// comparison (the machine's load changed) asks for a probe at once.
namespace millfire {

enum class HostTeam { all_threads, one_thread };

struct GovernorTiming {
  double window_s = 0.03;          // wall time of a measuring window, at least one step
  long longest_wait_windows = 64;  // the most windows between two probes
  double switch_margin = 0.9;      // the other team runs on if it takes less than this
                                   // fraction of the running team's time per step
  double load_change = 1.5;        // a window this much slower than at the last probe: probe now
};

class ThreadGovernor {
 public:
  explicit ThreadGovernor(GovernorTiming timing = {}) : timing_(timing) {}

  // The team for the next step.
  HostTeam team() const { return team_; }
  // After every step, with the wall time it took, s.
  void after_step(double step_s);
  // The steps timed so far, and those of them that ran on one thread.
  long steps() const { return steps_; }
  long steps_on_one_thread() const { return steps_on_one_; }
  long probes() const { return probes_; }

 private:
  void window_closed(double seconds_per_step);
  static int index(HostTeam t) { return t == HostTeam::all_threads ? 0 : 1; }
  static HostTeam other(HostTeam t) {
    return t == HostTeam::all_threads ? HostTeam::one_thread : HostTeam::all_threads;
  }

  GovernorTiming timing_;
  HostTeam team_ = HostTeam::all_threads;  // running now (the probed team during a probe)
  HostTeam chosen_ = HostTeam::all_threads;
  bool probing_ = false;
  double window_s_ = 0;  // the steps' time in the window so far
  long window_steps_ = 0;
  double cost_[2] = {0, 0};  // s per step, by team, as last measured
  double chosen_cost_at_probe_ = 0;
  long wait_windows_ = 1, windows_since_probe_ = 0;
  long steps_ = 0, steps_on_one_ = 0, probes_ = 0;
};

}  // namespace millfire
