#pragma once
// `millfire backends --probe`: starts Kokkos with every backend compiled in and runs a small
// kernel on each, so that a machine that cannot run a backend says so at once, before a run.
#include <string>
#include <vector>

namespace millfire {

struct BackendProbe {
  std::string backend;   // "serial", "openmp", "cuda"
  std::string device;    // what runs it: threads, or the GPU's name and compute capability
  bool passed = false;   // the kernel's sum came back right
  double launch_us = 0;  // mean wall time of a small kernel and its fence, microseconds
};

// Kokkos must be initialised (KokkosSession).
std::vector<BackendProbe> probe_backends();

}  // namespace millfire
