#pragma once
// Kokkos initialisation with a thread count, written against the public API of both
// Kokkos 3.x (InitArguments) and 4.x/5.x (InitializationSettings).
namespace millfire {

class KokkosSession {
 public:
  explicit KokkosSession(int threads = 0);  // 0: Kokkos' default
  ~KokkosSession();
  KokkosSession(const KokkosSession&) = delete;
  KokkosSession& operator=(const KokkosSession&) = delete;
};

}  // namespace millfire
