#include "sweep/runner.hpp"

#include <fmt/format.h>
#include <omp.h>
#include <time.h>
#include <unistd.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <mutex>
#include <system_error>
#include <utility>
#include <vector>

#include "biped/version.hpp"
#include "gait/summary.hpp"
#include "gait/walker.hpp"
#include "store/metadata.hpp"
#include "store/walk_start.hpp"
#include "sweep/journal.hpp"
#include "sweep/progress.hpp"

namespace biped::sweep {

namespace {

namespace fs = std::filesystem;
using store::PointResult;
using store::PointStatus;

// A point's message is capped (an exception's text can be long); the cap is applied before
// the result is journaled or stored, so both hold the same text.
constexpr std::size_t kMaxMessage = 4096;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::vector<std::string> figure_names() {
  std::vector<std::string> v;
  for (const auto& f : store::point_figures()) v.emplace_back(f.name);
  return v;
}

std::string quote_overrides(const std::vector<std::string>& o) {
  std::vector<const char*> argv;
  std::vector<std::string> words;
  for (const auto& s : o) {
    words.emplace_back("--set");
    words.push_back(s);
  }
  for (const auto& w : words) argv.push_back(w.c_str());
  return store::command_line(static_cast<int>(argv.size()), argv.data());
}

// What the file holds but the results: the same for every snapshot of this invocation.
store::SweepFileContent file_frame(const SweepSpec& s, const std::string& created_utc, const std::string& command) {
  store::SweepFileContent c;
  c.created_utc = created_utc;
  c.command = command;
  c.sweep_path = s.path;
  c.sweep_yaml = s.text;
  c.description = s.description;
  c.base_config_path = s.base_path;
  c.base_config_yaml = s.base_text;
  c.config_yaml = s.resolved_base_yaml;
  c.sweep_hash = s.hash;
  c.store_trajectories = s.store_trajectories;
  for (const auto& a : s.axes) {
    store::SweepAxisData d;
    d.key = a.key;
    d.numeric = a.numeric;
    d.numbers = a.numbers;
    d.texts = a.texts;
    d.units = a.units;
    d.doc = a.doc;
    c.axes.push_back(std::move(d));
  }
  c.config_overrides.reserve(s.num_points());
  for (std::size_t p = 0; p < s.num_points(); ++p) {
    const auto all = s.point_overrides(p);
    // the grid's own overrides: the set entries are in config_yaml already
    c.config_overrides.push_back(
        quote_overrides(std::vector<std::string>(all.begin() + static_cast<long>(s.set_overrides.size()), all.end())));
  }
  return c;
}

std::string outcome_message(const std::vector<PointResult>& r) {
  std::size_t w = 0, f = 0, x = 0, n = 0;
  for (const auto& p : r) {
    w += p.status == PointStatus::kWalked;
    f += p.status == PointStatus::kFell;
    x += p.status == PointStatus::kFailed;
    n += p.status == PointStatus::kNotRun;
  }
  std::string m = fmt::format("{} points: {} walked, {} fell, {} failed", r.size(), w, f, x);
  if (n) m += fmt::format(", {} not run", n);
  return m;
}

void count(RunReport& rep, const std::vector<PointResult>& r) {
  rep.walked = rep.fell = rep.failed = rep.not_run = 0;
  for (const auto& p : r) {
    rep.walked += p.status == PointStatus::kWalked;
    rep.fell += p.status == PointStatus::kFell;
    rep.failed += p.status == PointStatus::kFailed;
    rep.not_run += p.status == PointStatus::kNotRun;
  }
}

void note(std::FILE* log, const std::string& s) {
  if (log) {
    std::fprintf(log, "biped sweep: %s\n", s.c_str());
    std::fflush(log);
  }
}

}  // namespace

std::string journal_path(const std::string& output) { return output + ".journal"; }
std::string runs_dir(const std::string& output) { return output + ".runs"; }

PointResult run_point(const config::RunConfig& c, const std::string& trajectory_path) {
  const double cpu0 = thread_cpu_s();
  PointResult r;
  try {
    if (c.controller.type != config::ControllerType::kQdmc) {
      r.status = PointStatus::kFailed;
      r.message = "controller.type is not qdmc: a sweep point walks";
      return r;
    }
    // the walk exactly as `biped simulate` runs it (app/simulate_walk.cpp)
    gait::WalkSettings ws;
    ws.record_rate_hz = std::max(1000.0, c.simulation.record_rate_Hz);
    const gait::WalkResult w = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, store::walk_start_of(c), ws);
    const gait::GaitSummary s = gait::summarize(c.model, w);
    r = store::point_result(w, s);
    if (r.status != PointStatus::kWalked) {
      // samples whose QP was not solved (or whose prediction failed) held their inputs: say so
      std::size_t held = 0;
      for (const auto& x : w.samples) held += x.sample_status != 0;
      if (held > 0)
        r.message += fmt::format("{}inputs held (QP not solved) at {} of {} samples", r.message.empty() ? "" : "; ",
                                 held, w.samples.size());
    }
    if (!trajectory_path.empty()) {
      try {
        store::write_point_run_file(trajectory_path, w, s);
      } catch (const std::exception& e) {
        r.message += std::string(r.message.empty() ? "" : "; ") + "trajectory not stored: " + e.what();
      }
    }
  } catch (const std::exception& e) {
    r = PointResult{};
    r.status = PointStatus::kFailed;
    r.message = std::string("exception: ") + e.what();
    r.figures[static_cast<std::size_t>(store::point_figure_index("cpu_seconds"))] = thread_cpu_s() - cpu0;
  } catch (...) {
    r = PointResult{};
    r.status = PointStatus::kFailed;
    r.message = "exception: not a std::exception";
    r.figures[static_cast<std::size_t>(store::point_figure_index("cpu_seconds"))] = thread_cpu_s() - cpu0;
  }
  if (r.message.size() > kMaxMessage) r.message = r.message.substr(0, kMaxMessage - 3) + "...";
  return r;
}

PointResult compute_point(const SweepSpec& spec, std::size_t p, const std::string& output, const PointRunner& runner) {
  PointResult r;
  // nothing may leave this block: an exception out of an OpenMP region ends the process
  try {
    const config::RunConfig c = spec.point_config(p);
    const std::string traj =
        spec.store_trajectories ? (fs::path(runs_dir(output)) / (std::to_string(p) + ".h5")).string() : "";
    r = runner ? runner(p, c, traj) : run_point(c, traj);
    if (r.status == PointStatus::kNotRun) {  // a runner's bug: journaled as not run, it would never finish
      r.status = PointStatus::kFailed;
      r.message = "the point runner returned no status" + (r.message.empty() ? "" : ": " + r.message);
    }
  } catch (const std::exception& e) {  // run_point catches its own; a config error is not expected either
    r = PointResult{};
    r.status = PointStatus::kFailed;
    r.message = std::string("exception: ") + e.what();
  } catch (...) {
    r = PointResult{};
    r.status = PointStatus::kFailed;
    r.message = "exception: not a std::exception";
  }
  if (r.message.size() > kMaxMessage) r.message = r.message.substr(0, kMaxMessage - 3) + "...";
  return r;
}

RunReport run_sweep(const SweepSpec& spec, const RunOptions& o) {
  using clock = std::chrono::steady_clock;
  const auto t0 = clock::now();
  RunReport rep;
  rep.output = o.output;
  rep.total = spec.num_points();
  const std::size_t n = rep.total;
  const std::string jpath = journal_path(o.output);
  const std::string rdir = runs_dir(o.output);
  const std::vector<std::string> figures = figure_names();

  // ---- 1. the output, and what is done already ----
  std::error_code ec;
  const bool out_exists = fs::exists(o.output, ec);
  const bool journal_exists = fs::exists(jpath, ec);
  if (!o.resume && (out_exists || journal_exists))
    throw SweepInputError(fmt::format(
        "'{}' exists{}: use --resume to continue it, or remove it{} to start over",
        out_exists ? o.output : jpath, out_exists && journal_exists ? " (with its journal)" : "",
        journal_exists ? fmt::format(" (and '{}')", jpath) : ""));
  {
    const fs::path dir = fs::path(o.output).has_parent_path() ? fs::path(o.output).parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec))
      throw SweepInputError(fmt::format("cannot create '{}': '{}' {}", o.output, dir.string(),
                                        fs::exists(dir, ec) ? "is not a directory" : "does not exist"));
    if (fs::is_directory(o.output, ec))
      throw SweepInputError(fmt::format("cannot write '{}': it is a directory", o.output));
    if (::access(dir.c_str(), W_OK) != 0)
      throw SweepInputError(fmt::format("cannot create '{}': no permission to write in '{}'", o.output, dir.string()));
  }

  std::vector<PointResult> results(n);
  std::vector<store::SweepInvocation> invocations;
  std::string created_utc = store::utc_now_iso8601();
  Journal journal;
  if (journal_exists) {
    JournalContents jc;
    try {
      journal = Journal::open_resume(jpath, jc);
    } catch (const JournalError& e) {
      throw SweepInputError(e.what());
    }
    if (jc.header.sweep_hash != spec.hash || jc.header.points != n)
      throw SweepInputError(fmt::format(
          "'{}' belongs to another sweep (hash {:016x}, {} points; this sweep: {:016x}, {} points): the sweep "
          "file, its base config or the program's defaults changed. Remove '{}' and '{}' to start over, or "
          "write to another file with -o",
          jpath, jc.header.sweep_hash, jc.header.points, spec.hash, n, o.output, jpath));
    if (jc.header.figure_names != figures)
      throw SweepInputError(fmt::format("'{}' was written by a program with other summary figures ({}): "
                                        "resume it with that program, or start over",
                                        jpath, jc.header.program_version));
    if (jc.header.git_commit != kGitCommit)
      note(o.log, fmt::format("note: the journal was started by commit {}, this is {}", jc.header.git_commit,
                              kGitCommit));
    if (jc.valid_bytes < jc.file_bytes)
      note(o.log, fmt::format("the journal's last {} bytes (a record cut short) were dropped",
                              jc.file_bytes - jc.valid_bytes));
    created_utc = jc.header.created_utc;
    for (const auto& v : jc.invocations) {
      store::SweepInvocation x;
      x.number = v.number;
      x.started_utc = v.started_utc;
      x.command = v.command;
      x.threads = v.threads;
      x.resumed = v.resumed;
      invocations.push_back(std::move(x));
    }
    for (const auto& p : jc.points) {
      results[p.index] = p.result;
      for (auto& x : invocations)
        if (x.number == p.invocation) ++x.points_computed;
      ++rep.already_done;
    }
    note(o.log, fmt::format("resuming '{}': {} of {} points done, {} to compute", o.output, rep.already_done, n,
                            n - rep.already_done));
    if (spec.store_trajectories) {
      fs::create_directories(rdir, ec);  // normally there already, with the journaled points' runs
      if (ec) throw SweepInputError(fmt::format("cannot create '{}': {}", rdir, ec.message()));
    }
  } else if (out_exists) {
    // resume without a journal: only a complete file of this sweep is acceptable
    store::SweepFileContent c;
    try {
      c = store::read_sweep_file(o.output);
    } catch (const store::StoreError& e) {
      throw SweepInputError(fmt::format("cannot resume '{}': {}", o.output, e.what()));
    }
    if (c.sweep_hash != spec.hash || c.points.size() != n)
      throw SweepInputError(fmt::format("'{}' holds another sweep (hash {:016x}; this sweep: {:016x}): remove it "
                                        "to start over, or write to another file with -o",
                                        o.output, c.sweep_hash, spec.hash));
    count(rep, c.points);
    if (rep.not_run != 0 || c.status != "complete")
      throw SweepInputError(fmt::format("'{}' is unfinished ({} of {} points not run) but its journal '{}', the "
                                        "record of the finished points, is missing: remove '{}' to start over",
                                        o.output, rep.not_run, n, jpath, o.output));
    rep.already_done = n;
    rep.nothing_to_do = rep.complete = true;
    fs::remove_all(rdir, ec);  // left over if a kill came between the journal's removal and theirs
    rep.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
    note(o.log, fmt::format("'{}' is complete: nothing to compute", o.output));
    return rep;
  } else {
    // a fresh sweep: the journal first (it is the lock), then the left-overs of a removed
    // sweep go (never those of a sweep that is starting beside this one: it holds the journal)
    JournalHeader h;
    h.sweep_hash = spec.hash;
    h.points = n;
    h.figure_names = figures;
    h.created_utc = created_utc;
    h.git_commit = kGitCommit;
    h.program_version = kVersion;
    try {
      journal = Journal::create(jpath, h);
    } catch (const JournalError& e) {
      throw SweepInputError(e.what());
    }
    fs::remove(o.output + ".tmp", ec);
    fs::remove_all(rdir, ec);
    if (spec.store_trajectories && !fs::create_directories(rdir, ec)) {
      const std::string why = ec ? ec.message() : "it exists";
      journal.close();
      fs::remove(jpath, ec);
      throw SweepInputError(fmt::format("cannot create '{}': {}", rdir, why));
    }
  }

  std::vector<std::size_t> todo;
  for (std::size_t p = 0; p < n; ++p)
    if (results[p].status == PointStatus::kNotRun) todo.push_back(p);
  const int max_threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  rep.threads = std::max(1, std::min<int>(max_threads, static_cast<int>(std::max<std::size_t>(todo.size(), 1))));

  // ---- 2. this invocation, and the first snapshot ----
  store::SweepInvocation me;
  me.number = static_cast<std::int64_t>(invocations.size());
  me.started_utc = store::utc_now_iso8601();
  me.command = o.command;
  me.threads = rep.threads + o.remote_threads;
  me.resumed = journal_exists;
  store::SweepFileContent frame = file_frame(spec, created_utc, o.command);
  if (spec.store_trajectories) frame.runs_pending = fs::path(rdir).filename().string();
  try {
    if (!todo.empty()) {
      JournalInvocation ji;
      ji.number = static_cast<std::uint32_t>(me.number);
      ji.threads = static_cast<std::uint32_t>(me.threads);
      ji.resumed = me.resumed;
      ji.started_utc = me.started_utc;
      ji.command = me.command;
      journal.append_invocation(ji);
      invocations.push_back(me);
    }
  } catch (const JournalError& e) {
    rep.error = e.what();
  }
  auto snapshot = [&](const char* status) {
    store::SweepFileContent c = frame;  // the frame's copy: a few kB per point at most
    c.points = results;
    c.invocations = invocations;
    c.status = status;
    c.message = outcome_message(results);
    store::write_sweep_file(o.output, c);
  };
  if (rep.error.empty()) {
    try {
      snapshot("running");
    } catch (const store::StoreError& e) {
      rep.error = e.what();
    }
  }

  // ---- 3, 4. the points, in parallel; one writer at a time ----
  // Eigen's own OpenMP products are switched off: one thread per point, the same arithmetic
  // whatever the team size.
  Eigen::setNbThreads(1);
  std::atomic<bool> stop{!rep.error.empty()};
  count(rep, results);
  Progress progress(n, rep.already_done, rep.fell, rep.failed, o.progress, o.progress_terminal);
  auto last_snapshot = clock::now();
  const long ntodo = static_cast<long>(todo.size());
  std::mutex writer;
  auto deliver = [&](std::size_t p, PointResult&& r) {
    std::lock_guard<std::mutex> lock(writer);
    if (stop.load()) return false;
    try {
      journal.append_point(p, static_cast<std::uint32_t>(me.number), r);
      rep.cpu_seconds += r.figure("cpu_seconds");
      results[p] = std::move(r);
      ++rep.computed;
      ++invocations.back().points_computed;
      progress.point_done(results[p].status == PointStatus::kFell, results[p].status == PointStatus::kFailed);
      const auto now = clock::now();
      if (std::chrono::duration<double>(now - last_snapshot).count() >= o.snapshot_interval_s &&
          rep.computed < todo.size()) {
        try {
          snapshot("running");
        } catch (const store::StoreError& e) {
          note(o.log, fmt::format("warning: snapshot of '{}' failed (the journal has the results): {}",
                                  o.output, e.what()));
        }
        last_snapshot = now;
      }
    } catch (const JournalError& e) {
      rep.error = e.what();
      stop.store(true);
    }
    return !stop.load();
  };
  if (!stop.load() && o.executor) {
    try {
      o.executor(todo, rep.threads, deliver);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(writer);
      if (rep.error.empty()) rep.error = e.what();
      stop.store(true);
    }
  } else if (!stop.load()) {
#pragma omp parallel for schedule(dynamic, 1) num_threads(rep.threads)
    for (long k = 0; k < ntodo; ++k) {
      if (stop.load()) continue;
      const std::size_t p = todo[static_cast<std::size_t>(k)];
      deliver(p, compute_point(spec, p, o.output, o.point_runner));  // neither throws
    }
  }
  progress.finish();

  // ---- 5. the final file ----
  count(rep, results);
  const bool all_done = rep.not_run == 0;
  try {
    if (all_done && rep.error.empty()) {
      std::vector<std::pair<std::size_t, std::string>> run_files;
      if (spec.store_trajectories)
        for (std::size_t p = 0; p < n; ++p) {
          const std::string f = (fs::path(rdir) / (std::to_string(p) + ".h5")).string();
          if (fs::exists(f, ec)) run_files.emplace_back(p, f);
        }
      store::SweepFileContent c = frame;
      c.runs_pending.clear();
      c.points = results;
      c.invocations = invocations;
      c.status = "complete";
      c.message = outcome_message(results);
      store::write_sweep_file(o.output, c, run_files);
      // the final file is durable: the journal and the per-point runs are no longer needed
      fs::remove(jpath, ec);
      fs::remove(journal_new_path(jpath), ec);  // left by a kill inside Journal::create, if any
      journal.close();
      fs::remove_all(rdir, ec);
      rep.complete = true;
    } else {
      snapshot("running");
    }
  } catch (const store::StoreError& e) {
    if (rep.error.empty()) rep.error = e.what();
  }
  rep.wall_seconds = std::chrono::duration<double>(clock::now() - t0).count();
  return rep;
}

}  // namespace biped::sweep
