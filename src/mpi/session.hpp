#pragma once
// MPI for `biped sweep` (built only with -DBIPED_MPI=ON; mpi/sweep_mpi.hpp uses it). The
// process's MPI session as one object: MPI_Init_thread in the constructor, MPI_Finalize in the
// destructor, a communicator of its own (a duplicate of MPI_COMM_WORLD, freed before
// MPI_Finalize), and the few collectives the sweep's start and end need.
//
// Nothing here depends on the launcher: the same binary runs under `mpirun -n N`, `srun` or as
// a singleton (`biped sweep` started directly is a world of one rank).
//
// Thread level MPI_THREAD_FUNNELED: only the thread that constructed the Session calls MPI;
// the OpenMP threads that compute points never do.
//
// Termination signals: the constructor blocks SIGTERM, SIGINT and SIGHUP in the calling thread
// before MPI_Init_thread, so every thread started afterwards (MPI's, OpenMP's, the compute
// threads) inherits the block and the signals stay pending until pending_signal() takes one.
// mpirun and srun end a job whose rank died by sending SIGTERM to the others (then SIGKILL a
// little later); the sweep's loops poll pending_signal() every millisecond, say which points
// were in flight, and exit. The destructor restores the signal mask it found.
#include <mpi.h>
#include <signal.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace biped::mpi {

class MpiError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Session {
 public:
  // Throws MpiError when MPI cannot start or gives less than MPI_THREAD_FUNNELED.
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  MPI_Comm comm() const { return comm_; }
  const std::string& host() const { return host_; }  // MPI_Get_processor_name
  std::string where() const;  // "rank 3 on node17"

  // A termination signal that arrived (and is consumed now), or 0. Never blocks.
  int pending_signal() const;
  // Back to the signal mask before the Session (a world of one rank runs the plain sweep,
  // which polls no signals): a pending signal is delivered now.
  void release_signals();

  // Collectives over every rank (call them on all ranks, in the same order).
  bool all(bool ok) const;                                  // logical and
  int broadcast(int v) const;                               // rank 0's v
  std::string broadcast(const std::string& s) const;        // rank 0's s
  std::vector<int> gather(int v) const;                     // on rank 0: every rank's v; elsewhere: {}

 private:
  int rank_ = 0, size_ = 1;
  MPI_Comm comm_ = MPI_COMM_NULL;
  std::string host_;
  sigset_t blocked_{}, old_mask_{};
};

}  // namespace biped::mpi
