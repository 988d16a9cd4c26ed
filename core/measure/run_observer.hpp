#pragma once
// Something that watches a run at times of its own choosing (a camera, a pyrometer, the
// phase histograms): the run copies the state to the host only when one is due.
#include <filesystem>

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

}  // namespace millfire
