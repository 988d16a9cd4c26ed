// Bad command lines and files get one line and exit code 2 before anything runs, and what a
// run writes is never "nan" or "inf" (docs/reliability.md).
#include <regex>

#include "cli_support.hpp"
#include "io/vtp_writer.hpp"
#include "run/footage_observer.hpp"

namespace millfire::test {
namespace {

struct BadCommand {
  const char* name;
  std::string arguments;
  std::string message;
};

std::ostream& operator<<(std::ostream& os, const BadCommand& b) { return os << b.name; }

std::string small() { return quoted(source_file("configs/small_test.toml")); }

class BadCommands : public ::testing::TestWithParam<BadCommand> {};

TEST_P(BadCommands, OneLineAndExitCode2) {
  ScratchDir scratch;
  const BadCommand& b = GetParam();
  const CommandResult r = run_cli(b.arguments, scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(b.message), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("millfire", 0), 0u) << r.err;
}

INSTANTIATE_TEST_SUITE_P(
    Cli, BadCommands,
    ::testing::Values(
        BadCommand{"device_as_config", "check /dev/zero", "/dev/zero: not a file"},
        BadCommand{"directory_as_config", "check " + quoted(source_file("configs")), "not a file"},
        BadCommand{"seed_range_too_long", "sweep " + small() + " --seeds 1-18446744073709551615 --until 0.001",
                   "more than 100000 seeds"},
        BadCommand{"seed_range_beyond_64_bits", "sweep " + small() + " --seeds 1-99999999999999999999 --until 0.001",
                   "--seeds 1-99999999999999999999: give a list"},
        BadCommand{"seeds_not_numbers", "sweep " + small() + " --seeds abc --until 0.001", "--seeds abc: give a list"},
        BadCommand{"seed_range_backwards", "sweep " + small() + " --seeds 5-1 --until 0.001", "FIRST <= LAST"},
        BadCommand{"until_infinite", "run " + small() + " --until inf", "--until inf"},
        BadCommand{"until_negative", "run " + small() + " --until -3", "--until -3"},
        BadCommand{"unknown_option", "run " + small() + " --bogus", "--bogus"},
        BadCommand{"ball_set_without_index", "check " + small() + " --set ball.mass_g=3", "name one as ball[0]"},
        BadCommand{"ball_set_beyond_the_list", "check " + small() + " --set ball[5].mass_g=3",
                   "the config has 1 ball table(s)"},
        BadCommand{"rolling_dashpot_without_spring",
                   "check " + small() + " --set contact.particle_particle.rolling_damping_ratio=0.2",
                   "contact.particle_particle.rolling_damping_ratio: only the spring-dashpot rolling resistance"},
        BadCommand{"rolling_spring_without_mu_r",
                   "check " + small() + " --set contact.particle_particle.rolling_model=epsd",
                   "give rolling_friction > 0"},
        BadCommand{"rolling_model_unknown", "check " + small() + " --set contact.particle_particle.rolling_model=cdt",
                   "contact.particle_particle.rolling_model = \"cdt\": unknown value; use one of constant, epsd"},
        BadCommand{"tangential_spring_too_stiff",
                   "check " + small() + " --set contact.particle_particle.tangential_stiffness_ratio=2",
                   "tangential_stiffness_ratio = 2: must be in [0, 1]"},
        BadCommand{"empty_sweep_out", "sweep " + small() + " --seeds 1 --until 0.001 --out ''",
                   "--out: give the sweep's directory a name"},
        // `check` checks the cameras as `run` does, each key with its range.
        BadCommand{"camera_field_of_view_nan",
                   "check " + small() + " --set 'render.camera=[{preset = \"top\", fov_deg = nan}]'",
                   "render.camera[0].fov_deg: must be in (0, 179) degrees"},
        BadCommand{"camera_rate_of_no_frames",
                   "check " + small() + " --set 'render.camera=[{preset = \"top\", fps = 5e-324}]'",
                   "render.camera[0].fps: must be in [1, 1e7] frames per second"},
        BadCommand{"seeds_given_twice", "sweep " + small() + " --seeds 1,1,1 --until 0.001",
                   "--seeds 1,1,1: seed 1 is given more than once"},
        BadCommand{"a_set_key_nested_past_any_config",
                   "check " + small() + " --set " + std::string(200, 'a') + std::string(40, '.') + "b=1",
                   "nested deeper than 32 levels"}));

TEST(BallOverrides, ABallKeyIsSetByItsIndex) {
  ScratchDir scratch;
  const CommandResult r = run_cli("check " + small() + " --set 'ball[0].mass_g=2.5'", scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mass_g = 2.5"), std::string::npos) << r.out;
}

// Every number a short run writes is a number: no field of its CSVs or JSONs reads "nan",
// "-nan" or "inf" (a value that is not one is an empty field or null).
TEST(RunFiles, NoNanOrInfInAnyCsvOrJson) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  const CommandResult r =
      run_cli("run " + small() + " --until 0.02 --quiet --out " + quoted(run.string()), scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::regex not_a_number(R"((^|[,:\[ ])-?(nan|inf)($|[,\] \n]))", std::regex::icase);
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(run)) {
    const std::string ext = e.path().extension().string();
    if (ext != ".csv" && ext != ".json") continue;
    ++files;
    std::istringstream lines(read_text(e.path()));
    int line_number = 0;
    for (std::string line; std::getline(lines, line);) {
      ++line_number;
      EXPECT_FALSE(std::regex_search(line, not_a_number)) << e.path().filename() << ":" << line_number << ": " << line;
    }
  }
  EXPECT_GE(files, 8);
}

// A snapshot reads back as written (velocities included); one cut short (fewer coordinates
// than bodies) or with a word for a number is refused with its path, never read past its end.
TEST(Snapshots, ADamagedSnapshotIsRefused) {
  ScratchDir scratch;
  HostState s;
  s.time = 0.25;
  s.powder_position = {0, 0, 0, 1e-3, 0, 0};
  s.powder_radius = {3e-4, 3e-4};
  s.temperature = {300, 300};
  s.ignition_time = {-1, -1};
  s.ball_position = {0, 2e-3, 0};
  s.ball_radius = {3e-3};
  s.powder_velocity = {0.5, -0.25, 0, 1, 2, 3};
  s.ball_velocity = {-1.5, 0, 0.125};
  const fs::path file = scratch.path() / "snapshot.vtp";
  write_vtp_snapshot(file, s);
  const HostState back = read_vtp_snapshot(file);
  EXPECT_EQ(back.powder_position, s.powder_position);
  EXPECT_EQ(back.ball_radius, s.ball_radius);
  EXPECT_EQ(back.powder_velocity, s.powder_velocity);
  EXPECT_EQ(back.ball_velocity, s.ball_velocity);
  const std::string text = read_text(file);
  auto refused = [&](const std::string& damaged, const std::string& message) {
    write_text(file, damaged);
    try {
      read_vtp_snapshot(file);
      ADD_FAILURE() << "accepted: " << message;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  const size_t coordinates = text.find("NumberOfComponents=\"3\"");
  const size_t first_row = text.find('\n', coordinates) + 1;
  refused(text.substr(0, first_row) + text.substr(text.find('\n', first_row) + 1), "3 bodies but 6 coordinates");
  std::string word = text;
  word.replace(word.find("\n0.0003\n") + 1, 6, "garbage");
  refused(word, "damaged snapshot");
}

// A damaged table in a finished run makes its report say so and exit 1, naming the file;
// a run without an ignition has no reaction.csv, and its report does not ask for one.
TEST(ReportOfADamagedRun, NamesTheDamagedTable) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(
      run_cli("run " + small() + " --until 0.004 --quiet --out " + quoted(run.string()), scratch.path()).exit_code, 0);
  const CommandResult clean = run_cli("report " + quoted(run.string()), scratch.path());
  EXPECT_EQ(clean.err.find("reaction.csv is missing"), std::string::npos) << "no ignition yet: " << clean.err;
  std::string trajectory = read_text(run / "trajectory.csv");
  write_text(run / "trajectory.csv", trajectory.substr(0, trajectory.size() - 7));  // cut mid-row
  write_text(run / "impacts.csv", std::string("\x01\xff garbage\n\x02,\x03\n"));
  const CommandResult r = run_cli("report " + quoted(run.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("is not a complete run"), std::string::npos) << r.err;
  const std::string page = read_text(run / "report.md");
  EXPECT_NE(page.find("trajectory.csv is damaged: its last line is cut short"), std::string::npos) << page;
  EXPECT_NE(page.find("impacts.csv is damaged: its first line is not a header"), std::string::npos) << page;
}

// A mean over no impacts is no number: null in summary.json, said in words in summary.txt.
TEST(RunFiles, AMeanOverNoImpactsIsNull) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(
      run_cli("run " + small() + " --until 0.004 --quiet --set output.impact_speed_threshold_m_per_s=1000 --out " +
                  quoted(run.string()),
              scratch.path())
          .exit_code,
      0);
  const std::string json = read_text(run / "summary.json"), text = read_text(run / "summary.txt");
  for (const char* key : {"mean_impact_speed_m_per_s", "impact_speed_sd_m_per_s", "mean_restitution", "restitution_sd"})
    EXPECT_NE(json.find(std::string("\"") + key + "\": null"), std::string::npos) << key << "\n" << json;
  EXPECT_NE(text.find("mean impact speed  none: no impacts counted"), std::string::npos) << text;
}

// `render` reads only the run's own snapshots: a collection that points out of the run, or
// lists none, is refused.
TEST(RenderOfADamagedRun, ReadsOnlyTheRunsOwnSnapshots) {
  if (!footage_available()) GTEST_SKIP() << "no renderer in this build";
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(
      run_cli("run " + small() + " --until 0.004 --quiet --out " + quoted(run.string()), scratch.path()).exit_code, 0);
  const std::string pvd = read_text(run / "snapshots.pvd");
  const size_t at = pvd.find("file=\"snapshots/");
  ASSERT_NE(at, std::string::npos) << pvd;
  write_text(run / "snapshots.pvd",
             pvd.substr(0, at) + "file=\"../../../../dev/zero\"" + pvd.substr(pvd.find('"', at + 6) + 1));
  const CommandResult outside = run_cli("render " + quoted(run.string()) + " --no-movies", scratch.path());
  EXPECT_EQ(outside.exit_code, 1) << outside.err;
  EXPECT_NE(outside.err.find("is not one of the run's snapshots"), std::string::npos) << outside.err;
  write_text(run / "snapshots.pvd", "garbage\n");
  const CommandResult garbage = run_cli("render " + quoted(run.string()) + " --no-movies", scratch.path());
  EXPECT_EQ(garbage.exit_code, 1) << garbage.err;
  EXPECT_NE(garbage.err.find("lists no snapshot"), std::string::npos) << garbage.err;
}

// A report of a run that did not complete writes its page but says so and exits 1.
TEST(ReportOfAnIncompleteRun, SaysSoAndExits1) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(run_cli("run " + small() + " --until 0.02 --quiet --out " + quoted(run.string()), scratch.path()).exit_code,
            0);
  fs::remove(run / "summary.json");  // as a killed run leaves it
  const CommandResult r = run_cli("report " + quoted(run.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("is not a complete run: summary.json is missing"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace millfire::test
