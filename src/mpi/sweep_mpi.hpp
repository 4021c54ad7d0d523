#pragma once
// A sweep over MPI ranks (`mpirun -n N biped sweep SWEEP -o OUT.h5`, or srun): rank 0 is the
// sweep of sweep/runner.hpp — the same journal, snapshots and final file, written by rank 0
// alone — whose points are computed by its own OpenMP threads and by every other rank's.
//
// The queue (master/worker, dynamic): rank 0 hands out point indices one at a time, on
// request, in grid order. Every compute thread of every rank is a "slot": a worker first asks
// for one point per slot; each finished point goes back to rank 0 with the request for the
// next (one message: the point's journal payload, sweep::encode_point, so the journaled result
// is the worker's bit for bit); rank 0 journals it, answers with the next index or "none", and
// a slot answered "none" ends. Short and long walks balance: nobody holds more points than it
// has threads.
//
// Messages (on the Session's own communicator):
//   worker -> 0  kReady   bytes: empty (a slot asks for a point) or a point payload (its result,
//                         and the request for the next)
//   0 -> worker  kAssign  int64: the next point's index, or -1: none (the slot ends)
//   worker -> 0  kFatal   text: this rank cannot compute (e.g. it cannot see OUT.h5.runs/); the
//                         sweep stops with it as the error; the rank still hands its slots back
//   worker -> 0  kDone    empty: every slot of this rank ended; it sends nothing more
//
// Trajectories (store_trajectories): each rank writes its points' runs to OUT.h5.runs/<p>.h5
// itself, exactly as the threads of a single-process sweep do, and rank 0 copies them into the
// final file; this needs a filesystem every rank sees (a worker that cannot see the folder rank 0
// made says so, and the sweep stops).
//
// A rank that dies: with OpenMPI (and under srun) the launcher ends the whole job; rank 0's
// journal holds every point finished up to then (each record fdatasync'ed before the next index
// is handed out for that slot), so `--resume` computes exactly the points that were in flight
// and those never handed out. When the job is ended by a signal (SIGTERM from mpirun or srun,
// a cancelled or timed-out job), every rank says which points it had in flight and exits.
#include <cstddef>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include "mpi/session.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep_spec.hpp"

namespace biped::mpi {

// Rank 0's side: the queue, and the bridge from the other ranks to run_sweep's writer.
class Master {
 public:
  // output: OUT.h5 as rank 0 names it (the journal's path, for messages).
  Master(const Session& s, const sweep::SweepSpec& spec, std::string output, std::FILE* log);
  Master(const Master&) = delete;
  Master& operator=(const Master&) = delete;

  // For sweep::RunOptions::executor: this rank's threads and every other rank compute `todo`.
  sweep::PointExecutor executor();

  // After run_sweep returned or threw: answers the other ranks' last requests with "none"
  // until each has said it is done (a result that arrives now — the sweep stopped — is not
  // journaled, and said so). Call it once on every path.
  void release() noexcept;

  // What rank 0 spent per result that came from another rank (the writer's load; README
  // "Sweeps over MPI"): receive + decode, and the writer (journal record with fdatasync,
  // the table, the progress line, snapshots when due).
  struct Stats {
    std::size_t remote_results = 0, local_results = 0;
    double receive_s = 0.0;  // MPI_Recv + decode, summed over the remote results
    double writer_s = 0.0;   // run_sweep's deliver, summed over every result
    double wall_s = 0.0;     // the executor's wall time
  };
  const Stats& stats() const { return stats_; }
  std::string stats_text() const;  // one line for the log

 private:
  void serve(const std::vector<std::size_t>& todo, int threads, const sweep::DeliverPoint& deliver);
  [[noreturn]] void die(int signal);
  const Session& s_;
  const sweep::SweepSpec& spec_;
  std::string output_;
  std::FILE* log_;
  int workers_done_ = 0;
  bool released_ = false;
  std::mutex in_flight_mutex_;
  std::map<std::size_t, int> in_flight_;  // point -> rank computing it (0: this rank's threads)
  std::mutex stats_mutex_;
  Stats stats_;
};

// Every other rank: computes the points rank 0 hands out with `threads` OpenMP threads, until
// rank 0 has none left. output: rank 0's OUT.h5 as an absolute path (for OUT.h5.runs/).
void run_worker(const Session& s, const sweep::SweepSpec& spec, const std::string& output, int threads,
                std::FILE* log);

}  // namespace biped::mpi
