// A run owns its directory (io/staged_directory.hpp): a rerun replaces an earlier run
// whole (nothing of the old run stays beside the new "complete": true), a directory that
// holds other files is refused and left as it was, a run killed on the way leaves the
// earlier run untouched, and the staging it left is cleared by the next run.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_support.hpp"

namespace millfire::test {
namespace {

std::string small_case() { return quoted(source_file("configs/small_test.toml")); }

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(RunDirectory, ARerunReplacesTheEarlierRunWhole) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  // With the reaction: reaction.csv, reversals.csv, pyrometers.csv.
  ASSERT_EQ(
      run_cli("run " + small_case() + " --until 0.015 --quiet --out " + quoted(run.string()), scratch.path()).exit_code,
      0);
  ASSERT_TRUE(fs::exists(run / "reaction.csv"));
  // Without it, into the same directory: none of them may survive.
  const CommandResult again = run_cli(
      "run " + small_case() + " --until 0.005 --quiet --set reaction.enabled=false --out " + quoted(run.string()),
      scratch.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  for (const char* stale : {"reaction.csv", "reversals.csv", "pyrometers.csv"})
    EXPECT_FALSE(fs::exists(run / stale)) << stale << " of the earlier run";
  EXPECT_NE(read_text(run / "summary.json").find("\"end_time_s\": 0.005"), std::string::npos);
  EXPECT_EQ(entries(scratch.path()), (std::vector<std::string>{"cli.stderr", "cli.stdout", "run"}))
      << "no staging or replaced run left beside it";
}

TEST(RunDirectory, ADirectoryOfOtherFilesIsRefusedAndLeftAsItWas) {
  ScratchDir scratch;
  const fs::path other = scratch.path() / "thesis";
  fs::create_directories(other);
  write_text(other / "chapter1.tex", "\\chapter{Milling}\n");
  const CommandResult r =
      run_cli("run " + small_case() + " --until 0.001 --quiet --out " + quoted(other.string()), scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out " + other.string() + ": the directory holds other files and no millfire run"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(entries(other), std::vector<std::string>{"chapter1.tex"});
}

TEST(RunDirectory, AnEmptyOutIsRefused) {
  ScratchDir scratch;
  const CommandResult r = run_cli("run " + small_case() + " --until 0.001 --quiet --out ''", scratch.path());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--out: give the run directory a name"), std::string::npos) << r.err;
}

TEST(RunDirectory, AKilledRerunLeavesTheEarlierRunAndTheNextRunClearsItsStaging) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(
      run_cli("run " + small_case() + " --until 0.005 --quiet --out " + quoted(run.string()), scratch.path()).exit_code,
      0);
  const std::string earlier = read_text(run / "summary.json");
  // A long rerun, killed once its staging exists.
  const pid_t child = fork();
  if (child == 0) {
    const std::string out = run.string(), config = source_file("configs/small_test.toml"), cli = cli_binary();
    execl(cli.c_str(), cli.c_str(), "run", config.c_str(), "--until", "5", "--quiet", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path staging = scratch.path() / (".run.staging-" + std::to_string(child));
  for (int k = 0; k < 600 && !fs::exists(staging / "config.resolved.toml"); ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_TRUE(fs::exists(staging / "config.resolved.toml")) << "the rerun's staging";
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  EXPECT_EQ(read_text(run / "summary.json"), earlier) << "the earlier run is untouched";
  EXPECT_TRUE(fs::exists(staging)) << "the killed run's staging stays until the next run";
  ASSERT_EQ(
      run_cli("run " + small_case() + " --until 0.002 --quiet --out " + quoted(run.string()), scratch.path()).exit_code,
      0);
  EXPECT_FALSE(fs::exists(staging)) << "cleared by the next run";
  EXPECT_NE(read_text(run / "summary.json").find("\"end_time_s\": 0.002"), std::string::npos);
}

}  // namespace
}  // namespace millfire::test
