#pragma once
// A run directory that a run owns whole: its files are written into a hidden sibling
// (".NAME.staging-PID") that takes NAME's place on commit(), in one rename, so a rerun
// never mixes its files with an earlier run's and a run killed on the way leaves the
// earlier run as it was. Only a directory with millfire's marker (io/run_marker.hpp) is a
// run that may be replaced, and only while it holds no file that millfire did not write.
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "io/run_marker.hpp"

namespace millfire {

class RunDirectoryRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StagedDirectory {
 public:
  // Checks, before any step, everything the commit will need: refuses (RunDirectoryRefused)
  // an empty path, ".", "..", a link, a file, a name too long for its staging, a folder it
  // cannot write in, and a non-empty directory that is not a millfire run or holds files
  // millfire did not write. Removes the stagings that killed runs left beside it.
  explicit StagedDirectory(std::filesystem::path target);
  // Goes on with the files of an unfinished run: `earlier` (a killed run's staging beside
  // target, or target itself when its run stopped early) becomes this run's staging.
  StagedDirectory(std::filesystem::path target, const std::filesystem::path& earlier);
  // Without commit(): a new run's staging is removed, the target untouched; a resumed run's
  // stays, for `--resume` to go on from.
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // where to write
  const std::filesystem::path& target() const { return target_; }
  // The staging becomes the target in one step (an exchange of the two names where an
  // earlier run stands there); the earlier run's files are then removed, all but those
  // millfire did not write, which are kept in a visible folder beside, and said so.
  void commit();

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false, resumed_ = false;
};

// Puts a finished run's staging (a run killed after its last file, before its commit) in
// the target's place, as its commit would have.
void commit_finished_staging(const std::filesystem::path& target, const std::filesystem::path& staging);

// Removes the earlier runs that a commit set aside beside `target` and was killed before
// removing (stagings marked replaced): their files that millfire did not write are kept.
void remove_replaced_runs(const std::filesystem::path& target);

// Whether `dir` holds a millfire run (its marker).
bool holds_millfire_run(const std::filesystem::path& dir);

// The stagings that runs left beside `target` (".NAME.staging-PID") with millfire's marker,
// with whether their process still lives and the state their marker gives.
struct Staging {
  std::filesystem::path path;
  long pid = 0;
  bool running = false;
  RunState state = RunState::writing;
};
std::vector<Staging> stagings_beside(const std::filesystem::path& target);

}  // namespace millfire
