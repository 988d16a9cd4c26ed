#include "io/staged_directory.hpp"

#include <unistd.h>

#include <string>
#include <system_error>

namespace millfire {

namespace fs = std::filesystem;

bool holds_millfire_run(const fs::path& dir) {
  return fs::exists(dir / "config.resolved.toml") || fs::exists(dir / "summary.json");
}

namespace {

// The staging of a run of process `pid`: ".NAME.staging-PID" beside NAME.
fs::path staging_of(const fs::path& target, long pid) {
  return target.parent_path() / ("." + target.filename().string() + ".staging-" + std::to_string(pid));
}

// Stagings beside `target` whose process is gone (killed runs).
void remove_abandoned_stagings(const fs::path& target) {
  std::error_code ec;
  for (const Staging& s : stagings_beside(target))
    if (!s.running) fs::remove_all(s.path, ec);
}

fs::path normalized(fs::path target) {
  while (!target.has_filename() && target.has_parent_path() && target != target.root_path())
    target = target.parent_path();  // "runs/a/" is runs/a
  return target;
}

}  // namespace

std::vector<Staging> stagings_beside(const fs::path& given) {
  const fs::path target = normalized(given);
  const fs::path parent = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string prefix = "." + target.filename().string() + ".staging-";
  std::vector<Staging> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    found.push_back({target.parent_path() / name, std::stol(pid), fs::exists("/proc/" + pid)});
  }
  return found;
}

StagedDirectory::StagedDirectory(fs::path target, const fs::path& earlier) : target_(normalized(std::move(target))) {
  staging_ = staging_of(target_, static_cast<long>(getpid()));
  std::error_code same;
  if (fs::equivalent(earlier, staging_, same)) return;
  fs::remove_all(staging_);
  fs::rename(earlier, staging_);
  remove_abandoned_stagings(target_);
}

StagedDirectory::StagedDirectory(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) throw RunDirectoryRefused("--out: give the run directory a name");
  target_ = normalized(target_);
  if (fs::exists(target_) && !fs::is_directory(target_))
    throw RunDirectoryRefused("--out " + target_.string() + ": a file of that name exists; choose a directory");
  if (fs::is_directory(target_) && !fs::is_empty(target_) && !holds_millfire_run(target_))
    throw RunDirectoryRefused("--out " + target_.string() +
                              ": the directory holds other files and no millfire run; choose a new or empty one");
  if (!target_.parent_path().empty()) fs::create_directories(target_.parent_path());
  remove_abandoned_stagings(target_);
  staging_ = staging_of(target_, static_cast<long>(getpid()));
  fs::remove_all(staging_);
  fs::create_directory(staging_);
}

StagedDirectory::~StagedDirectory() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagedDirectory::commit() {
  if (committed_) return;
  // The earlier run steps aside under a name of its own, the staging takes the target's,
  // and only then is the earlier run removed: at no moment is NAME a mix of the two.
  const fs::path earlier = target_.parent_path() / ("." + target_.filename().string() + ".replaced-" +
                                                    std::to_string(static_cast<long>(getpid())));
  const bool replacing = fs::exists(target_);
  if (replacing) {
    fs::remove_all(earlier);
    fs::rename(target_, earlier);
  }
  fs::rename(staging_, target_);
  committed_ = true;
  if (replacing) fs::remove_all(earlier);
}

}  // namespace millfire
