#pragma once
// HDF5 layout of a sweep (biped sweep SWEEP -o OUT.h5; the grid of sweep/sweep_spec.hpp),
// and how it is written so that a kill at any moment leaves a readable file.
//
// ---- layout (N points, k axes; every dataset has "units" and "description") ----
//   /                     root attributes:
//     kind                "sweep"
//     program_version, git_commit, format_version   as in store/metadata.hpp
//     created_utc         when the sweep was first started (kept across --resume)
//     command             the command line of the invocation that wrote the file
//     sweep_path, sweep_yaml            the sweep file as given, and its text verbatim
//     description                       the sweep file's description
//     base_config_path, base_config_yaml  the base config's path and its text verbatim
//     config_path, config_yaml          the base path again, and the resolved config of the
//                                       base with the sweep's `set` applied (every key); point
//                                       p's config is it with /points/config_overrides[p]
//     sweep_hash          16 hex digits: what --resume checks (sweep/sweep_spec.hpp, sweep_hash)
//     store_trajectories  1 or 0
//     points_total, points_done, walked, fell, failed   counts (int64)
//     status              "running" (points missing: interrupted or still going) or "complete"
//     message             a line explaining the status
//   /grid/<key>           the values of each axis (float64, or strings), in file order;
//                         attributes axes (the keys in order, the last varies fastest) and
//                         shape (the axis lengths) on /grid
//   /points/<key>         per point, the value of each axis (written for ALL points at creation,
//                         so the file describes the whole grid); units: the config key's unit
//                         as written in YAML (deg for angles)
//   /points/status        int8: -1 not run, 0 walked, 1 fell, 2 failed; value_names
//                         ["walked", "fell", "failed"] name 0, 1, 2 (attribute not_run = -1)
//   /points/message       string: why a point fell or failed ("" when it walked or was not run)
//   /points/config_overrides  string: the point's `--set` arguments on top of config_path
//   /points/<figure>      float64 (counts too, so that NaN can say "not measured"), one per
//                         entry of point_figures() below:
//                         the gait summary (gait/summary.hpp), NaN where not measured (not run,
//                         no complete cycle). Every figure is a pure function of the point's
//                         config except cpu_seconds (attribute reproducible = 0)
//   /sweep/invocations/   one row per invocation of `biped sweep` that computed points:
//                         number, started_utc, command, threads, points_computed, resumed
//   /runs/<p>/            point p's run (store/walk.hpp) when store_trajectories, in the final
//                         file only (until then in OUT.h5.runs/<p>.h5, attribute runs_pending)
//   /analysis/            written by `biped analyze` (analysis/sweep_analysis.hpp)
//
// ---- crash safety (the scheme; sweep/journal.hpp and sweep/runner.hpp implement it) ----
// HDF5 1.10 cannot promise a readable file after a kill in the middle of a write, so the
// sweep never writes into OUT.h5 in place:
//   1. The source of truth is an append-only journal OUT.h5.journal: a header record (the
//      sweep hash, point count, figure names) and one record per finished point (index,
//      status, every figure as raw IEEE bits, message), each written with one write() and
//      made durable with fdatasync() before the point counts as done, each with a CRC-32.
//      A record cut short by a kill fails its length or CRC check and is dropped (and cut
//      off) on --resume: that point is simply run again.
//   2. OUT.h5 is only ever replaced whole: the file is written to OUT.h5.tmp, fsync'ed,
//      renamed onto OUT.h5 (atomic on POSIX) and the directory fsync'ed. A snapshot is
//      written when the sweep starts (every point "not run"), then at most every few seconds
//      as points finish (trajectories left in OUT.h5.runs/), and the final file at the end
//      (trajectories copied in). A kill at any moment leaves OUT.h5 as the last complete
//      snapshot (or absent, before the first), never a half-written file.
//   3. --resume reads the journal, checks its hash against the sweep's, and computes only the
//      points without a record. Every result is written from the table indexed by point, so
//      the file's /points are the same bits however many threads ran, in whatever order they
//      finished, and however many times the sweep was interrupted.
//   4. When every point is done and the final file is in place, the journal and OUT.h5.runs/
//      are removed. The journal is locked (flock) while a sweep runs: a second sweep on the
//      same output is refused.
// Guarantees: after a kill (SIGKILL, power loss after the last fsync) OUT.h5, if present, is
// a readable sweep file whose finished points are a subset of the journal's; no journaled
// point is lost; --resume computes each missing point once and never a journaled one again.
// Not guaranteed: a disk that lies about fsync; a journal edited by hand (its CRC catches
// damage, not intent).
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "gait/summary.hpp"
#include "gait/walker.hpp"
#include "store/hdf5.hpp"

namespace biped::store {

inline constexpr std::int64_t kSweepFormatVersion = 1;

enum class PointStatus : std::int8_t { kNotRun = -1, kWalked = 0, kFell = 1, kFailed = 2 };
const char* to_string(PointStatus s);  // "not_run", "walked", "fell", "failed"
// A walk's status ("walked", "fell", "failed") as a point status; anything else is kFailed.
PointStatus point_status(const std::string& walk_status);

// One per-point summary figure: its dataset name, units and meaning.
struct PointFigure {
  const char* name;
  const char* units;
  const char* description;
  bool reproducible;  // a pure function of the config (false: cpu_seconds)
};
inline constexpr std::size_t kNumPointFigures = 27;
const std::array<PointFigure, kNumPointFigures>& point_figures();
// Index of a figure by name, or -1.
int point_figure_index(const std::string& name);

struct PointResult {
  PointStatus status = PointStatus::kNotRun;
  std::string message;
  std::array<double, kNumPointFigures> figures;  // point_figures() order; NaN: not measured
  PointResult() { figures.fill(std::numeric_limits<double>::quiet_NaN()); }
  double figure(const char* name) const;
};

// A walk and its summary as a point's result.
PointResult point_result(const gait::WalkResult& r, const gait::GaitSummary& s);

struct SweepAxisData {
  std::string key;
  bool numeric = true;
  std::vector<double> numbers;     // numeric axes
  std::vector<std::string> texts;  // string axes (and the --set text of numeric ones)
  std::string units, doc;
  std::size_t size() const { return numeric ? numbers.size() : texts.size(); }
};

struct SweepInvocation {
  std::int64_t number = 0;  // 0 for the first
  std::string started_utc;
  std::string command;
  std::int64_t threads = 1;
  std::int64_t points_computed = 0;
  bool resumed = false;
};

// Everything a sweep file holds but /runs and /analysis.
struct SweepFileContent {
  std::string program_version, git_commit;  // empty on write: this program's
  std::string created_utc, command;
  std::string sweep_path, sweep_yaml, description;
  std::string base_config_path, base_config_yaml, config_yaml;
  std::uint64_t sweep_hash = 0;
  bool store_trajectories = false;
  std::string status, message;
  std::vector<SweepAxisData> axes;           // /grid
  std::vector<PointResult> points;           // /points, N
  std::vector<std::string> config_overrides; // /points/config_overrides, N
  std::vector<SweepInvocation> invocations;  // /sweep/invocations
  std::string runs_pending;                  // "" or the folder of per-point run files

  // Axis values of every point (the /points/<key> datasets), last axis fastest.
  std::vector<double> point_numbers(std::size_t axis) const;
  std::vector<std::string> point_texts(std::size_t axis) const;
  std::size_t num_points() const { return points.size(); }
};

// Writes the whole file at `path` atomically (path + ".tmp", fsync, rename, fsync of the
// directory). run_files: (point index, HDF5 file holding that run under /run) pairs whose
// /run is copied to /runs/<index>. Throws StoreError.
void write_sweep_file(const std::string& path, const SweepFileContent& c,
                      const std::vector<std::pair<std::size_t, std::string>>& run_files = {});

// Reads a sweep file back (root attributes, /grid, /points, /sweep). Throws StoreError,
// also for a file that is not a sweep (no kind = "sweep").
SweepFileContent read_sweep_file(const std::string& path);
SweepFileContent read_sweep_file(const File& f);

// Writes one point's run (store/walk.hpp under /run) into its own file, atomically (tmp,
// fsync, rename). Throws StoreError.
void write_point_run_file(const std::string& path, const gait::WalkResult& r, const gait::GaitSummary& s);

// fsync of a file and of a directory by path; false (errno set) on failure.
bool fsync_path(const std::string& path);
bool fsync_dir(const std::string& dir);

}  // namespace biped::store
