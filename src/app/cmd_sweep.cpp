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
// Exit codes (app/commands.hpp): 0 every point walked; 1 some points fell or failed (the file
// is complete all the same), or the journal or the file could not be written (the sweep
// stopped; --resume continues it); 2 bad input: the sweep file, a flag, an output that exists
// without --resume, or a journal of another sweep.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "config/error.hpp"
#include "store/metadata.hpp"
#include "sweep/progress.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep_spec.hpp"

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

}  // namespace

int run_sweep(const SweepArgs& a) {
  // 1. the sweep
  sweep::SweepSpec spec;
  try {
    spec = sweep::load_sweep_file(a.sweep);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }

  // 2. the output
  std::string output = a.output;
  if (output.empty()) {
    output = (fs::path("output") / fs::path(a.sweep).stem()).string() + ".h5";
    std::error_code ec;
    fs::create_directories("output", ec);
    if (ec) {
      std::fprintf(stderr, "biped sweep: cannot create the output directory 'output': %s\n", ec.message().c_str());
      return kExitBadInput;
    }
  }

  // 3. the run
  sweep::RunOptions o;
  o.output = output;
  o.threads = a.threads;
  o.resume = a.resume;
  o.command = command_line_of(a);
  o.progress = stderr;
  o.progress_terminal = ::isatty(::fileno(stderr)) != 0;
  o.log = stderr;
  std::printf("biped sweep: %s: %zu points (%s) -> %s\n", a.sweep.c_str(), spec.num_points(), grid_shape(spec).c_str(),
              output.c_str());
  std::fflush(stdout);
  sweep::RunReport r;
  try {
    r = sweep::run_sweep(spec, o);
  } catch (const sweep::SweepInputError& e) {
    std::fprintf(stderr, "biped sweep: %s\n", e.what());
    return kExitBadInput;
  }

  // 4. the outcome
  std::string t;
  t += fmt::format("  points          {} ({} done before this run, {} computed now with {} thread{})\n", r.total,
                   r.already_done, r.computed, r.threads, r.threads == 1 ? "" : "s");
  t += fmt::format("  outcome         {} walked, {} fell, {} failed{}\n", r.walked, r.fell, r.failed,
                   r.not_run ? fmt::format(", {} not run", r.not_run) : "");
  if (r.computed > 0)
    t += fmt::format("  time            {} wall, {:.2f} s CPU per point ({:.2f} points/s)\n",
                     sweep::format_duration(r.wall_seconds), r.cpu_seconds / static_cast<double>(r.computed),
                     r.wall_seconds > 0 ? static_cast<double>(r.computed) / r.wall_seconds : 0.0);
  t += fmt::format("  output          {}{}\n", output, r.complete ? "" : " (unfinished: biped sweep --resume continues it)");
  std::fputs(t.c_str(), stdout);
  if (!r.error.empty()) {
    std::fprintf(stderr, "biped sweep: stopped: %s\n", r.error.c_str());
    return kExitRunFailed;
  }
  return (r.fell + r.failed + r.not_run) > 0 ? kExitRunFailed : kExitOk;
}

}  // namespace biped::app
