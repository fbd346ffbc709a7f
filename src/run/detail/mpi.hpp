// The few MPI calls `maggi-gen sweep` makes (OpenMPI; compiled in when CMake finds MPI,
// MAGGI_HAVE_MPI). Without MPI every function is the one-process case, and a binary started by
// mpirun says it was built without MPI instead of running the whole sweep on every rank.
#pragma once
#include <string>
#include <vector>

namespace maggi::run::mpi {

struct World {
  int rank = 0, size = 1;
  bool active = false;  // MPI_Init was called (the process was started by mpirun/srun)
};

bool built_with_mpi();
// The launcher's environment (OpenMPI's OMPI_COMM_WORLD_SIZE, PMIx's PMIX_RANK, Slurm's PMI_SIZE):
// > 1 when this process is one of several ranks; 1 otherwise.
int launcher_size();
int launcher_rank();  // 0 when not launched as a rank
int local_size();     // ranks on this node (OMPI_COMM_WORLD_LOCAL_SIZE), 1 if unknown

// MPI_Init when launched as one of several ranks (and built with MPI); else the one-process world.
World init(int* argc, char*** argv);
void finalize(const World& w);

// Rank 0 gets every rank's text in rank order (MPI_Gather of the lengths, MPI_Gatherv of the
// bytes); the others get an empty list.
std::vector<std::string> gather(const std::string& mine, const World& w);
// Rank 0's text on every rank.
std::string broadcast(const std::string& text, const World& w);
// The largest value over the ranks, on every rank.
int max_over_ranks(int v, const World& w);
long sum_over_ranks(long v, const World& w);

}  // namespace maggi::run::mpi
