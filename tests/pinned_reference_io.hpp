#pragma once
// A pinned reference (tests/reference/*.toml): a small fixed configuration, its state at a
// start step, and what the model gives there and 100 steps later. Read and written by
// host code (toml++); the comparisons are in tests/pinned_reference_test.cpp.
#include <filesystem>
#include <string>
#include <vector>

namespace millfire::test {

// Positions, velocities and forces are xyz interleaved, vial frame, the grains in their
// own numbering; SI units.
struct PinnedState {
  std::vector<double> powder_position, powder_velocity, ball_position, ball_velocity;
};

struct PinnedReference {
  std::string name;
  std::string config_toml;  // the case; motion.table_file, if any, names motion_table.csv
  std::string table_csv;    // the motion table's text (empty: none)
  long start_step = 0;      // the state is given at t = start_step * dt
  long steps = 0;           // how far the reference runs from there
  PinnedState start;
  // At the start step, after the restart's force evaluation:
  std::vector<double> powder_force, ball_force;
  double kinetic = 0, gravitational = 0, elastic = 0;  // J (gravity of the frame at that time)
  // After `steps` steps:
  PinnedState end;
  double end_kinetic = 0, end_gravitational = 0, end_elastic = 0;
};

PinnedReference read_pinned_reference(const std::filesystem::path& file);
// `header`: comment lines (without '#') written at the top of the file.
void write_pinned_reference(const std::filesystem::path& file, const PinnedReference& r,
                            const std::vector<std::string>& header);

}  // namespace millfire::test
