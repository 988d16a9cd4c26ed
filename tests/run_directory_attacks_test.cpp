// A run directory under attack (docs/reliability.md): a user's files are never removed, no
// file is written through a link, a damaged checkpoint or sweep record is never trusted, a
// kill at any point of a run's end leaves the earlier run, the new one or a staging that
// `--resume` finishes, and a directory the run could not commit is refused before its first
// step. Each test makes the attack, then checks the promise.
#include <unistd.h>

#include <algorithm>
#include <map>
#include <set>

#include "cli_support.hpp"
#include "io/atomic_file.hpp"
#include "io/run_marker.hpp"
#include "io/staged_directory.hpp"
#include "run/footage_observer.hpp"

namespace millfire::test {
namespace {

std::string small_case() { return quoted(source_file("configs/small_test.toml")); }

CommandResult run_small(const fs::path& out, const std::string& extra, const fs::path& scratch,
                        const std::string& environment = "") {
  return run_cli("run " + small_case() + " --quiet --out " + quoted(out.string()) + " " + extra, scratch, environment);
}

// Every file under `dir` with its bytes, the summaries' wall times aside.
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[e.path().lexically_relative(dir).string()] = read_text(e.path());
  for (const char* timed : {"summary.txt", "summary.json", ".millfire-run"}) files.erase(timed);
  return files;
}

std::set<std::string> hidden_beside(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().front() == '.') names.insert(e.path().filename().string());
  return names;
}

void flip_a_bit(const fs::path& file, double at) {
  std::string bytes = read_text(file);
  bytes[static_cast<size_t>(at * static_cast<double>(bytes.size()))] ^= 0x04;
  write_text(file, bytes);
}

TEST(RunDirectoryAttacks, AFileNamedAsARunsDoesNotMakeAUsersDirectoryARun) {
  ScratchDir scratch;
  const fs::path proj = scratch.path() / "proj";
  fs::create_directories(proj);
  write_text(proj / "summary.json", "{}");
  write_text(proj / "config.resolved.toml", "");
  write_text(proj / "thesis.tex", "x\n");
  const CommandResult r = run_small(proj, "--until 0.005", scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("holds other files and no millfire run"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(proj / "thesis.tex"), "x\n");
  EXPECT_EQ(read_text(proj / "summary.json"), "{}");
}

TEST(RunDirectoryAttacks, ARunThatHoldsAUsersFileIsNotReplaced) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(run_small(run, "--until 0.003", scratch.path()).exit_code, 0);
  write_text(run / "notes.txt", "mine\n");
  const CommandResult r = run_small(run, "--until 0.003", scratch.path());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("holds files that millfire did not write (notes.txt)"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(read_text(run / "notes.txt"), "mine\n");
  // A report's files and a sweep's inside the run (the main job's seeds) are millfire's:
  // the run is replaced whole.
  fs::remove(run / "notes.txt");
  ASSERT_EQ(run_cli("sweep " + small_case() + " --seeds 2 --until 0.002 --out " + quoted((run / "seeds").string()),
                    scratch.path())
                .exit_code,
            0);
  run_cli("report " + quoted(run.string()) + " --seeds-dir " + quoted((run / "seeds").string()), scratch.path());
  ASSERT_TRUE(fs::exists(run / "report.html"));
  const CommandResult rerun = run_small(run, "--until 0.002", scratch.path());
  EXPECT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_FALSE(fs::exists(run / "report.html"));
  EXPECT_FALSE(fs::exists(run / "seeds"));
}

TEST(RunDirectoryAttacks, AFileAddedToTheEarlierRunWhileANewOneRunsIsKept) {
  ScratchDir scratch;
  const fs::path target = scratch.path() / "run";
  {
    StagedDirectory first(target);
    write_file_atomically(first.path() / "trajectory.csv", "t\n");
    first.commit();
  }
  StagedDirectory second(target);  // checked: the earlier run holds only millfire's files
  write_text(target / "added.txt", "mine\n");
  write_file_atomically(second.path() / "trajectory.csv", "t2\n");
  second.commit();
  EXPECT_EQ(read_text(target / "trajectory.csv"), "t2\n");
  EXPECT_FALSE(fs::exists(target / "added.txt"));
  const fs::path kept = scratch.path() / ("run.kept-files-" + std::to_string(getpid()));
  EXPECT_EQ(read_text(kept / "added.txt"), "mine\n") << "kept beside, never removed";
  EXPECT_FALSE(fs::exists(kept / "trajectory.csv"));
}

TEST(RunDirectoryAttacks, NoFileIsWrittenThroughALink) {
  ScratchDir scratch;
  const fs::path victim = scratch.path() / "victim";
  write_text(victim, "secret\n");
  fs::create_symlink(victim, scratch.path() / "out.txt.partial");
  write_file_atomically(scratch.path() / "out.txt", "new\n");
  EXPECT_EQ(read_text(victim), "secret\n");
  EXPECT_FALSE(fs::is_symlink(scratch.path() / "out.txt"));
  EXPECT_EQ(read_text(scratch.path() / "out.txt"), "new\n");

  const fs::path run = scratch.path() / "run";
  ASSERT_EQ(run_small(run, "--until 0.003", scratch.path()).exit_code, 0);
  fs::create_symlink(victim, run / "report.html.partial");
  const CommandResult report = run_cli("report " + quoted(run.string()), scratch.path());
  EXPECT_EQ(report.exit_code, 2) << report.err;
  EXPECT_NE(report.err.find("report.html.partial is a symbolic link"), std::string::npos) << report.err;
  EXPECT_EQ(read_text(victim), "secret\n");
}

// A run stopped by SIGTERM with its checkpoint, and the uninterrupted run beside it.
class DamagedCheckpoint : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(run_small(whole(), "--until 0.03 --set output.checkpoint_interval_s=0.01", scratch_.path()).exit_code, 0);
    const CommandResult stopped = run_small(run(), "--until 0.03 --set output.checkpoint_interval_s=0.01",
                                            scratch_.path(), "MILLFIRE_TEST_TERM_AT=checkpoint:written setsid -w");
    ASSERT_EQ(stopped.exit_code, 128 + SIGTERM) << stopped.err;
    ASSERT_TRUE(fs::exists(run() / "checkpoint.bin"));
    good_ = read_text(run() / "checkpoint.bin");
  }
  fs::path run() const { return scratch_.path() / "stopped"; }
  fs::path whole() const { return scratch_.path() / "whole"; }
  CommandResult resume() { return run_cli("run --quiet --resume " + quoted(run().string()), scratch_.path()); }
  ScratchDir scratch_;
  std::string good_;
};

TEST_F(DamagedCheckpoint, IsRefusedInOneLineBeforeAnyByteIsUsedAndTheRunStaysResumable) {
  for (double at : {0.25, 0.5, 1 - 1.5 / static_cast<double>(good_.size())}) {  // the last: in the seal
    write_text(run() / "checkpoint.bin", good_);
    flip_a_bit(run() / "checkpoint.bin", at);
    const CommandResult r = resume();
    EXPECT_EQ(r.exit_code, 2) << at << ": " << r.err;
    EXPECT_NE(r.err.find("checkpoint.bin: damaged"), std::string::npos) << at << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_TRUE(fs::exists(run() / "trajectory.csv")) << "the stopped run is left as it was";
  }
  write_text(run() / "checkpoint.bin", good_.substr(0, good_.size() - 1) + "x" + "y");
  EXPECT_EQ(resume().exit_code, 2) << "grown by a byte";
  write_text(run() / "checkpoint.bin", good_);
  const CommandResult r = resume();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(files_of(run()), files_of(whole())) << "resumed to the uninterrupted run's files";
}

TEST_F(DamagedCheckpoint, AResumeNeverWritesThroughALinkInTheRun) {
  const fs::path victim = scratch_.path() / "victim";
  write_text(victim, "secret\n");
  fs::create_symlink(victim, run() / "summary.txt.partial");
  const CommandResult r = resume();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("summary.txt.partial in the run is a symbolic link"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(victim), "secret\n");
}

TEST(SweepRecords, ADamagedRecordIsRunAgainNeverTrusted) {
  ScratchDir scratch;
  const std::string sweep =
      "sweep " + small_case() + " --seeds 1-2 --until 0.004 --out " + quoted((scratch.path() / "sweep").string());
  ASSERT_EQ(run_cli(sweep, scratch.path()).exit_code, 0);
  auto rows = [&] {  // sweep_runs.csv less its wall-time column
    std::string csv = read_text(scratch.path() / "sweep" / "sweep_runs.csv"), out;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  const std::string clean = rows();
  std::vector<fs::path> records;
  for (const auto& e : fs::directory_iterator(scratch.path() / "sweep" / "runs")) records.push_back(e.path());
  ASSERT_EQ(records.size(), 2u);
  flip_a_bit(records.front(), 0.6);
  const CommandResult again = run_cli(sweep, scratch.path());
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.err.find("damaged (its checksum does not match"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("the run is done again"), std::string::npos) << again.err;
  EXPECT_EQ(rows(), clean);
}

// Killed (SIGKILL) at each named point of a rerun's end: the directory shows the earlier
// run or the new one, never neither and never a mix, and `--resume` gives the new run's
// files, leaving no staging beside.
TEST(RunDirectoryAttacks, AKillAtAnyPointOfTheEndLeavesTheOldRunTheNewOrAStagingThatResumeFinishes) {
  ScratchDir scratch;
  const fs::path reference = scratch.path() / "reference", run = scratch.path() / "run";
  const std::string rerun = "--until 0.02 --set output.checkpoint_interval_s=0.01";  // a checkpoint to
                                                                                     // resume
                                                                                     // from
  ASSERT_EQ(run_small(reference, rerun, scratch.path()).exit_code, 0);
  const std::map<std::string, std::string> new_run = files_of(reference);
  for (const char* point :
       {"finish:begin", "finish:summary-written", "finish:checkpoint-removed", "commit:staging-whole",
        "commit:earlier-marked-replaced", "commit:exchanged", "commit:done"}) {
    SCOPED_TRACE(point);
    fs::remove_all(run);
    ASSERT_EQ(run_small(run, "--until 0.01", scratch.path()).exit_code, 0);
    const std::map<std::string, std::string> old_run = files_of(run);
    const CommandResult killed = run_small(run, rerun, scratch.path(), std::string("MILLFIRE_TEST_KILL_AT=") + point);
    EXPECT_TRUE(killed.exit_code == -1 || killed.exit_code == 128 + SIGKILL) << "killed: " << killed.err;
    const auto seen = files_of(run);
    EXPECT_TRUE(seen == old_run || seen == new_run) << "the old run or the new, whole";
    const CommandResult resumed = run_cli("run --quiet --resume " + quoted(run.string()), scratch.path());
    if (seen == new_run) {
      EXPECT_EQ(resumed.exit_code, 2) << resumed.err;
      EXPECT_NE(resumed.err.find("the run there is finished"), std::string::npos) << resumed.err;
    } else {
      EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
    }
    EXPECT_EQ(files_of(run), new_run);
    EXPECT_NE(read_text(run / "summary.json").find("\"complete\": true"), std::string::npos);
    EXPECT_FALSE(fs::exists(run / "checkpoint.bin"));
    EXPECT_TRUE(hidden_beside(scratch.path()).empty()) << *hidden_beside(scratch.path()).begin();
  }
}

// SIGTERM to the run's whole process group after its last step, as it writes its footage:
// the run finishes, movies included, and says so with exit code 0.
TEST(RunDirectoryAttacks, ASignalAfterTheLastStepLetsTheRunFinishAndSaySo) {
  ScratchDir scratch;
  const fs::path run = scratch.path() / "run";
  const CommandResult r = run_small(run,
                                    "--until 0.02 --set render.enabled=true --set render.movies=true "
                                    "--set render.start_time_s=0 --set 'render.camera=[{name = \"top\", "
                                    "preset = \"top\", fps = 1000, width_px = 64, height_px = 48}]'",
                                    scratch.path(), "MILLFIRE_TEST_TERM_AT=finish:begin setsid -w");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("SIGTERM came after the last step; the run finished"), std::string::npos) << r.err;
  EXPECT_NE(read_text(run / "summary.json").find("\"complete\": true"), std::string::npos);
  for (const auto& e : fs::recursive_directory_iterator(run))
    EXPECT_EQ(e.path().string().find(".partial"), std::string::npos) << e.path();
  if (footage_available() && std::system("command -v ffmpeg > /dev/null") == 0) {
    EXPECT_TRUE(fs::exists(run / "top.mp4")) << "the encoder is not in the signalled group";
  }
}

TEST(RunDirectoryAttacks, AnOutThatCannotBeCommittedIsRefusedBeforeTheFirstStep) {
  ScratchDir scratch;
  fs::create_symlink(scratch.path() / "nowhere", scratch.path() / "dangling");
  const std::string in = scratch.path().string() + "/";
  const std::map<std::string, std::string> outs = {
      {in + ".", "name the run directory itself"},
      {in + "dangling", "a symbolic link stands there"},
      {in + std::string(248, 'n'), "the name is too long for its staging"},
  };
  for (const auto& [out, says] : outs) {
    const CommandResult r = run_cli("run " + small_case() + " --until 5 --out " + quoted(out), scratch.path());
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    EXPECT_EQ(r.out.find("settled"), std::string::npos) << "refused before the settling: " << r.out;
  }
}

}  // namespace
}  // namespace millfire::test
