#pragma once
// The engine's whole state between two steps, as plain host data: what a checkpoint holds
// so that a run continued from it takes the steps, bit for bit, that it would have taken
// without the stop (run/checkpoint.hpp writes it to disk). Arrays are in the grains'
// current order (the space order of the last renumbering), with each grain's own number.
#include <map>
#include <string>
#include <vector>

#include "kernels/neighbor_list_state.hpp"

namespace millfire {

struct EngineCheckpoint {
  long step = 0;
  // Every saved field of the engine's state by its name (engine/engine_state.hpp), a
  // table row by row; the fields that are empty (no friction: no spins) are saved empty.
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<int>> integers;
  // The engine's counters by name (the list's builds at the last renumbering, the steps
  // since the last health check, whether the reaction runs, ...).
  std::map<std::string, long> counters;
  NeighborListState neighbors;

  // The saved field `name`, empty if the checkpoint has none of that name.
  const std::vector<double>& real(const std::string& name) const {
    static const std::vector<double> none;
    const auto at = reals.find(name);
    return at == reals.end() ? none : at->second;
  }
};

}  // namespace millfire
