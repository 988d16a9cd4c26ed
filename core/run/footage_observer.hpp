#pragma once
// The run's high-speed cameras (docs/model.md section 11): frames at each camera's rate, from
// host copies made only when a frame is due. Host code only (render/ knows no Kokkos).
#include <memory>

#include "measure/run_observer.hpp"

namespace millfire {

// Null when the config disables footage or the renderer is not built in.
// Preset cameras (top, lateral) frame the vial's mean pose over a cycle, so that the whole
// stroke stays in the picture wherever the footage starts.
std::unique_ptr<RunObserver> make_footage_observer(const RunConfig& config, const VialMotion& motion,
                                                   const std::filesystem::path& run_dir);

bool footage_available();  // render/ compiled in, and the default backend (OSMesa) can be opened here

// Every key of the config's cameras checked as a run checks them (ConfigError naming the
// key), for `millfire check` and before a run's first step; nothing without a renderer.
void check_cameras(const RunConfig& config);

}  // namespace millfire
