#pragma once
// What makes a directory a millfire run: the marker `.millfire-run` that millfire alone
// writes, with its format, the run directory's state and the list of every file millfire
// wrote there, closed by a checksum. A run is replaced, and a killed run's staging removed,
// only file by listed file: a file that millfire did not write is never removed.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace millfire {

inline constexpr const char* run_marker_name = ".millfire-run";

enum class RunState {
  writing,   // a staging that a run is writing
  whole,     // every file whole: the run directory, or a staging ready to take its place
  replaced,  // an earlier run that a commit has set aside, to be removed
};

struct RunMarker {
  RunState state = RunState::writing;
  std::vector<std::string> files;  // what millfire wrote, relative, '/' between folders
  std::vector<std::string> kept;   // writing: files of the user's that a resumed run carries
};

// The marker of `dir`, or nothing where it has none or one that is not millfire's whole.
std::optional<RunMarker> read_run_marker(const std::filesystem::path& dir);
// Written atomically.
void write_run_marker(const std::filesystem::path& dir, const RunMarker& marker);

// Every file under `dir` but the marker (links as files, never followed), relative.
std::vector<std::string> files_within(const std::filesystem::path& dir);
// The symbolic links under `dir`, relative: millfire makes none, and writes or reads
// through none.
std::vector<std::string> links_within(const std::filesystem::path& dir);
// The files under `dir` that its marker does not list: a user's own.
std::vector<std::string> unlisted_files(const std::filesystem::path& dir, const RunMarker& marker);
// Adds files that a later command wrote into a whole run (a report, a re-render).
void record_in_run(const std::filesystem::path& dir, const std::vector<std::string>& files);
// Adds `file`, which a sweep or a calibration wrote inside a run directory (the main job's
// seeds in RUN/seeds/), to that run's marker: the nearest folder above it with one.
void record_in_enclosing_run(const std::filesystem::path& file);
// Removes millfire's files (a writing staging's: all but the kept ones; otherwise the
// listed ones), the folders they leave empty and the marker; `dir` goes only where nothing
// else is left in it. Returns whether `dir` is gone.
bool remove_millfire_files(const std::filesystem::path& dir, const RunMarker& marker);

}  // namespace millfire
