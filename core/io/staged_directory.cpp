#include "io/staged_directory.hpp"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "io/kill_point.hpp"

namespace millfire {

namespace fs = std::filesystem;

bool holds_millfire_run(const fs::path& dir) { return read_run_marker(dir).has_value(); }

namespace {

constexpr size_t longest_suffix = 20;  // ".staging-PID" and ".kept-files-PID" beside NAME

// The staging of a run of process `pid`: ".NAME.staging-PID" beside NAME.
fs::path staging_of(const fs::path& target, long pid) {
  return target.parent_path() / ("." + target.filename().string() + ".staging-" + std::to_string(pid));
}

fs::path parent_of(const fs::path& target) {
  return target.parent_path().empty() ? fs::path(".") : target.parent_path();
}

bool exists_here(const fs::path& p) {
  std::error_code ec;
  return fs::exists(fs::symlink_status(p, ec));
}

// Removes what millfire wrote in `dir` (an earlier run, a killed run's staging); what is
// left, a user's own files, goes to a visible folder beside `target`, and stderr says so.
void remove_run_files(const fs::path& dir, const RunMarker& marker, const fs::path& target) {
  if (remove_millfire_files(dir, marker)) return;
  const fs::path kept = target.parent_path() /
                        (target.filename().string() + ".kept-files-" + std::to_string(static_cast<long>(getpid())));
  std::error_code ec;
  fs::rename(dir, kept, ec);
  std::fprintf(stderr, "millfire: files that millfire did not write were in %s; they are kept in %s\n",
               dir.string().c_str(), (ec ? dir : kept).string().c_str());
}

// Stagings beside `target` whose process is gone (killed runs).
void remove_abandoned_stagings(const fs::path& target) {
  for (const Staging& s : stagings_beside(target)) {
    if (s.running) continue;
    if (const auto marker = read_run_marker(s.path)) remove_run_files(s.path, *marker, target);
  }
}

fs::path normalized(fs::path target) {
  while (!target.has_filename() && target.has_parent_path() && target != target.root_path())
    target = target.parent_path();  // "runs/a/" is runs/a
  return target;
}

std::string listed(const std::vector<std::string>& names) {
  std::string text;
  for (size_t k = 0; k < names.size() && k < 3; ++k) text += (k ? ", " : "") + names[k];
  if (names.size() > 3) text += ", and " + std::to_string(names.size() - 3) + " more";
  return text;
}

// Everything the commit will need, checked before the run's first step.
void check_target(const fs::path& target) {
  const std::string out = "--out " + target.string();
  const std::string name = target.filename().string();
  if (name.empty() || name == "." || name == "..")
    throw RunDirectoryRefused(out + ": name the run directory itself (not . or ..)");
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (fs::is_symlink(st))
    throw RunDirectoryRefused(out + ": a symbolic link stands there; give the directory's own path");
  if (fs::exists(st) && !fs::is_directory(st))
    throw RunDirectoryRefused(out + ": a file of that name exists; choose a directory");
  if (!target.parent_path().empty()) {
    fs::create_directories(target.parent_path(), ec);
    if (ec) throw RunDirectoryRefused(out + ": its folder cannot be made (" + ec.message() + ")");
  }
  const fs::path parent = parent_of(target);
  const long name_max = ::pathconf(parent.c_str(), _PC_NAME_MAX);
  if (name.size() + longest_suffix > static_cast<size_t>(name_max > 0 ? name_max : 255))
    throw RunDirectoryRefused(out + ": the name is too long for its staging beside it; give at most " +
                              std::to_string((name_max > 0 ? name_max : 255) - static_cast<long>(longest_suffix)) +
                              " characters");
  if (::access(parent.c_str(), W_OK | X_OK) != 0)
    throw RunDirectoryRefused(out + ": cannot write in " + parent.string() + " (" + std::strerror(errno) + ")");
  if (!fs::is_directory(st) || fs::is_empty(target, ec)) return;
  const auto marker = read_run_marker(target);
  if (!marker)
    throw RunDirectoryRefused(out +
                              ": the directory holds other files and no millfire run (no .millfire-run marker); "
                              "move its files away, or choose a new or empty directory");
  const std::vector<std::string> foreign = unlisted_files(target, *marker);
  if (!foreign.empty())
    throw RunDirectoryRefused(out + ": the run there holds files that millfire did not write (" + listed(foreign) +
                              "); move them out, or choose another directory");
}

// Renames `from` to `to`, atomically exchanging the two where `to` exists. Returns false
// where the filesystem cannot exchange.
bool exchange_or_rename(const fs::path& from, const fs::path& to, bool exchange) {
  const unsigned flags = exchange ? RENAME_EXCHANGE : RENAME_NOREPLACE;
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), flags) == 0) return true;
  if (errno == EINVAL || errno == ENOSYS) return false;
  throw std::system_error(errno, std::generic_category(), "cannot move " + from.string() + " to " + to.string());
}

// The commit of `staging` into `target`: marked whole, then put in target's place in one
// step; an earlier run there is marked replaced first, and removed after.
void put_in_place(const fs::path& staging, const fs::path& target) {
  RunMarker mine = read_run_marker(staging).value_or(RunMarker{});
  const std::vector<std::string> kept = mine.kept;
  mine.state = RunState::whole;
  mine.files.clear();
  for (const std::string& f : files_within(staging))
    if (std::find(kept.begin(), kept.end(), f) == kept.end()) mine.files.push_back(f);
  mine.kept.clear();
  write_run_marker(staging, mine);
  kill_point("commit:staging-whole");
  std::optional<RunMarker> earlier = read_run_marker(target);
  if (earlier) {
    earlier->state = RunState::replaced;
    write_run_marker(target, *earlier);
    kill_point("commit:earlier-marked-replaced");
  }
  const bool replacing = exists_here(target);
  if (!exchange_or_rename(staging, target, replacing)) {
    // A filesystem without RENAME_EXCHANGE: the earlier run steps aside first.
    if (replacing) fs::rename(target, staging.string() + "-replaced");
    fs::rename(staging, target);
    if (replacing) fs::rename(staging.string() + "-replaced", staging);
  }
  kill_point("commit:exchanged");
  if (replacing && earlier)
    remove_run_files(staging, *earlier, target);
  else if (replacing)
    fs::remove_all(staging);  // an empty directory stood there
  kill_point("commit:done");
}

}  // namespace

std::vector<Staging> stagings_beside(const fs::path& given) {
  const fs::path target = normalized(given);
  const std::string prefix = "." + target.filename().string() + ".staging-";
  std::vector<Staging> found;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(parent_of(target), ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind(prefix, 0) != 0 || !fs::is_directory(entry.symlink_status(ec))) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.empty() || pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const fs::path path = target.parent_path() / name;
    const auto marker = read_run_marker(path);
    if (!marker) continue;  // not millfire's
    found.push_back({path, std::stol(pid), fs::exists("/proc/" + pid), marker->state});
  }
  return found;
}

StagedDirectory::StagedDirectory(fs::path target, const fs::path& earlier)
    : target_(normalized(std::move(target))), resumed_(true) {
  staging_ = staging_of(target_, static_cast<long>(getpid()));
  std::error_code same;
  if (!fs::equivalent(earlier, staging_, same)) {
    // The run goes on in the earlier files; what the user put there stays theirs.
    RunMarker marker = read_run_marker(earlier).value_or(RunMarker{});
    if (marker.state != RunState::writing) marker.kept = unlisted_files(earlier, marker);
    marker.state = RunState::writing;
    marker.files.clear();
    write_run_marker(earlier, marker);
    fs::rename(earlier, staging_);
  }
  remove_abandoned_stagings(target_);
}

StagedDirectory::StagedDirectory(fs::path target) : target_(std::move(target)) {
  if (target_.empty()) throw RunDirectoryRefused("--out: give the run directory a name");
  target_ = normalized(target_);
  check_target(target_);
  remove_abandoned_stagings(target_);
  staging_ = staging_of(target_, static_cast<long>(getpid()));
  std::error_code ec;
  if (exists_here(staging_)) fs::remove_all(staging_);  // this process's own, from an earlier run of it
  fs::create_directory(staging_);
  write_run_marker(staging_, RunMarker{});
}

StagedDirectory::~StagedDirectory() {
  if (committed_ || resumed_) return;
  if (const auto marker = read_run_marker(staging_)) {
    std::error_code ec;
    if (marker->kept.empty())
      fs::remove_all(staging_, ec);
    else
      remove_run_files(staging_, *marker, target_);
  }
}

void StagedDirectory::commit() {
  if (committed_) return;
  put_in_place(staging_, target_);
  committed_ = true;
}

void remove_replaced_runs(const fs::path& target) {
  for (const Staging& s : stagings_beside(target))
    if (!s.running && s.state == RunState::replaced)
      if (const auto marker = read_run_marker(s.path)) remove_run_files(s.path, *marker, normalized(target));
}

void commit_finished_staging(const fs::path& target, const fs::path& staging) {
  put_in_place(staging, normalized(target));
}

}  // namespace millfire
