// The OpenMP backend's choice between all its threads and one (engine/thread_governor.hpp),
// on made-up step costs: it stays with the team on a quiet machine and probes ever more
// rarely, goes to one thread within a few windows when the team slows beside another
// process, and back when the other process ends. The real steps on both teams give the
// same bits: tests/backend_equivalence_test.cpp.
#include "engine/thread_governor.hpp"

#include <gtest/gtest.h>

#include <functional>

namespace millfire::test {
namespace {

// Seconds per step of each team at time t of the run.
using Machine = std::function<double(HostTeam, double t)>;

struct Trace {
  double seconds = 0, on_one_thread = 0;  // of the steps run
  double first_on_one_thread = -1, first_on_all_threads = -1;
};

// Steps from time `from` to `to` (s), each costing what the machine says for its team.
Trace run(ThreadGovernor& g, const Machine& cost, double from, double to) {
  Trace trace;
  for (double t = from; t < to;) {
    const HostTeam team = g.team();
    const double step = cost(team, t);
    g.after_step(step);
    trace.seconds += step;
    if (team == HostTeam::one_thread) {
      trace.on_one_thread += step;
      if (trace.first_on_one_thread < 0) trace.first_on_one_thread = t;
    } else if (trace.first_on_all_threads < 0) {
      trace.first_on_all_threads = t;
    }
    t += step;
  }
  return trace;
}

constexpr double quiet_team = 1e-3, one = 1.6e-3, shared_team = 4.5e-3;  // s per step
const GovernorTiming timing;                                             // 30 ms windows
const double longest_wait_s = timing.longest_wait_windows * timing.window_s;

TEST(ThreadGovernor, StaysWithTheTeamOnAQuietMachineAndProbesEverMoreRarely) {
  ThreadGovernor g(timing);
  const Machine quiet = [](HostTeam t, double) { return t == HostTeam::all_threads ? quiet_team : one; };
  const Trace t = run(g, quiet, 0, 60);
  EXPECT_GE(t.first_on_one_thread, 0);
  EXPECT_LT(t.first_on_one_thread, 2 * timing.window_s + 0.01) << "the first comparison comes at once";
  // A probe window per longest wait once the wait has grown (1, 2, 4, ... windows).
  EXPECT_LE(g.probes(), 7 + 60 / longest_wait_s + 1);
  EXPECT_LT(t.on_one_thread / t.seconds, 0.03);
  EXPECT_EQ(g.team(), HostTeam::all_threads);
}

TEST(ThreadGovernor, TakesOneThreadWhileTheTeamWaitsForCoresAndReturnsWhenTheyAreFree) {
  ThreadGovernor g(timing);
  // Quiet for 15 s, beside a busy process for 30 s, quiet again.
  const Machine machine = [](HostTeam t, double at) {
    const bool shared = at >= 15 && at < 45;
    return t == HostTeam::one_thread ? one : shared ? shared_team : quiet_team;
  };
  const Trace before = run(g, machine, 0, 15);
  EXPECT_LT(before.on_one_thread / before.seconds, 0.05);
  const Trace shared = run(g, machine, 15, 45);
  // The team's first slow window asks for a probe at once.
  EXPECT_GE(shared.first_on_one_thread, 15);
  EXPECT_LT(shared.first_on_one_thread, 15 + 3 * timing.window_s + 0.02);
  EXPECT_GT(shared.on_one_thread / shared.seconds, 0.95) << "the team only probes";
  const Trace after = run(g, machine, 45, 60);
  // Back within the longest wait between probes, and it stays.
  EXPECT_LT(after.on_one_thread, longest_wait_s * one / quiet_team + 3 * timing.window_s);
  EXPECT_LT(after.on_one_thread / after.seconds, 0.2);
  EXPECT_EQ(g.team(), HostTeam::all_threads);
}

TEST(ThreadGovernor, KeepsOneThreadBesideABusyProcessFromTheStart) {
  ThreadGovernor g(timing);
  const Machine shared = [](HostTeam t, double) { return t == HostTeam::all_threads ? shared_team : one; };
  const Trace t = run(g, shared, 0, 60);
  EXPECT_LT(t.first_on_one_thread, 3 * timing.window_s);
  EXPECT_GT(t.on_one_thread / t.seconds, 0.95);
  EXPECT_GT(static_cast<double>(g.steps_on_one_thread()) / g.steps(), 0.95);
  EXPECT_EQ(g.team(), HostTeam::one_thread);
}

TEST(ThreadGovernor, ANearTieNeedsTheMarginToSwitch) {
  ThreadGovernor g(timing);
  // One thread 5 % faster: within the margin, the team runs on.
  const Machine tie = [](HostTeam t, double) { return t == HostTeam::all_threads ? 1e-3 : 0.95e-3; };
  const Trace t = run(g, tie, 0, 30);
  EXPECT_EQ(g.team(), HostTeam::all_threads);
  EXPECT_LT(t.on_one_thread / t.seconds, 0.05);
}

TEST(ThreadGovernor, AStepLongerThanAWindowIsAWindowOfItsOwn) {
  ThreadGovernor g(timing);
  g.after_step(1.0);  // the first step: not measured
  EXPECT_EQ(g.team(), HostTeam::all_threads);
  g.after_step(1.0);  // a whole window: the comparison with one thread follows at once
  EXPECT_EQ(g.team(), HostTeam::one_thread);
  g.after_step(3.0);  // one thread slower: back to the team
  EXPECT_EQ(g.team(), HostTeam::all_threads);
  EXPECT_EQ(g.steps(), 3);
  EXPECT_EQ(g.steps_on_one_thread(), 1);
}

}  // namespace
}  // namespace millfire::test
