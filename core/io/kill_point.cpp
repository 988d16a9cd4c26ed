#include "io/kill_point.hpp"

#include <signal.h>

#include <cstdlib>
#include <cstring>

namespace millfire {

void kill_point(const char* name) {
  static const char* const kill_at = std::getenv("MILLFIRE_TEST_KILL_AT");
  static const char* const term_at = std::getenv("MILLFIRE_TEST_TERM_AT");
  if (kill_at && std::strcmp(kill_at, name) == 0) ::raise(SIGKILL);
  static bool termed = false;  // once: a second SIGTERM would kill outright
  if (term_at && !termed && std::strcmp(term_at, name) == 0) {
    termed = true;
    ::kill(0, SIGTERM);
  }
}

}  // namespace millfire
