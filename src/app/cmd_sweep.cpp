// biped sweep SWEEP [-o OUT.h5] [--threads N] [--resume]: a grid of walks into one HDF5 file.
//
// The steps:
//   1. load the sweep file strictly; every point's config is loaded and checked now
//      (sweep/sweep_spec.hpp; a bad file is a located ConfigError → exit 2)
//   2. the output: -o, or output/<sweep stem>.h5 (the folder is created); an existing output
//      without --resume is refused (exit 2)
//   3. run (sweep/runner.hpp): OpenMP over the points, journal + atomic snapshots of the file
//      (store/sweep_file.hpp), a progress line on stderr
//   4. print the outcome
//
// Built with BIPED_MPI (README "Sweeps over MPI"), `mpirun -n N biped sweep ...` or `srun
// biped sweep ...` runs the same sweep over N ranks: every rank loads the sweep and checks that
// it has the same one as rank 0 (hash, program commit); rank 0 runs steps 2-4 with its points
// computed by its own threads and by the other ranks (mpi/sweep_mpi.hpp), the others compute;
// every rank exits with rank 0's code. Started without a process manager (no PMI_RANK or
// PMIX_RANK in the environment, the interface mpirun, mpiexec and srun all use to tell a
// process its rank) MPI is not initialized at all and it is the plain sweep.
//
// Exit codes (app/commands.hpp): 0 every point walked; 1 some points fell or failed (the file
// is complete all the same), or the journal or the file could not be written (the sweep
// stopped; --resume continues it); 2 bad input: the sweep file, a flag, an output that exists
// without --resume, or a journal of another sweep.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "config/error.hpp"
#include "store/metadata.hpp"
#include "store/walk_start.hpp"
#include "sweep/progress.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep_spec.hpp"

#ifdef BIPED_WITH_MPI
#include <omp.h>

#include <memory>

#include "biped/version.hpp"
#include "mpi/sweep_mpi.hpp"
#endif

namespace biped::app {

namespace {

namespace fs = std::filesystem;

// This process's command line, shell-quoted (Linux: /proc/self/cmdline).
std::string command_line_of(const SweepArgs& a) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::string cur;
  for (char ch : raw) {
    if (ch == '\0') {
      args.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!cur.empty()) args.push_back(cur);
  if (args.empty()) {
    args = {"biped", "sweep", a.sweep};
    if (!a.output.empty()) args.insert(args.end(), {"-o", a.output});
    if (a.threads > 0) args.insert(args.end(), {"--threads", std::to_string(a.threads)});
    if (a.resume) args.emplace_back("--resume");
  }
  std::vector<const char*> argv;
  for (const auto& s : args) argv.push_back(s.c_str());
  return store::command_line(static_cast<int>(argv.size()), argv.data());
}

std::string grid_shape(const sweep::SweepSpec& s) {
  std::string t;
  for (const auto& a : s.axes) t += fmt::format("{}{} {}", t.empty() ? "" : " × ", a.key, a.size());
  return t;
}

// Steps 1 and 2: the sweep and the output path; on failure the exit code and the message.
struct Loaded {
  sweep::SweepSpec spec;
  std::string output;
  int code = -1;  // -1: loaded; else the exit code
  std::string error;
};

Loaded load(const SweepArgs& a, bool make_output_dir) {
  Loaded l;
  try {
    l.spec = sweep::load_sweep_file(a.sweep);
  } catch (const config::ConfigError& e) {
    l.code = kExitBadInput;
    l.error = e.what();
    return l;
  }
  if (l.spec.num_points() > 0) {  // a recorded start that cannot be read fails every point: refuse it now
    const config::RunConfig c0 = l.spec.point_config(0);
    if (c0.initial.posture == config::Posture::kRecorded) {
      try {
        store::walk_start_of(c0);
      } catch (const store::StoreError& e) {
        l.code = kExitBadInput;
        l.error = fmt::format("{}: {}", a.sweep, e.what());
        return l;
      }
    }
  }
  l.output = a.output;
  if (l.output.empty()) {
    l.output = (fs::path("output") / fs::path(a.sweep).stem()).string() + ".h5";
    std::error_code ec;
    if (make_output_dir) fs::create_directories("output", ec);
    if (ec) {
      l.code = kExitBadInput;
      l.error = "biped sweep: cannot create the output directory 'output': " + ec.message();
    }
  }
  return l;
}

// Steps 3 and 4 (rank 0 of an MPI sweep: with o.executor set and `ranks` describing them).
int run_and_print(const SweepArgs& a, const Loaded& l, sweep::RunOptions o, const std::string& ranks) {
  o.output = l.output;
  o.threads = a.threads;
  o.resume = a.resume;
  o.command = command_line_of(a);
  o.progress = stderr;
  o.progress_terminal = ::isatty(::fileno(stderr)) != 0;
  o.log = stderr;
  std::printf("biped sweep: %s: %zu points (%s) -> %s%s\n", a.sweep.c_str(), l.spec.num_points(),
              grid_shape(l.spec).c_str(), l.output.c_str(), ranks.empty() ? "" : (" on " + ranks).c_str());
  std::fflush(stdout);
  sweep::RunReport r;
  try {
    r = sweep::run_sweep(l.spec, o);
  } catch (const sweep::SweepInputError& e) {
    std::fprintf(stderr, "biped sweep: %s\n", e.what());
    return kExitBadInput;
  }

  std::string t;
  const int threads = r.threads + o.remote_threads;
  t += fmt::format("  points          {} ({} done before this run, {} computed now with {} thread{}{})\n", r.total,
                   r.already_done, r.computed, threads, threads == 1 ? "" : "s",
                   ranks.empty() ? "" : " on " + ranks);
  t += fmt::format("  outcome         {} walked, {} fell, {} failed{}\n", r.walked, r.fell, r.failed,
                   r.not_run ? fmt::format(", {} not run", r.not_run) : "");
  if (r.computed > 0)
    t += fmt::format("  time            {} wall, {:.2f} s CPU per point ({:.2f} points/s)\n",
                     sweep::format_duration(r.wall_seconds), r.cpu_seconds / static_cast<double>(r.computed),
                     r.wall_seconds > 0 ? static_cast<double>(r.computed) / r.wall_seconds : 0.0);
  t += fmt::format("  output          {}{}\n", l.output,
                   r.complete ? "" : " (unfinished: biped sweep --resume continues it)");
  std::fputs(t.c_str(), stdout);
  std::fflush(stdout);
  if (!r.error.empty()) {
    std::fprintf(stderr, "biped sweep: stopped: %s\n", r.error.c_str());
    return kExitRunFailed;
  }
  return (r.fell + r.failed + r.not_run) > 0 ? kExitRunFailed : kExitOk;
}

int run_here(const SweepArgs& a) {
  const Loaded l = load(a, true);
  if (l.code >= 0) {
    std::fprintf(stderr, "%s\n", l.error.c_str());
    return l.code;
  }
  return run_and_print(a, l, sweep::RunOptions{}, "");
}

#ifdef BIPED_WITH_MPI
// Every rank: the same sweep everywhere, then rank 0 runs it and the others compute.
int run_ranks(const SweepArgs& a, const mpi::Session& s) {
  const bool root = s.rank() == 0;
  // 1, 2. every rank loads the sweep (a rank that cannot read it says so; rank 0's message
  // stands for all when it fails too)
  Loaded l = load(a, root);
  const bool root_ok = s.broadcast(l.code < 0 ? 1 : 0) != 0;
  if (l.code >= 0 && (root || root_ok))
    std::fprintf(stderr, "%s%s\n", root ? "" : (s.where() + ": ").c_str(), l.error.c_str());
  if (!s.all(l.code < 0)) return root_ok ? kExitBadInput : s.broadcast(l.code);

  // the same sweep and program on every rank; rank 0's output path for the others
  const std::string hash0 = s.broadcast(fmt::format("{:016x}", l.spec.hash));
  const std::string commit0 = s.broadcast(std::string(kGitCommit));
  std::error_code ec;
  const std::string output_abs = s.broadcast(fs::absolute(l.output, ec).string());
  std::string mismatch;
  if (hash0 != fmt::format("{:016x}", l.spec.hash))
    mismatch = fmt::format("{}: this rank's sweep (hash {:016x}) is not rank 0's ({}): the sweep file, its base "
                           "config or the program differ between the nodes",
                           s.where(), l.spec.hash, hash0);
  else if (commit0 != kGitCommit)
    mismatch = fmt::format("{}: this rank runs biped commit {}, rank 0 runs {}: run one build on every node",
                           s.where(), kGitCommit, commit0);
  if (!mismatch.empty()) std::fprintf(stderr, "biped sweep: %s\n", mismatch.c_str());
  if (!s.all(mismatch.empty())) return kExitBadInput;

  // the compute threads of each rank, for the record
  const int threads = a.threads > 0 ? a.threads : omp_get_max_threads();
  const std::vector<int> all_threads = s.gather(threads);

  int code = kExitOk;
  if (root) {
    int remote = 0;
    for (std::size_t r = 1; r < all_threads.size(); ++r) remote += all_threads[r];
    mpi::Master master(s, l.spec, l.output, stderr);
    struct Release {
      mpi::Master& m;
      ~Release() { m.release(); }
    } release{master};
    sweep::RunOptions o;
    o.executor = master.executor();
    o.remote_threads = remote;
    try {
      code = run_and_print(a, l, o, fmt::format("{} MPI ranks", s.size()));
    } catch (const std::exception& e) {  // the other ranks wait for the code below: no exception leaves
      std::fprintf(stderr, "biped: internal error: %s\n", e.what());
      code = kExitRunFailed;
    }
    master.release();
    const auto& st = master.stats();
    if (st.remote_results + st.local_results > 0) std::fprintf(stderr, "biped sweep: %s\n", master.stats_text().c_str());
  } else {
    mpi::run_worker(s, l.spec, output_abs, threads, stderr);
  }
  return s.broadcast(code);  // mpirun and srun report the ranks' codes: all say rank 0's
}
#endif

}  // namespace

#ifdef BIPED_WITH_MPI
// Started by an MPI process manager: it names the process's rank through PMI or PMIx. (An MPI
// singleton init would need no launcher, but costs half a second and fails where PMIx cannot
// make its shared-memory store, e.g. under a small `ulimit -f`.)
bool launched_by_mpi() {
  return std::getenv("PMIX_RANK") != nullptr || std::getenv("PMI_RANK") != nullptr ||
         std::getenv("OMPI_COMM_WORLD_RANK") != nullptr;
}
#endif

int run_sweep(const SweepArgs& a) {
#ifdef BIPED_WITH_MPI
  if (!launched_by_mpi()) return run_here(a);
  std::unique_ptr<mpi::Session> session;
  try {
    session = std::make_unique<mpi::Session>();
  } catch (const mpi::MpiError& e) {
    std::fprintf(stderr, "biped sweep: cannot start MPI: %s\n", e.what());
    return kExitRunFailed;
  }
  if (session->size() > 1) return run_ranks(a, *session);
  session->release_signals();  // a world of one rank: the plain sweep, the usual signals
#endif
  return run_here(a);
}

}  // namespace biped::app
