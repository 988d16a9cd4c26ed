#pragma once
// One run of the model, as a user asks for it: settle, move the vial, ignite, measure,
// write the run directory and its summary.
#include <string>

#include "model/parameters.hpp"
#include "run/run_summary.hpp"

namespace millfire {

RunSummary run_case(const RunConfig& config, const RunOptions& options);

}  // namespace millfire
