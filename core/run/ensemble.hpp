#pragma once
// How the runs of a sweep are shared among processes: ranks of an MPI launch
// (`mpirun -np K millfire sweep ...`, app/mpi_session.hpp), the tasks of a job array
// (`millfire sweep ... --task I/N`), or one process alone. A sweep's work items are
// numbered in its own order; process `index` takes those with number % count == index.
#include <functional>
#include <string>
#include <vector>

namespace millfire {

struct EnsembleShare {
  int index = 0, count = 1;
  // Every process's record, in process order, on every process (an MPI all-gather); unset
  // for a job array, whose tasks share the sweep's directory instead and not a network.
  std::function<std::vector<std::string>(const std::string&)> all_gather;
  std::string name;  // "rank 2 of 4", "task 3 of 8"; empty alone

  bool alone() const { return count == 1; }
  bool takes(size_t item) const { return static_cast<int>(item % static_cast<size_t>(count)) == index; }
  // Whether this process writes the sweep's tables (and a calibration's): the first rank,
  // or any task that finds every run done.
  bool writes_tables() const { return index == 0 || !all_gather; }
};

}  // namespace millfire
