// A run killed outright (SIGKILL) after a checkpoint, or stopped by Ctrl-C, and then
// `millfire run --resume`d gives the files of the same run uninterrupted, byte for byte
// (summary.* less their wall times), on Serial and on OpenMP: trajectory, impacts,
// snapshots, reaction, histograms, pyrometers, the footage's frames and movie. A checkpoint
// of another config or version, a damaged one, or none is refused with one line, exit 2.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <map>
#include <thread>

#include "cli_support.hpp"
#include "run/footage_observer.hpp"

namespace millfire::test {
namespace {

// The small case for 0.1 s with a checkpoint every 10 ms, and a small camera over most of
// it with two sub-frames per frame (so a checkpoint must wait for a frame to end).
std::vector<std::string> run_arguments(const std::string& backend, const fs::path& out) {
  std::vector<std::string> a = {"run",       source_file("configs/small_test.toml"),
                                "--backend", backend,
                                "--until",   "0.1",
                                "--out",     out.string(),
                                "--set",     "output.checkpoint_interval_s=0.01",
                                "--set",     "output.progress_interval_s=0.05"};
  // The heat's temperatures are engine state too: a hot vial moves them.
  for (const char* s : {"thermal.enabled=true", "thermal.vial_temperature_K=800"}) {
    a.push_back("--set");
    a.push_back(s);
  }
  if (footage_available())
    for (const char* s :
         {"render.enabled=true", "render.movies=true", "render.start_time_s=0.005", "render.end_time_s=0.095",
          "render.camera=[{name = \"top\", preset = \"top\", fps = 1000, width_px = 64, height_px = 48, "
          "motion_blur_subframes = 2}]"}) {
      a.push_back("--set");
      a.push_back(s);
    }
  return a;
}

// Starts millfire with `arguments`, its output into `log`.
pid_t start(const std::vector<std::string>& arguments, const fs::path& log) {
  const pid_t child = fork();
  if (child == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    const std::string cli = cli_binary();
    std::vector<char*> argv = {const_cast<char*>(cli.c_str())};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(cli.c_str(), argv.data());
    _exit(127);
  }
  return child;
}

int wait_for(pid_t child) {
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Every file under `dir` by its relative path; summary.* without the lines of wall times and
// of the steps the thread governor ran on one thread (it times the steps).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string name = fs::relative(e.path(), dir).string();
    std::string text = read_text(e.path());
    if (name.rfind("summary.", 0) == 0) {
      std::string kept, line;
      std::istringstream lines(text);
      while (std::getline(lines, line))
        if (line.find("wall") == std::string::npos && line.find("second") == std::string::npos &&
            line.find("the time went") == std::string::npos && line.find("steps/s") == std::string::npos &&
            line.find("one_thread") == std::string::npos && line.find("one for") == std::string::npos)
          kept += line + "\n";
      text = kept;
    }
    files[name] = text;
  }
  return files;
}

void expect_same_files(const fs::path& expected, const fs::path& got) {
  const auto a = files_of(expected), b = files_of(got);
  for (const auto& [name, text] : a) {
    const auto it = b.find(name);
    if (it == b.end()) {
      ADD_FAILURE() << name << " is missing after the resume";
      continue;
    }
    EXPECT_TRUE(it->second == text) << name << " differs after the resume"
                                    << (name.rfind("summary.", 0) == 0 ? ":\n" + text + "\n---\n" + it->second : "");
  }
  for (const auto& [name, text] : b) EXPECT_TRUE(a.count(name)) << name << " is left over after the resume";
}

class RunResume : public ::testing::TestWithParam<std::string> {};

TEST_P(RunResume, AKilledRunGoesOnToTheSameBits) {
  const std::string backend = GetParam();
  ScratchDir scratch;
  const fs::path whole = scratch.path() / "whole", killed = scratch.path() / "killed";
  ASSERT_EQ(wait_for(start(run_arguments(backend, whole), scratch.path() / "whole.log")), 0)
      << read_text(scratch.path() / "whole.log");
  EXPECT_FALSE(fs::exists(whole / "checkpoint.bin")) << "a finished run keeps no checkpoint";

  // SIGKILL 50 ms after the first checkpoint is in its staging: what the run wrote after
  // it is cut off on resuming.
  const pid_t child = start(run_arguments(backend, killed), scratch.path() / "killed.log");
  const fs::path checkpoint = scratch.path() / (".killed.staging-" + std::to_string(child)) / "checkpoint.bin";
  for (int k = 0; k < 6000 && !fs::exists(checkpoint); ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(fs::exists(checkpoint)) << read_text(scratch.path() / "killed.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(child, SIGKILL);
  EXPECT_EQ(wait_for(child), 128 + SIGKILL)
      << "the run ended before the kill: " << read_text(scratch.path() / "killed.log");
  EXPECT_FALSE(fs::exists(killed / "summary.json"));

  const CommandResult resumed =
      run_cli("run --resume " + quoted(killed.string()) + " --backend " + backend, scratch.path());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  // From a checkpoint at k x 10 ms, or at the end of the frame exposed then.
  EXPECT_NE(resumed.out.find("millfire: resumed at t = 0.0"), std::string::npos) << resumed.out;
  expect_same_files(whole, killed);
  if (footage_available()) {
    EXPECT_TRUE(fs::exists(killed / "frames" / "top" / "frame_000030.png"));
  }
  for (const auto& e : fs::directory_iterator(scratch.path()))
    EXPECT_EQ(e.path().filename().string().find(".killed.staging"), std::string::npos) << "a staging is left";
}

TEST_P(RunResume, AnInterruptedRunGoesOnToTheSameBits) {
  const std::string backend = GetParam();
  ScratchDir scratch;
  const fs::path whole = scratch.path() / "whole", stopped = scratch.path() / "stopped";
  ASSERT_EQ(wait_for(start(run_arguments(backend, whole), scratch.path() / "whole.log")), 0);
  const fs::path log = scratch.path() / "stopped.log";
  const pid_t child = start(run_arguments(backend, stopped), log);
  for (int k = 0; k < 6000 && read_text(log).find("millfire: t = ") == std::string::npos; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(child, SIGINT);
  ASSERT_EQ(wait_for(child), 128 + SIGINT) << read_text(log);
  EXPECT_NE(read_text(log).find("`millfire run --resume` goes on from here"), std::string::npos) << read_text(log);
  EXPECT_TRUE(fs::exists(stopped / "checkpoint.bin"));
  EXPECT_NE(read_text(stopped / "summary.json").find("\"complete\": false"), std::string::npos);

  const CommandResult resumed =
      run_cli("run --resume " + quoted(stopped.string()) + " --backend " + backend, scratch.path());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out << resumed.err;
  expect_same_files(whole, stopped);
}

TEST_P(RunResume, CheckpointsChangeNoResult) {
  const std::string backend = GetParam();
  ScratchDir scratch;
  const fs::path with = scratch.path() / "with", without = scratch.path() / "without";
  ASSERT_EQ(wait_for(start(run_arguments(backend, with), scratch.path() / "with.log")), 0);
  auto no_checkpoints = run_arguments(backend, without);
  no_checkpoints.push_back("--set");
  no_checkpoints.push_back("output.checkpoint_interval_s=0");
  ASSERT_EQ(wait_for(start(no_checkpoints, scratch.path() / "without.log")), 0);
  auto a = files_of(with), b = files_of(without);
  a.erase("config.resolved.toml"), b.erase("config.resolved.toml");  // the interval itself
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, text] : a) EXPECT_TRUE(b.count(name) && b[name] == text) << name;
}

INSTANTIATE_TEST_SUITE_P(Backends, RunResume, ::testing::Values("serial", "openmp"),
                         [](const auto& info) { return info.param == "serial" ? "Serial" : "OpenMP"; });

// A run stopped by SIGINT, to resume in the refusal tests below.
class ResumeRefused : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path log = scratch_.path() / "stopped.log";
    std::vector<std::string> a = {
        "run",   source_file("configs/small_test.toml"), "--until", "5", "--out", run().string(),
        "--set", "output.progress_interval_s=0.05"};
    const pid_t child = start(a, log);
    for (int k = 0; k < 6000 && read_text(log).find("millfire: t = ") == std::string::npos; ++k)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    kill(child, SIGTERM);
    ASSERT_EQ(wait_for(child), 128 + SIGTERM) << read_text(log);
    ASSERT_TRUE(fs::exists(run() / "checkpoint.bin"));
  }
  fs::path run() const { return scratch_.path() / "stopped"; }
  CommandResult resume(const std::string& extra = "") {
    return run_cli("run --resume " + quoted(run().string()) + " " + extra, scratch_.path());
  }
  void expect_refused(const CommandResult& r, const std::string& says) {
    EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  ScratchDir scratch_;
};

TEST_F(ResumeRefused, AnEditedConfig) {
  std::string config = read_text(run() / "config.resolved.toml");
  const size_t at = config.find("seed = 7");
  ASSERT_NE(at, std::string::npos) << config;
  config.replace(at, 8, "seed = 8");
  write_text(run() / "config.resolved.toml", config);
  expect_refused(resume(), "is not the config the checkpoint was written with");
}

TEST_F(ResumeRefused, AnotherVersion) {
  std::string bytes = read_text(run() / "checkpoint.bin");
  const size_t at = bytes.find("checkpoint format ");
  ASSERT_NE(at, std::string::npos);
  // The format's first digit changed to another: the number another version writes.
  bytes[at + 18] = bytes[at + 18] == '1' ? '2' : '1';
  size_t end = at + 18;
  while (end < bytes.size() && std::isdigit(static_cast<unsigned char>(bytes[end]))) ++end;
  write_text(run() / "checkpoint.bin", bytes);
  expect_refused(resume(), bytes.substr(at, end - at));
}

TEST_F(ResumeRefused, ADamagedOrMissingCheckpoint) {
  const std::string bytes = read_text(run() / "checkpoint.bin");
  write_text(run() / "checkpoint.bin", bytes.substr(0, bytes.size() / 2));
  expect_refused(resume(), "damaged");
  fs::remove(run() / "checkpoint.bin");
  expect_refused(resume(), "no checkpoint there or beside it");
}

TEST_F(ResumeRefused, OptionsThatWouldChangeTheRun) {
  expect_refused(resume("--until 1"), "give no CONFIG, --out, --set or --until");
  expect_refused(resume("--set run.seed=3"), "give no CONFIG, --out, --set or --until");
  expect_refused(resume("--out elsewhere"), "give no CONFIG, --out, --set or --until");
}

TEST_F(ResumeRefused, AFinishedRun) {
  const CommandResult finished =
      run_cli("run " + quoted(source_file("configs/small_test.toml")) + " --quiet --until 0.002 --out " +
                  quoted((scratch_.path() / "done").string()),
              scratch_.path());
  ASSERT_EQ(finished.exit_code, 0) << finished.err;
  const CommandResult r = run_cli("run --resume " + quoted((scratch_.path() / "done").string()), scratch_.path());
  expect_refused(r, "the run there is finished");
}

}  // namespace
}  // namespace millfire::test
