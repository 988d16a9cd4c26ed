#pragma once
// What a checkpoint keeps of the neighbour list (kernels/neighbor_list.hpp): not the list
// itself but the positions it was built from and the rebuild test's counters, so that the
// list built again from them is the one the run had, row for row. Plain host data.
#include <vector>

namespace millfire {

struct NeighborListState {
  std::vector<double> built_from;      // xyz interleaved, in the grains' current order
  std::vector<unsigned char> escaped;  // the last measurement's marks
  double drift[3] = {0, 0, 0};
  int builds = 0;
  long escapes_checked = 0, rows_moved = 0, kept_by_escape_check = 0;
};

}  // namespace millfire
