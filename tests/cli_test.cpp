// The CLI end to end on configs/small_test.toml: `millfire run` writes a complete run
// directory whose rows, columns and values follow from the config, and `millfire check`
// accepts (and reproduces) the resolved config.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <sstream>
#include <utility>

#include "cli_support.hpp"
#include "measure/impact_classes.hpp"
#include "measure/impact_partner.hpp"
#include "model/config.hpp"
#include "report/csv_table.hpp"
#include "report/impact_table.hpp"
#include "report/run_directory.hpp"
#include "test_paths.hpp"

namespace millfire::test {
namespace {

// The harmonic vial of the config: stroke position A sin(w t), axial velocity A w cos(w t).
void expect_harmonic_vial(const CsvTable& t, const MotionParams& m, const char* file) {
  ASSERT_EQ(m.model, "harmonic");
  const double w = 2 * M_PI * m.frequency, A = m.stroke_amplitude;
  const auto time = t.numbers("time_s"), x = t.numbers("vial_stroke_position_m"),
             v = t.numbers("vial_axial_velocity_m_per_s");
  ASSERT_EQ(x.size(), time.size()) << file;
  ASSERT_EQ(v.size(), time.size()) << file;
  for (size_t i = 0; i < time.size(); ++i) {
    EXPECT_NEAR(x[i], A * std::sin(w * time[i]), 1e-9) << file << " row " << i;  // 7 digits of 10 mm
    EXPECT_NEAR(v[i], A * w * std::cos(w * time[i]), 1e-6) << file << " row " << i;
  }
}

TEST(Cli, RunWritesACompleteRunDirectoryAndTheResolvedConfigRoundTrips) {
  ScratchDir scratch;
  const fs::path out = scratch.path() / "run";
  const RunConfig config = load_config_file(source_file("configs/small_test.toml"));
  const CommandResult r = run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --out " +
                                      quoted(out.string()) + " --threads 2 --quiet",
                                  scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  for (const char* name : {"summary.json", "trajectory.csv", "impacts.csv", "config.resolved.toml", "snapshots.pvd",
                           "reaction.csv", "reversals.csv", "summary.txt"})
    EXPECT_TRUE(fs::is_regular_file(out / name)) << name;
  for (const auto& entry : fs::recursive_directory_iterator(out))
    EXPECT_NE(entry.path().extension(), ".partial") << entry.path();
  EXPECT_FALSE(fs::exists(out / "thermal.csv")) << "the heat is off";

  // The summary: the config's grains, end time and steps; ignition at the configured start.
  const std::string summary = read_text(out / "summary.json");
  const double end = config.run.end_time, dt = config.run.time_step;
  EXPECT_NE(summary.find("\"complete\": true"), std::string::npos) << summary;
  EXPECT_EQ(json_number(summary, "particles"), config.powder.count);
  EXPECT_EQ(json_number(summary, "end_time_s"), end);
  EXPECT_EQ(json_number(summary, "steps"), std::llround(end / dt));
  EXPECT_NEAR(json_number(summary, "first_ignition_s"), config.reaction.ignition_start_time, 1e-12);
  // 0.02 s is 0.3 cycles, far fewer than the steady-flow criterion needs: the impact means
  // start at output.steady_state_start_s.
  EXPECT_EQ(json_number(summary, "steady_flow_s"), -1);
  EXPECT_EQ(json_number(summary, "impacts_from_s"), config.output.steady_state_start);
  const std::string steady = read_text(out / "steady_flow.json");
  EXPECT_NE(steady.find("\"determined\": false"), std::string::npos) << steady;

  // trajectory.csv: time, the vial's position and velocity, then six columns per ball; a
  // row every trajectory interval from 0 to the end.
  const CsvTable trajectory = read_csv(out / "trajectory.csv");
  EXPECT_EQ(trajectory.header.size(), 6 + 6 * config.balls.size());
  EXPECT_TRUE(trajectory.has("ball0_vz_m_per_s"));
  const long rows = std::llround(end / config.output.trajectory_interval) + 1;
  ASSERT_EQ(static_cast<long>(trajectory.rows.size()), rows);
  const auto time = trajectory.numbers("time_s");
  for (long i = 0; i < rows; ++i) EXPECT_NEAR(time[i], i * config.output.trajectory_interval, 1e-9) << "row " << i;
  expect_harmonic_vial(trajectory, config.motion, "trajectory.csv");
  for (double x : trajectory.numbers("vial_x_m")) ASSERT_LE(std::fabs(x), config.motion.stroke_amplitude + 1e-9);

  // reaction.csv: a row every reaction interval from one interval before the ignition to the
  // end; the reacting count starts at 0, then 1 (the first grain), and ends at the summary's.
  const CsvTable reaction = read_csv(out / "reaction.csv");
  EXPECT_EQ(reaction.header.size(), 6u);
  const double every = config.output.reaction_interval, t0 = config.reaction.ignition_start_time;
  const long reaction_rows = std::llround((end - (t0 - every)) / every) + 1;
  ASSERT_EQ(static_cast<long>(reaction.rows.size()), reaction_rows);
  const auto rt = reaction.numbers("time_s"), reacting = reaction.numbers("reacting"),
             fresh = reaction.numbers("new_ignitions"), mean_T = reaction.numbers("mean_temperature_K");
  EXPECT_NEAR(rt.front(), t0 - every, 1e-9);
  EXPECT_NEAR(rt.back(), end, 1e-9);
  EXPECT_EQ(reacting[0], 0);
  EXPECT_EQ(reacting[1], 1);
  EXPECT_EQ(mean_T[0], config.reaction.initial_temperature);
  EXPECT_EQ(reacting.back(), json_number(summary, "ignited"));
  double sum = 0;
  for (size_t i = 0; i < fresh.size(); ++i) {
    sum += fresh[i];
    EXPECT_EQ(reacting[i], sum) << "row " << i;
  }
  expect_harmonic_vial(reaction, config.motion, "reaction.csv");

  // reversals.csv and the summary: the harmonic vial reverses at T/4 + k T/2, here once
  // between the first ignition (0.01 s) and the end (0.02 s).
  const double T = 1 / config.motion.frequency;
  const auto reversals = read_csv(out / "reversals.csv").numbers("reversal_time_s");
  ASSERT_EQ(reversals.size(), 1u);
  EXPECT_NEAR(reversals[0], T / 4, 1e-7);
  EXPECT_NE(summary.find(fmt::format("\"vial_reversals_s\": [{:.6f}]", T / 4)), std::string::npos) << summary;

  // impacts.csv: twelve columns; the summary counts and averages those from impacts_from_s
  // at the threshold speed or faster. Each row's class is the one its list gives it.
  const CsvTable impacts = read_csv(out / "impacts.csv");
  EXPECT_EQ(impacts.header.size(), 12u);
  {
    const RunDirectory run = read_run_directory(out);
    const std::vector<ImpactEvent> events = recorded_impacts(run);
    const std::vector<ImpactClass> classes = impact_classes(events);
    const auto written = impacts.text("class");
    ASSERT_EQ(written.size(), classes.size());
    for (size_t i = 0; i < classes.size(); ++i) EXPECT_EQ(written[i], impact_class_name(classes[i])) << "impact " << i;
  }
  const auto dissipated = impacts.numbers("dissipated_J"), tangential = impacts.numbers("tangential_dissipated_J");
  const auto t_in = impacts.numbers("time_in_s"), t_out = impacts.numbers("time_out_s"),
             v_in = impacts.numbers("normal_speed_in_m_per_s"), v_out = impacts.numbers("normal_speed_out_m_per_s"),
             e = impacts.numbers("restitution");
  const auto wall = impacts.text("partner");
  const auto trapped = impacts.numbers("trapped_grains");
  ASSERT_FALSE(t_in.empty()) << "no impact: nothing below is compared";
  long counted = 0;
  double speed_sum = 0, dissipated_sum = 0;
  for (size_t i = 0; i < t_in.size(); ++i) {
    EXPECT_LT(t_in[i], t_out[i]) << "impact " << i;
    EXPECT_NEAR(e[i], v_out[i] / v_in[i], 1e-5 * e[i]) << "impact " << i;
    EXPECT_NE(std::find(std::begin(wall_names), std::end(wall_names), wall[i]), std::end(wall_names)) << wall[i];
    EXPECT_GT(dissipated[i], 0) << "impact " << i;
    EXPECT_GE(tangential[i], 0) << "impact " << i;
    EXPECT_LE(tangential[i], dissipated[i]) << "impact " << i;
    EXPECT_TRUE(trapped[i] >= 0 && trapped[i] <= config.powder.count && trapped[i] == std::floor(trapped[i]))
        << "impact " << i << ": " << trapped[i] << " grains trapped";
    if (t_in[i] >= json_number(summary, "impacts_from_s") && v_in[i] >= config.output.impact_speed_threshold)
      ++counted, speed_sum += v_in[i], dissipated_sum += dissipated[i];
  }
  EXPECT_EQ(json_number(summary, "impacts_counted"), counted);
  if (counted > 0) {
    EXPECT_NEAR(json_number(summary, "mean_impact_speed_m_per_s"), speed_sum / counted, 1e-5 * speed_sum / counted);
    EXPECT_NEAR(json_number(summary, "mean_impact_dissipated_J"), dissipated_sum / counted,
                1e-5 * dissipated_sum / counted);
  }

  // dissipation.csv: a row every interval from 0 to the end, the energies growing; its last
  // total the summary's.
  const CsvTable dissipation = read_csv(out / "dissipation.csv");
  const auto d_time = dissipation.numbers("time_s"), d_total = dissipation.numbers("total_J");
  ASSERT_EQ(static_cast<long>(d_time.size()), std::llround(end / config.output.dissipation_interval) + 1);
  for (size_t i = 1; i < d_total.size(); ++i) EXPECT_GE(d_total[i], d_total[i - 1]) << "row " << i;
  EXPECT_GT(d_total.back(), 0);
  EXPECT_NE(summary.find(fmt::format("\"total\": {:.6g}", d_total.back())), std::string::npos) << summary;
  // Its frame work, the vial's: the summary's at the end, and not nothing.
  const auto d_work = dissipation.numbers("frame_work_J");
  ASSERT_EQ(d_work.size(), d_time.size());
  EXPECT_GT(std::fabs(d_work.back()), 0.1 * d_total.back());
  EXPECT_NE(summary.find(fmt::format("\"frame_work_J\": {:.6g}", d_work.back())), std::string::npos) << summary;

  // A snapshot every snapshot interval from 0 to the end, each listed with its time.
  const std::string pvd = read_text(out / "snapshots.pvd");
  size_t at = 0, named = 0;
  while ((at = pvd.find("file=\"", at)) != std::string::npos) {
    at += 6;
    const std::string file = pvd.substr(at, pvd.find('"', at) - at);
    EXPECT_TRUE(fs::is_regular_file(out / file)) << file;
    ++named;
  }
  const long snapshots = std::llround(end / config.output.snapshot_interval) + 1;
  EXPECT_EQ(static_cast<long>(named), snapshots);
  for (long k = 0; k < snapshots; ++k)
    EXPECT_NE(pvd.find(fmt::format("timestep=\"{:.9g}\"", k * config.output.snapshot_interval)), std::string::npos)
        << k;

  const fs::path resolved = out / "config.resolved.toml";
  const CommandResult check = run_cli("check " + quoted(resolved.string()), scratch.path());
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_TRUE(check.err.empty()) << check.err;
  // Resolving the resolved config changes nothing.
  EXPECT_EQ(check.out, read_text(resolved));
}

// With the heat on and the vial held at 800 K, the powder warms from 298 K: thermal.csv a row
// every thermal interval, the grains' mean never falling (the vial and the dissipation only
// add heat; conduction among the grains keeps their mean), no grain past the vial's
// temperature but by its dose (a fraction of a kelvin here), the vial at 800 K.
TEST(Cli, AHotVialWarmsThePowderInThermalCsv) {
  ScratchDir scratch;
  const fs::path out = scratch.path() / "run";
  const CommandResult r =
      run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --out " + quoted(out.string()) +
                  " --threads 2 --quiet --set thermal.enabled=true --set "
                  "thermal.vial_temperature_K=800 --set reaction.enabled=false",
              scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err << r.out;
  const RunConfig config = load_config_file(source_file("configs/small_test.toml"));
  const CsvTable thermal = read_csv(out / "thermal.csv");
  const auto time = thermal.numbers("time_s"), mean = thermal.numbers("grain_mean_K"),
             hottest = thermal.numbers("grain_max_K"), ball = thermal.numbers("ball_max_K"),
             vial = thermal.numbers("vial_K"), glowing = thermal.numbers("grains_above_873K");
  ASSERT_EQ(static_cast<long>(time.size()), std::llround(config.run.end_time / config.output.thermal_interval) + 1);
  EXPECT_EQ(mean.front(), 298);
  for (size_t i = 1; i < mean.size(); ++i) {
    SCOPED_TRACE("row " + std::to_string(i));
    EXPECT_GE(mean[i], mean[i - 1]);
    EXPECT_LE(hottest[i], 801);
    EXPECT_GE(ball[i], 298);
    EXPECT_EQ(vial[i], 800);
    EXPECT_EQ(glowing[i], 0);
  }
  EXPECT_GT(hottest.back(), 299) << "the grains on the walls have warmed";
}

TEST(Cli, UnknownBackendIsRefused) {
  ScratchDir scratch;
  const CommandResult r = run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --out " +
                                      quoted((scratch.path() / "run").string()) + " --backend nosuch --quiet",
                                  scratch.path());
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("nosuch"), std::string::npos) << r.err;
}

// libgomp reads its environment before main: the binary's defaults (a bounded spin, then
// sleep; unbound threads) hold only because it starts itself again with them set; a
// binding the environment names wins, and is not undone by a second start.
TEST(Cli, OpenmpDefaultsReachTheRuntimeUnlessTheEnvironmentSaysOtherwise) {
  ScratchDir scratch;
  const std::string bare =
      "env -u OMP_PROC_BIND -u OMP_PLACES -u GOMP_CPU_AFFINITY -u OMP_WAIT_POLICY -u GOMP_SPINCOUNT";
  const CommandResult defaults = run_cli("backends", scratch.path(), bare);
  ASSERT_EQ(defaults.exit_code, 0) << defaults.err;
  const std::string backends = defaults.out.substr(0, defaults.out.find('\n'));
  if (backends.find("openmp") == std::string::npos) GTEST_SKIP() << "no OpenMP backend: " << defaults.out;
  // With the backend, its settings are printed (the file that prints them must be compiled
  // with OpenMP, or the binary runs on libgomp's own defaults).
  ASSERT_NE(defaults.out.find("openmp:"), std::string::npos) << defaults.out;
  EXPECT_NE(defaults.out.find("proc_bind false"), std::string::npos) << defaults.out;
  EXPECT_NE(defaults.out.find("OMP_WAIT_POLICY=passive"), std::string::npos) << defaults.out;
  EXPECT_NE(defaults.out.find("GOMP_SPINCOUNT=10000"), std::string::npos) << defaults.out;
  const CommandResult chosen = run_cli("backends", scratch.path(), bare + " OMP_PROC_BIND=close");
  EXPECT_NE(chosen.out.find("proc_bind close"), std::string::npos) << chosen.out;
  // As many threads as with the defaults: no second start inherited a pinned mask.
  const size_t at = defaults.out.find("up to ");
  const std::string threads = defaults.out.substr(at, defaults.out.find(" threads", at) - at);
  EXPECT_NE(chosen.out.find(threads + " threads"), std::string::npos) << chosen.out;
}

// The probe starts every backend compiled in and runs a kernel whose answer it checks.
TEST(Cli, ProbeRunsAKernelOnEveryBackend) {
  ScratchDir scratch;
  const CommandResult r = run_cli("backends --probe --threads 2", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string list = r.out.substr(0, r.out.find('\n'));
  for (const char* backend : {"serial", "openmp", "cuda"}) {
    if (list.find(backend) == std::string::npos) continue;
    const std::string line = std::string("probe: ") + backend;
    const size_t at = r.out.find(line);
    ASSERT_NE(at, std::string::npos) << r.out;
    EXPECT_NE(r.out.substr(at, r.out.find('\n', at) - at).find(" ok "), std::string::npos) << r.out;
  }
}

// docs/config.md is `millfire keys` verbatim: a changed default or a new key without the
// regenerated reference fails here (regenerate: build/core/millfire keys > docs/config.md).
TEST(Cli, ConfigReferenceInDocsIsCurrent) {
  ScratchDir scratch;
  const CommandResult r = run_cli("keys", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, read_text(source_file("docs/config.md")))
      << "docs/config.md is stale: regenerate it with `millfire keys > docs/config.md`";
}

// A sweep over a reaction key simulates each seed's relaxation once and hands it to every
// value as the whole engine (the spins, the contacts' springs, the ball's tracked hits):
// each value's run is then the run it would have been alone, without friction, with it,
// and with the first grain the one the ball hit hardest: the same rows as sweeps of one
// value each (whose runs are whole), impacts included; a resumed sweep with one run left
// runs it alone.
TEST(Cli, ReactionSweepsShareTheRelaxationAndGiveTheRunsAlone) {
  ScratchDir scratch;
  auto sweep = [&](const std::string& name, const std::string& values, const std::string& extra,
                   const std::string& until = "0.06") {
    const CommandResult r = run_cli("sweep " + quoted(source_file("configs/small_test.toml")) +
                                        " --param reaction.rate_constant --values " + values + " --seeds 1 --until " +
                                        until + extra + " --out " + quoted((scratch.path() / name).string()),
                                    scratch.path());
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r;
  };
  // sweep_runs.csv's rows, less their wall time.
  auto rows = [&](const std::string& name) {
    std::vector<std::string> out;
    std::istringstream in(read_text(scratch.path() / name / "sweep_runs.csv"));
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) out.push_back(line.substr(0, line.rfind(',')));
    return out;
  };
  // Ending before t_ign0, the relaxation ends there too.
  const CommandResult short_sweep = sweep("short", "0.05,0.07", "", "0.004");
  EXPECT_NE(short_sweep.out.find("relaxation to t = 0.004 s"), std::string::npos) << short_sweep.out;
  const std::pair<const char*, const char*> kinds[] = {
      {"plain", ""},
      {"frictional", " --set contact.particle_particle.friction=0.4 --set contact.ball_particle.friction=0.4"},
      {"hardest", " --set reaction.start=\\\"hardest_hit\\\""}};
  for (const auto& [name, extra] : kinds) {
    const CommandResult shared = sweep(name, "0.05,0.07", extra);
    EXPECT_NE(shared.out.find("relaxation to t"), std::string::npos) << name << ": " << shared.out;
    EXPECT_EQ(shared.err.find("igniting a random one"), std::string::npos) << name << ": " << shared.err;
    const CommandResult first = sweep(std::string(name) + "_first", "0.05", extra);
    const CommandResult second = sweep(std::string(name) + "_second", "0.07", extra);
    EXPECT_EQ(first.out.find("relaxation to t"), std::string::npos) << first.out;
    const std::vector<std::string> together = rows(name), first_alone = rows(std::string(name) + "_first"),
                                   second_alone = rows(std::string(name) + "_second");
    ASSERT_EQ(together.size(), 2u) << name;
    ASSERT_EQ(first_alone.size(), 1u) << name;
    ASSERT_EQ(second_alone.size(), 1u) << name;
    EXPECT_EQ(together[0], first_alone[0]) << name;
    EXPECT_EQ(together[1], second_alone[0]) << name;
    std::printf("%s: %s\n%s: %s\n", name, together[0].c_str(), name, together[1].c_str());
  }
  // Resumed with one value's run left, the sweep runs it alone, without a relaxation, and
  // gives the rows of the sweep done at once.
  sweep("resumed", "0.05", "");
  const CommandResult resumed = sweep("resumed", "0.05,0.07", "");
  EXPECT_NE(resumed.out.find("finished before"), std::string::npos) << resumed.out;
  EXPECT_EQ(resumed.out.find("relaxation to t"), std::string::npos) << resumed.out;
  EXPECT_EQ(rows("resumed"), rows("plain"));
}

// Nor is it shared where the values start the reaction at different times: each run is
// whole and ignites at its own t_ign0.
TEST(Cli, ReactionSweepsThatMoveTheFirstIgnitionSimulateEachRunWhole) {
  ScratchDir scratch;
  const CommandResult r =
      run_cli("sweep " + quoted(source_file("configs/small_test.toml")) +
                  " --seeds 1 --param reaction.ignition_start_time_s --values 0.005,0.015 --until 0.02 --out " +
                  quoted((scratch.path() / "moved").string()),
              scratch.path());
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find("relaxation to t"), std::string::npos) << r.out;
  const auto first = read_csv(scratch.path() / "moved" / "sweep_runs.csv").numbers("first_ignition_s");
  ASSERT_EQ(first.size(), 2u);
  EXPECT_NEAR(first[0], 0.005, 1e-9);  // inside the base's relaxation: a shared one would skip it
  EXPECT_NEAR(first[1], 0.015, 1e-9);
}

}  // namespace
}  // namespace millfire::test
