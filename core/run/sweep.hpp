#pragma once
// `millfire sweep`: one config over several seeds and over a list of values of one
// parameter, with the propagation figures of each run and their mean and spread.
#include <filesystem>
#include <string>
#include <vector>

#include "run/run.hpp"

namespace millfire {

struct SweepSpec {
  std::string parameter;            // dotted key, e.g. reaction.time_unit_s; empty: seeds only
  std::vector<std::string> values;  // TOML values
  std::vector<unsigned long long> seeds;
  std::vector<std::string> overrides;  // applied to every run
};

struct SweepRow {
  std::string value;
  unsigned long long seed = 0;
  RunSummary summary;
};

// Runs every (value, seed); writes OUT/sweep_runs.csv and OUT/sweep.md; returns the table.
std::vector<SweepRow> run_sweep(const std::string& config_text, const std::string& source, const SweepSpec& spec,
                                const RunOptions& options);
std::string sweep_table_markdown(const SweepSpec& spec, const std::vector<SweepRow>& rows);

}  // namespace millfire
