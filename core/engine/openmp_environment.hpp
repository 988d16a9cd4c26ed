#pragma once
// The OpenMP runtime's environment: libgomp reads it before main, so the binary sets its
// defaults by starting itself again (docs/performance.md, "Host backends"). Compiled with the
// engine, as Kokkos' sources are: with its OpenMP flags where it has the backend.
#include <string>

namespace millfire {

// Starts the binary again with the OpenMP defaults of set_openmp_defaults in its
// environment, once, unless the environment has them or binds the threads; returns when not.
void start_again_with_openmp_defaults(char** argv);

// "openmp: up to N threads, proc_bind ..., OMP_WAIT_POLICY=..., GOMP_SPINCOUNT=..." (empty
// without OpenMP).
std::string openmp_settings();

}  // namespace millfire
