#pragma once
// A run directory that a run owns whole: its files are written into a hidden sibling
// (".NAME.staging-PID") that replaces NAME on commit(), so a rerun never mixes its files
// with an earlier run's, and a run killed on the way leaves the earlier run as it was.
// A NAME that holds files but no millfire run is refused, never replaced.
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace millfire {

class RunDirectoryRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class StagedDirectory {
 public:
  // Refuses (RunDirectoryRefused) an empty path, a file, or a non-empty directory without
  // a millfire run in it; removes the stagings that killed runs left beside it.
  explicit StagedDirectory(std::filesystem::path target);
  // Goes on with the files of an unfinished run: `earlier` (a killed run's staging beside
  // target, or target itself when its run stopped early) becomes this run's staging.
  StagedDirectory(std::filesystem::path target, const std::filesystem::path& earlier);
  ~StagedDirectory();  // without commit(): the staging is removed, the target untouched
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  const std::filesystem::path& path() const { return staging_; }  // where to write
  const std::filesystem::path& target() const { return target_; }
  void commit();  // the staging becomes the target; the earlier run, if any, is removed

 private:
  std::filesystem::path target_, staging_;
  bool committed_ = false;
};

// Whether `dir` holds a millfire run (its config.resolved.toml or summary.json).
bool holds_millfire_run(const std::filesystem::path& dir);

// The stagings that runs left beside `target` (".NAME.staging-PID"), with whether their
// process still lives.
struct Staging {
  std::filesystem::path path;
  long pid = 0;
  bool running = false;
};
std::vector<Staging> stagings_beside(const std::filesystem::path& target);

}  // namespace millfire
