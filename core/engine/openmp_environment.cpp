#include "engine/openmp_environment.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "engine/kokkos_session.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif
#if defined(__linux__)
#include <unistd.h>
#endif

namespace millfire {

// libgomp reads OMP_WAIT_POLICY, GOMP_SPINCOUNT and the rest once, in its own constructor,
// before main: a setenv in the process comes too late (KokkosSession's never reached it;
// one from the executable's .preinit_array is lost when libc sets up the environment after
// it). So a run whose environment lacks one of the defaults starts itself again with them
// set, once (MILLFIRE_OPENMP_DEFAULTS marks the second start); if that fails it goes on.
// Not when the environment binds the threads: libgomp has then pinned this first start's
// thread to one place, and a new start would inherit that mask (one thread).
void start_again_with_openmp_defaults(char** argv) {
#if defined(_OPENMP) && defined(__linux__)
  if (std::getenv("MILLFIRE_OPENMP_DEFAULTS")) return;
  for (const char* binding : {"OMP_PROC_BIND", "OMP_PLACES", "GOMP_CPU_AFFINITY"})
    if (std::getenv(binding)) return;
  setenv("MILLFIRE_OPENMP_DEFAULTS", "1", 1);
  set_openmp_defaults();
  // The command line as the kernel started it: main's argv less a loader's own arguments
  // when the binary was started through one (ld-linux.so --library-path ... millfire ...),
  // which /proc/self/exe then names.
  std::ifstream cmdline("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> words;
  for (std::string word; std::getline(cmdline, word, '\0');) words.push_back(word);
  std::vector<char*> again;
  for (auto& w : words) again.push_back(w.data());
  again.push_back(nullptr);
  execv("/proc/self/exe", words.empty() ? argv : again.data());
#else
  (void)argv;
#endif
}

// The OpenMP settings in effect: the runtime's binding, and the environment this process
// started with (what libgomp read: the defaults of set_openmp_defaults unless the user's).
std::string openmp_settings() {
#if defined(_OPENMP)
  const char* bind[] = {"false", "true", "primary", "close", "spread"};
  const int b = static_cast<int>(omp_get_proc_bind());
  std::string text = fmt::format("openmp: up to {} threads, proc_bind {}", omp_get_max_threads(),
                                 b >= 0 && b < 5 ? bind[b] : std::to_string(b));
  for (const char* name : {"OMP_WAIT_POLICY", "GOMP_SPINCOUNT"}) {
    const char* value = std::getenv(name);
    text += fmt::format(", {}={}", name, value ? value : "(unset)");
  }
  return text;
#else
  return "";
#endif
}

}  // namespace millfire
