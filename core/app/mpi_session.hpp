#pragma once
// MPI for `mpirun -np K millfire sweep ...`: started only when an MPI launcher started this
// process (its environment says so), so that a plain `millfire` never loads MPI's runtime.
// Each rank takes a share of the sweep's runs (run/ensemble.hpp) on the cores or the GPU
// that fall to it on its node, and the runs' records are gathered on every rank.
#include "run/ensemble.hpp"

namespace millfire {

class MpiSession {
 public:
  MpiSession(int& argc, char**& argv);  // MPI_Init when launched by mpirun/srun and built with MPI
  ~MpiSession();                        // MPI_Finalize
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return size_ > 1; }
  const EnsembleShare& share() const { return share_; }
  // The ranks on this process's node and its place among them: its share of the cores
  // (threads = cores / ranks on the node) and its GPU (local rank modulo the GPUs).
  int local_rank() const { return local_rank_; }
  int local_size() const { return local_size_; }

 private:
  bool initialized_ = false;
  int size_ = 1, local_rank_ = 0, local_size_ = 1;
  EnsembleShare share_;
};

// Whether this binary was built with MPI.
bool built_with_mpi();

}  // namespace millfire
