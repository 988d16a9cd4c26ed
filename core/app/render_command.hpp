#pragma once
// `millfire render RUN_DIR`: re-renders the saved snapshots of a finished run with other
// cameras, without re-simulating.
#include <filesystem>
#include <string>

namespace millfire {

struct RerenderOptions {
  std::filesystem::path run_dir;
  std::filesystem::path cameras_file;  // TOML with [[camera]] or [[render.camera]]; empty: the run's cameras
  std::filesystem::path out_dir;       // empty: RUN_DIR/rerender
  bool movies = true;
};

// Returns the number of snapshots rendered; throws ConfigError / runtime_error with one line.
int rerender_run(const RerenderOptions& options);

}  // namespace millfire
