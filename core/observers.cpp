#include "run_observer.hpp"

namespace millfire {

std::vector<std::unique_ptr<RunObserver>> make_observers(const RunConfig&, const VialMotion&,
                                                         const std::filesystem::path&, bool) {
  std::vector<std::unique_ptr<RunObserver>> observers;
  return observers;
}

}  // namespace millfire
