#include "qs/study/ranks.h"

#ifdef QS_WITH_MPI
#include <mpi.h>
#endif

namespace qs::study {

#ifdef QS_WITH_MPI
Ranks::Ranks(int* argc, char*** argv) {
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!initialised) {
    MPI_Init(argc, argv);
    owns_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}
Ranks::~Ranks() {
  if (owns_) MPI_Finalize();
}
void Ranks::barrier() const {
  MPI_Barrier(MPI_COMM_WORLD);
}
bool Ranks::any(bool value) const {
  int in = value ? 1 : 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  return out != 0;
}
bool Ranks::built_with_mpi() {
  return true;
}
#else
Ranks::Ranks(int*, char***) {}
Ranks::~Ranks() = default;
void Ranks::barrier() const {}
bool Ranks::any(bool value) const {
  return value;
}
bool Ranks::built_with_mpi() {
  return false;
}
#endif

}  // namespace qs::study
