#pragma once
// Where the tests find the source tree (configs/, docs/) and the millfire binary: where the
// build put them, unless MILLFIRE_SOURCE_DIR / MILLFIRE_CLI say otherwise (a test binary
// carried to another machine, such as a GPU machine, with the source tree elsewhere).
#include <cstdlib>
#include <string>

#include "test_build_paths.hpp"  // the build's MILLFIRE_SOURCE_DIR and MILLFIRE_CLI (tests/CMakeLists.txt)

namespace millfire::test {

inline std::string source_file(const std::string& relative) {
  const char* dir = std::getenv("MILLFIRE_SOURCE_DIR");
  return std::string(dir && *dir ? dir : MILLFIRE_SOURCE_DIR) + "/" + relative;
}

inline std::string cli_binary() {
  const char* cli = std::getenv("MILLFIRE_CLI");
  return cli && *cli ? cli : MILLFIRE_CLI;
}

}  // namespace millfire::test
