#include "app/mpi_session.hpp"

#include <cstdlib>
#include <string>

#if MILLFIRE_WITH_MPI
#include <mpi.h>
#endif

namespace millfire {

namespace {

// The variables that Open MPI's mpirun, MPICH's Hydra and Slurm's srun (PMI/PMIx) set.
bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(name)) return true;
  return false;
}

}  // namespace

bool built_with_mpi() { return MILLFIRE_WITH_MPI != 0; }

#if MILLFIRE_WITH_MPI

MpiSession::MpiSession(int& argc, char**& argv) {
  if (!launched_by_mpi()) return;
  MPI_Init(&argc, &argv);
  initialized_ = true;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank, MPI_INFO_NULL, &node);
  MPI_Comm_rank(node, &local_rank_);
  MPI_Comm_size(node, &local_size_);
  MPI_Comm_free(&node);
  share_.index = rank;
  share_.count = size_;
  share_.name = "rank " + std::to_string(rank) + " of " + std::to_string(size_);
  share_.all_gather = [](const std::string& mine) {
    int size = 0;
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    const int length = static_cast<int>(mine.size());
    std::vector<int> lengths(size), offsets(size);
    MPI_Allgather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, MPI_COMM_WORLD);
    int total = 0;
    for (int r = 0; r < size; ++r) offsets[r] = total, total += lengths[r];
    std::string all(static_cast<size_t>(total), '\0');
    MPI_Allgatherv(mine.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, MPI_COMM_WORLD);
    std::vector<std::string> records;
    for (int r = 0; r < size; ++r) records.push_back(all.substr(offsets[r], lengths[r]));
    return records;
  };
}

MpiSession::~MpiSession() {
  if (initialized_) MPI_Finalize();
}

#else

MpiSession::MpiSession(int&, char**&) {}
MpiSession::~MpiSession() = default;

#endif

}  // namespace millfire
