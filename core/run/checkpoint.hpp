#pragma once
// A run's checkpoint: checkpoint.bin in its directory, written whole (atomically) every
// output.checkpoint_interval_s of simulated time and when a signal stops the run. It holds
// the engine's state between two steps, the impacts so far, what every output and observer
// has gathered and how long each stream was; `millfire run --resume RUN_DIR` continues
// from it and gives the files the run would have given without the stop, bit for bit on
// the same backend. A checkpoint of another millfire version or another config is refused.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "model/parameters.hpp"

namespace millfire {

class CheckpointRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr const char* checkpoint_file_name = "checkpoint.bin";

struct RunCheckpoint {
  std::string written_by;  // millfire's version and the checkpoint format
  std::uint64_t config_fingerprint = 0;
  std::string config_source;  // where the run's config came from (its summary names it)
  double end_time = 0;        // s: where the run was going (its --until)
  bool render = true;         // footage asked for
  std::string backend;        // the backend that wrote it
  EngineCheckpoint engine;
  SettlingResult settling;
  double settle_wall_seconds = 0;
  std::vector<ImpactEvent> impacts;
  std::string outputs;  // RunOutputs' own record (run/run_outputs.hpp)
};

// "millfire VERSION, checkpoint format N": what this binary writes and accepts.
std::string checkpoint_writer_id();
// The config as the run resolved it, hashed: a resumed run must have the same.
std::uint64_t config_fingerprint(const RunConfig& config);

std::string checkpoint_bytes(const RunCheckpoint& checkpoint);
// Throws CheckpointRefused for a file that is damaged or of another version.
RunCheckpoint read_checkpoint(const std::filesystem::path& file);

// Where `millfire run --resume RUN_DIR` goes on from: the newest checkpoint in RUN_DIR (a
// run stopped by a signal) or in a staging beside it (a run killed outright). A staging
// whose run had written its last file when it was killed is committed first, and where
// that leaves nothing to go on with, `finished_staging` says so. Throws CheckpointRefused,
// saying why, when there is nothing to go on from.
struct ResumePoint {
  std::filesystem::path directory;  // the unfinished run's files
  RunCheckpoint checkpoint;
  bool finished_staging = false;  // a finished run was committed, and nothing is left to resume
};
ResumePoint find_resume_point(const std::filesystem::path& run_dir);

}  // namespace millfire
