// See detail/mpi.hpp.
#include "run/detail/mpi.hpp"

#include <cstdlib>
#include <string>

#ifdef MAGGI_HAVE_MPI
#include <mpi.h>
#endif

namespace maggi::run::mpi {

namespace {

int env_int(const char* const* names, int fallback) {
  for (const char* const* n = names; *n; ++n)
    if (const char* v = std::getenv(*n)) return std::atoi(v);
  return fallback;
}

}  // namespace

bool built_with_mpi() {
#ifdef MAGGI_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int launcher_size() {
  static const char* const names[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS",
                                      nullptr};
  // SLURM_NTASKS alone (a batch script's own shell) is not a rank: only with a step's PMI/PMIx
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMIX_RANK") && !std::getenv("PMI_RANK")) return 1;
  return env_int(names, 1);
}

int launcher_rank() {
  static const char* const names[] = {"OMPI_COMM_WORLD_RANK", "PMIX_RANK", "PMI_RANK", nullptr};
  return env_int(names, 0);
}

int local_size() {
  static const char* const names[] = {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS", nullptr};
  const int n = env_int(names, 1);
  return n > 0 ? n : 1;
}

#ifdef MAGGI_HAVE_MPI

World init(int* argc, char*** argv) {
  World w;
  if (launcher_size() <= 1) return w;  // a plain process: no MPI_Init (OpenMPI's singleton start is slow)
  MPI_Init(argc, argv);
  w.active = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &w.rank);
  MPI_Comm_size(MPI_COMM_WORLD, &w.size);
  return w;
}

void finalize(const World& w) {
  if (w.active) MPI_Finalize();
}

std::vector<std::string> gather(const std::string& mine, const World& w) {
  if (!w.active) return {mine};
  const int n = int(mine.size());
  std::vector<int> counts(std::size_t(w.size)), offsets(std::size_t(w.size));
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string all;
  if (w.rank == 0) {
    long total = 0;
    for (int r = 0; r < w.size; ++r) offsets[std::size_t(r)] = int(total), total += counts[std::size_t(r)];
    all.resize(std::size_t(total));
  }
  MPI_Gatherv(mine.data(), n, MPI_CHAR, all.data(), counts.data(), offsets.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (w.rank == 0)
    for (int r = 0; r < w.size; ++r)
      out.push_back(all.substr(std::size_t(offsets[std::size_t(r)]), std::size_t(counts[std::size_t(r)])));
  return out;
}

std::string broadcast(const std::string& text, const World& w) {
  if (!w.active) return text;
  int n = int(text.size());
  MPI_Bcast(&n, 1, MPI_INT, 0, MPI_COMM_WORLD);
  std::string out = w.rank == 0 ? text : std::string(std::size_t(n), '\0');
  MPI_Bcast(out.data(), n, MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

int max_over_ranks(int v, const World& w) {
  if (!w.active) return v;
  int out = v;
  MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out;
}

long sum_over_ranks(long v, const World& w) {
  if (!w.active) return v;
  long out = v;
  MPI_Allreduce(&v, &out, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
  return out;
}

#else

World init(int*, char***) {
  return {};
}
void finalize(const World&) {}
std::vector<std::string> gather(const std::string& mine, const World&) {
  return {mine};
}
std::string broadcast(const std::string& text, const World&) {
  return text;
}
int max_over_ranks(int v, const World&) {
  return v;
}
long sum_over_ranks(long v, const World&) {
  return v;
}

#endif

}  // namespace maggi::run::mpi
