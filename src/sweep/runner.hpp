#pragma once
// Running a sweep: every point of a SweepSpec walked (gait::walk, gait::summarize), fanned
// out over OpenMP threads, results journaled and written to one HDF5 file (the layout and
// the crash-safety scheme: store/sweep_file.hpp; the journal: sweep/journal.hpp).
//
// The steps of run_sweep:
//   1. the output: refuse an existing OUT.h5 (or its journal) without resume; with resume,
//      open the journal (locked), check that it is this sweep's (hash, point count, figure
//      names) and take its points as done; without a journal, a complete OUT.h5 of this
//      sweep is "nothing to do"
//   2. journal this invocation (number, threads, command) and write the first snapshot of
//      OUT.h5 (the whole grid, points not yet run as status -1), so that a file exists and
//      is readable from the start
//   3. `omp parallel for schedule(dynamic)` over the missing points, each thread with its own
//      run data: the point's config loaded from the base text + overrides, its own plant,
//      CVODE memory and QP workspace (all inside gait::walk); no state shared but the
//      read-only spec. A point that falls or fails is a result with its status and message;
//      an exception out of a run is caught and becomes status "failed" with its text.
//   4. one writer at a time (a mutex; in the MPI build rank 0 also hands it the other ranks'
//      results): store the result in the table indexed by point, append its journal record
//      (fdatasync), update the progress line and, at most every snapshot_interval_s, rewrite
//      OUT.h5 from the table (atomically)
//   5. the final file (trajectories copied in), then the journal and OUT.h5.runs/ removed
// Results do not depend on the number of threads nor on the finishing order: each point is
// a pure function of its config (Eigen is kept single-threaded inside a sweep, so a product
// is computed the same way whatever the team size), and the file is written by point index.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/run_config.hpp"
#include "store/sweep_file.hpp"
#include "sweep/sweep_spec.hpp"

namespace biped::sweep {

// Something the user must fix before the sweep can run (the app's exit code 2): an output
// that exists without --resume, a journal of another sweep, an unwritable output.
class SweepInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// How one point is computed: (point index, its config, trajectory path or "") -> result.
// run_point below by default; a parameter, not a global, so that a test can make a point
// throw, fail or block (tests/sweep/test_sweep_faults.cpp). Whatever it throws (std::exception
// or not) becomes status failed with a message; a result left "not run" becomes failed too.
using PointRunner =
    std::function<store::PointResult(std::size_t point, const config::RunConfig& c, const std::string& trajectory_path)>;

// Where a finished point goes (for a PointExecutor): run_sweep journals it, stores it in the
// table, the progress line and, when due, a snapshot. Thread-safe; false once the sweep has
// stopped (a journal write failed): compute no more.
using DeliverPoint = std::function<bool(std::size_t point, store::PointResult&& r)>;

// Who computes the points (step 3): given the points still to do and this process's thread
// count, computes each (with compute_point below, wherever it likes) and delivers it; returns
// when all were delivered or deliver said stop. What it throws stops the sweep with its text as
// RunReport::error. Empty: this process's OpenMP threads; the MPI build hands the points to
// other ranks as well (mpi/sweep_mpi.hpp).
using PointExecutor =
    std::function<void(const std::vector<std::size_t>& todo, int threads, const DeliverPoint& deliver)>;

struct RunOptions {
  std::string output;                 // OUT.h5
  int threads = 0;                    // OpenMP threads; 0: omp_get_max_threads()
  bool resume = false;                // continue OUT.h5 from its journal
  std::string command;                // this command line, for the file
  double snapshot_interval_s = 10.0;  // rewrite OUT.h5 at most this often while running (0: every point)
  std::FILE* progress = stderr;       // progress lines (nullptr: none)
  bool progress_terminal = false;     // one updating line (a terminal) instead of plain lines
  std::FILE* log = stderr;            // notes (what a resume found), nullptr: none
  PointExecutor executor;             // empty: this process's OpenMP threads
  int remote_threads = 0;             // compute threads of other processes (MPI ranks), for the record
  PointRunner point_runner;           // empty: run_point
};

struct RunReport {
  std::string output;
  std::size_t total = 0;         // points in the grid
  std::size_t already_done = 0;  // found in the journal (resume)
  std::size_t computed = 0;      // computed by this invocation
  std::size_t walked = 0, fell = 0, failed = 0, not_run = 0;  // over the whole grid
  int threads = 1;
  double wall_seconds = 0.0;      // this invocation
  double cpu_seconds = 0.0;       // sum of the computed points' run CPU time
  bool nothing_to_do = false;     // resume of a complete file
  bool complete = false;          // every point done and the final file in place
  std::string error;              // a write failure that stopped the sweep ("" when none)
};

// Runs (or resumes) the sweep. Throws SweepInputError for what the user must fix; a failure
// to write the journal or the file stops the sweep and is reported in RunReport::error.
RunReport run_sweep(const SweepSpec& spec, const RunOptions& options);

// One point: walk its config and summarize. trajectory_path non-empty: the run is also
// written there (store::write_point_run_file). Never throws: an exception is status failed.
store::PointResult run_point(const config::RunConfig& c, const std::string& trajectory_path = "");

// Point p of the sweep exactly as run_sweep computes it: its config, the run (runner, or
// run_point when empty), its trajectory into OUT.h5.runs/<p>.h5 when the sweep stores them, the
// message capped. Never throws: an exception is status failed.
store::PointResult compute_point(const SweepSpec& spec, std::size_t p, const std::string& output,
                                 const PointRunner& runner = {});

std::string journal_path(const std::string& output);  // OUT.h5.journal
std::string runs_dir(const std::string& output);      // OUT.h5.runs

}  // namespace biped::sweep
