#pragma once
// thermal.csv, with the heat on (docs/model.md section 12): the bodies' temperatures over the
// run at a fixed interval: the grains' mean and hottest, the hottest grain not yet ignited,
// the grains at or above 873 K (the colder pyrometer's lower end), the hottest ball, the
// vial.
#include <filesystem>

#include "measure/run_observer.hpp"

namespace millfire {

class Temperatures final : public RowsOnATimeGrid {
 public:
  explicit Temperatures(double interval) : RowsOnATimeGrid(0, interval) {}
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;
};

}  // namespace millfire
