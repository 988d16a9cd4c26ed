#pragma once
// The observers a run's config asks for: the measuring ones (core/measure) and the footage.
#include <filesystem>
#include <memory>
#include <vector>

#include "measure/run_observer.hpp"

namespace millfire {

// The observers a config asks for (measurements of docs/model.md section 8, footage of section 11).
std::vector<std::unique_ptr<RunObserver>> make_observers(const RunConfig& config, const VialMotion& motion,
                                                         const std::filesystem::path& run_dir, bool render);

}  // namespace millfire
