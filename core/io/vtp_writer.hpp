#pragma once
// Particle snapshots as VTK PolyData (.vtp, which ParaView opens), vial frame: positions,
// radius, temperature, ignition time, velocity and angular velocity and each body's dose
// (the energy its contacts dissipated, its share: when the state holds them) and body kind;
// plus the .pvd collection that strings them in time.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "model/host_state.hpp"

namespace millfire {

void write_vtp_snapshot(const std::filesystem::path& path, const HostState& state);
void write_pvd_collection(const std::filesystem::path& path,
                          const std::vector<std::pair<double, std::string>>& time_and_file);

// Reads back what write_vtp_snapshot wrote (for `millfire render`); throws on a bad file.
HostState read_vtp_snapshot(const std::filesystem::path& path);

}  // namespace millfire
