// The processes of one study: MPI ranks when built with QS_MPI and started by mpirun, else one.
#pragma once

namespace qs::study {

class Ranks {
 public:
  // Initialises MPI when the build has it (and it is not yet initialised).
  Ranks(int* argc, char*** argv);
  ~Ranks();
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  // Waits for every rank (no-op for one process).
  void barrier() const;
  // True when any rank passes true (logical or over ranks).
  bool any(bool value) const;
  static bool built_with_mpi();

 private:
  int rank_ = 0;
  int size_ = 1;
  [[maybe_unused]] bool owns_ = false;  // used only with MPI
};

}  // namespace qs::study
