#pragma once
// thermal.csv, with the heat on (docs/model.md section 12): the bodies' temperatures over the
// run at a fixed interval: the grains' mean and hottest, the hottest grain not yet ignited,
// the grains at or above 873 K (the colder pyrometer's lower end), the hottest ball, the
// vial.
#include <filesystem>
#include <string>
#include <vector>

#include "measure/run_observer.hpp"

namespace millfire {

class Temperatures final : public RunObserver {
 public:
  explicit Temperatures(double interval) : interval_(interval) {}
  double next_time() const override { return next_; }
  void observe(const HostState& state, const RigidKinematics& vial) override;
  void finish(const std::filesystem::path& run_dir) override;
  void save(ArchiveWriter& out) override {
    out.put(next_);
    out.put(rows_);
  }
  void load(ArchiveReader& in) override {
    in.get(next_);
    in.get(rows_);
  }

 private:
  double interval_, next_ = 0;
  std::vector<std::string> rows_;
};

}  // namespace millfire
