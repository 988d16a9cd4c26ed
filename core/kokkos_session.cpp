#include "kokkos_session.hpp"

#include <Kokkos_Core.hpp>
#include <cstdlib>

namespace millfire {

KokkosSession::KokkosSession(int threads) {
  // Thread binding unless the user chose otherwise (and no OpenMP warning at start-up).
  setenv("OMP_PROC_BIND", "spread", 0);
  setenv("OMP_PLACES", "threads", 0);
#if KOKKOS_VERSION >= 40000
  Kokkos::InitializationSettings settings;
  if (threads > 0) settings.set_num_threads(threads);
  Kokkos::initialize(settings);
#else
  Kokkos::InitArguments arguments;
  if (threads > 0) arguments.num_threads = threads;
  Kokkos::initialize(arguments);
#endif
}

KokkosSession::~KokkosSession() { Kokkos::finalize(); }

}  // namespace millfire
