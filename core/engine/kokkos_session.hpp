#pragma once
// Kokkos initialisation with a thread count, written against the public API of both
// Kokkos 3.x (InitArguments) and 4.x/5.x (InitializationSettings).
namespace millfire {

// The OpenMP settings millfire runs with unless the environment names others: unbound
// threads that spin a few microseconds, then sleep, while they wait (kokkos_session.cpp).
// libgomp reads its environment before main, so the millfire executable starts itself
// again with these set (core/app/main.cpp); KokkosSession sets them for runtimes that read
// the environment at initialisation.
void set_openmp_defaults();

class KokkosSession {
 public:
  // threads 0: Kokkos' default. device >= 0: the GPU of that number modulo the GPUs present
  // (an MPI rank's local rank); < 0: Kokkos' default.
  explicit KokkosSession(int threads = 0, int device = -1);
  ~KokkosSession();
  KokkosSession(const KokkosSession&) = delete;
  KokkosSession& operator=(const KokkosSession&) = delete;
};

}  // namespace millfire
