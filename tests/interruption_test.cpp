// Ctrl-C and SIGTERM end a run at its current step (run/interruption.hpp): the run
// directory is whole (every file renamed from .partial, snapshots.pvd listing the
// snapshots written), its summary says "complete": false and when it stopped, and the exit
// code is 128 + the signal.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "cli_support.hpp"

namespace millfire::test {
namespace {

class Interruption : public ::testing::TestWithParam<int> {};

TEST_P(Interruption, EndsTheRunAtItsCurrentStepWithEveryFileWhole) {
  const int signal = GetParam();
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  const pid_t child = fork();
  if (child == 0) {
    const std::string out = run.string(), config = source_file("configs/small_test.toml"), cli = cli_binary();
    const std::string log = (scratch.path() / "run.log").string();
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);  // one offset for both
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    execl(cli.c_str(), cli.c_str(), "run", config.c_str(), "--until", "20", "--set", "output.progress_interval_s=0.2",
          "--out", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Once it steps (its progress line), ask it to stop.
  const fs::path log = scratch.path() / "run.log";
  for (int k = 0; k < 1200 && read_text(log).find("millfire: t = ") == std::string::npos; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_NE(read_text(log).find("millfire: t = "), std::string::npos) << read_text(log);
  kill(child, signal);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by the signal itself, not by the run";
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal);
  const std::string printed = read_text(log);
  EXPECT_NE(printed.find("millfire: interrupted at t = "), std::string::npos) << printed;

  const std::string summary = read_text(run / "summary.json");
  EXPECT_NE(summary.find("\"complete\": false"), std::string::npos) << summary;
  EXPECT_NE(summary.find(std::string("\"stopped\": \"interrupted at t = ")), std::string::npos) << summary;
  EXPECT_NE(summary.find(signal == SIGINT ? "by SIGINT" : "by SIGTERM"), std::string::npos) << summary;
  for (const char* file : {"trajectory.csv", "impacts.csv", "snapshots.pvd", "axial_histograms.csv", "summary.txt"})
    EXPECT_TRUE(fs::exists(run / file)) << file;
  for (const auto& e : fs::recursive_directory_iterator(run)) EXPECT_NE(e.path().extension(), ".partial") << e.path();
  // The run ended where it stood, far before its end time.
  const std::string rows = read_text(run / "trajectory.csv");
  EXPECT_GT(std::count(rows.begin(), rows.end(), '\n'), 2);
}

INSTANTIATE_TEST_SUITE_P(Signals, Interruption, ::testing::Values(SIGINT, SIGTERM),
                         [](const auto& info) { return info.param == SIGINT ? "Sigint" : "Sigterm"; });

}  // namespace
}  // namespace millfire::test
