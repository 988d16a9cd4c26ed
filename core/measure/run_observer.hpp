#pragma once
// Something that watches a run at times of its own choosing (a camera, a pyrometer, the
// phase histograms): the run copies the state to the host only when one is due.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/binary_archive.hpp"
#include "model/host_state.hpp"
#include "model/vial_motion.hpp"

namespace millfire {

class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual double next_time() const = 0;  // s; +inf when done
  virtual void observe(const HostState& state, const RigidKinematics& vial) = 0;
  virtual void finish(const std::filesystem::path& run_dir) = 0;  // write outputs (atomically)
  virtual bool renders() const { return false; }                  // its time is the renderer's share
  virtual bool needs_doses() const { return false; }              // the state it observes holds the bodies' doses
  // What it has gathered so far, for a checkpoint, and the same taken back on resuming;
  // load() follows construction from the same config.
  virtual void save(ArchiveWriter& out) = 0;
  virtual void load(ArchiveReader& in) = 0;
  // Whether its state may be saved now (a camera in the middle of a frame's exposure may not).
  virtual bool can_save() const { return true; }
};

// An observer that writes a CSV row at every point of a time grid (k * interval): its next
// time and its rows so far are what it saves.
class RowsOnATimeGrid : public RunObserver {
 public:
  double next_time() const override { return next_; }
  void save(ArchiveWriter& out) override {
    out.put(next_);
    out.put(rows_);
  }
  void load(ArchiveReader& in) override {
    in.get(next_);
    in.get(rows_);
  }

 protected:
  RowsOnATimeGrid(double first, double interval) : next_(first), interval_(interval) {}
  // A row for the state at t, and the next point of the grid after t, whatever step the run
  // landed on.
  void add_row(double t, std::string row) {
    rows_.push_back(std::move(row));
    next_ = (std::floor(t / interval_ + 1e-6) + 1) * interval_;
  }
  const std::vector<std::string>& rows() const { return rows_; }

 private:
  double next_, interval_;
  std::vector<std::string> rows_;
};

}  // namespace millfire
