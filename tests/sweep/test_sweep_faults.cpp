// Fault injection in the sweep (sweep/runner.hpp): whatever goes wrong in a point or in the
// output, the sweep ends with a status and a message, never a crash, and no finished point's
// result is lost.
//
// Faults come in two ways, never through a global:
//   - the config: integrator.max_steps_per_call: 1 (CVODE gives up at once),
//     controller.min_normal_force: 10000 N (every QP infeasible), a NaN value (refused when
//     the sweep is loaded, with its location);
//   - RunOptions::point_runner, the parameter that computes one point (run_point by default):
//     a runner that throws, returns no status, corrupts the config it is given (a NaN in the
//     initial state, past the validation), blocks (a second sweep started meanwhile), or
//     puts an obstacle where the output is written.
// Synthetic points (a runner returning E_m = 1 + p at once) keep these tests fast; the real
// runs here (CVODE, QP, NaN) each end within a second.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "config/error.hpp"
#include "store/hdf5.hpp"
#include "store/sweep_file.hpp"
#include "sweep/journal.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep_spec.hpp"
#include "../common/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using biped::store::PointResult;
using biped::store::PointStatus;
using biped::store::SweepFileContent;
using biped::sweep::RunOptions;
using biped::sweep::RunReport;
using biped::sweep::SweepSpec;

const std::string kBase = std::string(BIPED_SOURCE_DIR) + "/tests/data/sweep/base.yaml";

using biped::testing::TempDir;

RunOptions quiet(const std::string& out, int threads) {
  RunOptions o;
  o.output = out;
  o.threads = threads;
  o.progress = nullptr;
  o.log = nullptr;
  o.snapshot_interval_s = 0.0;  // a snapshot after every point
  o.command = "test";
  return o;
}

std::size_t fig(const char* name) { return static_cast<std::size_t>(biped::store::point_figure_index(name)); }

// A point computed at once: walked, E_m = 1 + p.
PointResult synthetic(std::size_t p) {
  PointResult r;
  r.status = PointStatus::kWalked;
  r.figures[fig("E_m")] = 1.0 + static_cast<double>(p);
  r.figures[fig("cpu_seconds")] = 0.0;
  return r;
}

// Six points of the test base (gait.step_length 0.60..0.85); written to DIR/six.yaml so that
// the command line can run the same sweep.
std::string six_text() {
  return "base: " + kBase + "\ngrid:\n  gait.step_length: {from: 0.60, to: 0.85, step: 0.05}\n";
}

SweepSpec load(const std::string& text, const TempDir& d, const std::string& name = "sweep.yaml") {
  const std::string path = d.file(name);
  std::ofstream(path) << text;
  return biped::sweep::load_sweep_file(path);
}

struct Shell {
  int code = -1;
  std::string err;
};
Shell shell(const std::string& cmd, const TempDir& d) {
  const std::string err = d.file("stderr.txt");
  const int status = std::system((cmd + " >/dev/null 2>'" + err + "'").c_str());
  Shell r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

TEST(SweepFaults, ARunThatThrowsIsAFailedPointAndTheOthersAreKept) {
  TempDir d;
  const SweepSpec spec = load(six_text(), d);
  ASSERT_EQ(spec.num_points(), 6u);
  RunOptions o = quiet(d.file("out.h5"), 2);
  o.point_runner = [](std::size_t p, const biped::config::RunConfig&, const std::string&) -> PointResult {
    if (p == 1) throw std::runtime_error("injected fault");
    if (p == 2) throw 42;                // not a std::exception: would end the process out of OpenMP
    if (p == 3) return PointResult{};    // no status: would be journaled as "not run" for ever
    if (p == 4) {                        // an endless message is capped
      PointResult r = synthetic(p);
      r.status = PointStatus::kFell;
      r.message = std::string(100000, 'x');
      return r;
    }
    return synthetic(p);
  };
  const RunReport r = biped::sweep::run_sweep(spec, o);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.computed, 6u);
  EXPECT_EQ(r.failed, 3u);
  EXPECT_EQ(r.fell, 1u);
  EXPECT_EQ(r.walked, 2u);
  const SweepFileContent c = biped::store::read_sweep_file(o.output);
  EXPECT_EQ(c.status, "complete");
  ASSERT_EQ(c.points.size(), 6u);
  EXPECT_EQ(c.points[1].status, PointStatus::kFailed);
  EXPECT_EQ(c.points[1].message, "exception: injected fault");
  EXPECT_EQ(c.points[2].status, PointStatus::kFailed);
  EXPECT_EQ(c.points[2].message, "exception: not a std::exception");
  EXPECT_EQ(c.points[3].status, PointStatus::kFailed);
  EXPECT_EQ(c.points[3].message, "the point runner returned no status");
  EXPECT_EQ(c.points[4].status, PointStatus::kFell);
  EXPECT_EQ(c.points[4].message.size(), 4096u);
  for (std::size_t p : {0u, 4u, 5u}) EXPECT_EQ(c.points[p].figure("E_m"), 1.0 + static_cast<double>(p)) << p;
  EXPECT_TRUE(std::isnan(c.points[1].figure("E_m")));
}

TEST(SweepFaults, CvodeGivingUpIsAFailedPointWithItsMessage) {
  TempDir d;
  // point 0: CVODE may take one internal step per call (it gives up at once); point 1: a walk
  const SweepSpec spec =
      load("base: " + kBase + "\ngrid:\n  integrator.max_steps_per_call: [1, 20000]\n", d);
  const RunReport r = biped::sweep::run_sweep(spec, quiet(d.file("out.h5"), 2));
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  const SweepFileContent c = biped::store::read_sweep_file(d.file("out.h5"));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[0].status, PointStatus::kFailed);
  EXPECT_NE(c.points[0].message.find("plant at t = 0.000000 s: CVODE"), std::string::npos) << c.points[0].message;
  EXPECT_NE(c.points[0].message.find("mxstep"), std::string::npos) << c.points[0].message;
  EXPECT_LT(c.points[0].figure("t_end"), 1e-3);
  // the other point is unaffected: it ran into the step (it falls today, or walks)
  EXPECT_NE(c.points[1].status, PointStatus::kFailed) << c.points[1].message;
  EXPECT_GT(c.points[1].figure("t_end"), 0.1);
}

TEST(SweepFaults, AQpThatFailsHoldsTheInputsAndThePointSaysSo) {
  TempDir d;
  // a normal force of at least 10 kN on the stance foot: every sample's QP is infeasible
  const SweepSpec spec = load("base: " + kBase + "\ngrid:\n  controller.min_normal_force: [10000]\n"
                              "store_trajectories: true\n", d);
  const RunReport r = biped::sweep::run_sweep(spec, quiet(d.file("out.h5"), 1));
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  const SweepFileContent c = biped::store::read_sweep_file(d.file("out.h5"));
  ASSERT_EQ(c.points.size(), 1u);
  // torques held at zero: the walker falls, a result like any other
  EXPECT_EQ(c.points[0].status, PointStatus::kFell) << c.points[0].message;
  biped::store::File f(d.file("out.h5"), biped::store::FileMode::kReadOnly);
  const auto qp = f.open_dataset("runs/0/samples/qp_status").read<std::int64_t>().data;
  ASSERT_FALSE(qp.empty());
  for (std::size_t k = 0; k < qp.size(); ++k) EXPECT_EQ(qp[k], 1) << "sample " << k << " not infeasible";
  const std::string n = std::to_string(qp.size());
  EXPECT_NE(c.points[0].message.find("inputs held (QP not solved) at " + n + " of " + n + " samples"),
            std::string::npos)
      << c.points[0].message;
}

TEST(SweepFaults, ANaNInTheConfigIsALocatedErrorBeforeAnythingRuns) {
  TempDir d;
  // in the grid: the item's line and column
  try {
    load("base: " + kBase + "\ngrid:\n  initial_state.walking.speed: [1.25, .nan]\n", d, "nan_grid.yaml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const biped::config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(d.file("nan_grid.yaml") + ":3:"), std::string::npos) << m;
    EXPECT_NE(m.find("initial_state.walking.speed"), std::string::npos) << m;
    EXPECT_NE(m.find("got \".nan\"; expected a number"), std::string::npos) << m;
  }
  // in set
  try {
    load("base: " + kBase + "\nset:\n  body.mass: .nan\ngrid:\n  gait.step_length: [0.7]\n", d, "nan_set.yaml");
    ADD_FAILURE() << "no ConfigError";
  } catch (const biped::config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("body.mass"), std::string::npos) << m;
    EXPECT_NE(m.find("got \".nan\""), std::string::npos) << m;
  }
  // the command line: exit code 2, nothing written
  const Shell s = shell(std::string("'") + BIPED_BINARY + "' sweep '" + d.file("nan_grid.yaml") + "' -o '" +
                        d.file("out.h5") + "'", d);
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("expected a number"), std::string::npos) << s.err;
  EXPECT_FALSE(fs::exists(d.file("out.h5")));
  EXPECT_FALSE(fs::exists(biped::sweep::journal_path(d.file("out.h5"))));
}

TEST(SweepFaults, ANaNInTheStateFailsThePointWithAMessage) {
  TempDir d;
  const SweepSpec spec = load("base: " + kBase + "\ngrid:\n  gait.step_length: [0.7, 0.75]\n", d);
  RunOptions o = quiet(d.file("out.h5"), 2);
  // past the validation (which refuses a NaN): the real walk of a config whose initial speed
  // is NaN, as if a NaN had come out of a computation
  o.point_runner = [](std::size_t p, const biped::config::RunConfig& c, const std::string& traj) {
    biped::config::RunConfig x = c;
    if (p == 0) x.initial.walking.speed_m_per_s = std::numeric_limits<double>::quiet_NaN();
    return biped::sweep::run_point(x, traj);
  };
  const RunReport r = biped::sweep::run_sweep(spec, o);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  const SweepFileContent c = biped::store::read_sweep_file(o.output);
  ASSERT_EQ(c.points.size(), 2u);
  // the walker finds no heel contact from a NaN start and stops at t = 0 (status fell today)
  EXPECT_NE(c.points[0].status, PointStatus::kWalked) << c.points[0].message;
  EXPECT_NE(c.points[0].message.find("non-finite"), std::string::npos) << c.points[0].message;
  EXPECT_LT(c.points[0].figure("t_end"), 1e-3);
  EXPECT_NE(c.points[1].status, PointStatus::kFailed) << c.points[1].message;
  EXPECT_GT(c.points[1].figure("t_end"), 0.1);
}

TEST(SweepFaults, AnUnwritableOutputIsAnInputError) {
  TempDir d;
  const SweepSpec spec = load(six_text(), d);
  auto refused = [&](const std::string& out, const std::string& why) {
    try {
      biped::sweep::run_sweep(spec, quiet(out, 1));
      ADD_FAILURE() << out << ": no SweepInputError";
    } catch (const biped::sweep::SweepInputError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(biped::sweep::journal_path(out))) << out;
  };
  std::ofstream(d.file("a_file")) << "x";
  refused(d.file("a_file") + "/out.h5", "is not a directory");
  refused(d.file("missing") + "/out.h5", "does not exist");
  fs::create_directories(d.file("a_dir.h5"));
  RunOptions o = quiet(d.file("a_dir.h5"), 1);
  o.resume = true;
  EXPECT_THROW(biped::sweep::run_sweep(spec, o), biped::sweep::SweepInputError);
  // a folder without write permission (root writes anyway: that part is skipped)
  fs::create_directories(d.file("read_only"));
  fs::permissions(d.file("read_only"), fs::perms::owner_read | fs::perms::owner_exec);
  if (::geteuid() != 0) refused(d.file("read_only") + "/out.h5", "no permission");
  // the command line: exit code 2 and the reason
  const Shell s = shell(std::string("'") + BIPED_BINARY + "' sweep '" + d.file("sweep.yaml") + "' -o '" +
                        d.file("a_file") + "/out.h5'", d);
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("is not a directory"), std::string::npos) << s.err;
}

TEST(SweepFaults, AWriteFailureMidSweepLosesNoFinishedPoint) {
  TempDir d;
  const SweepSpec spec = load(six_text(), d);
  const std::string out = d.file("out.h5");
  RunOptions o = quiet(out, 1);  // one thread: no snapshot is being written when the obstacle goes up
  // from point 2 on the file can no longer be replaced: OUT.h5.tmp is a folder that is not empty
  o.point_runner = [&](std::size_t p, const biped::config::RunConfig&, const std::string&) {
    if (p == 2) fs::create_directories(out + ".tmp/obstacle");
    return synthetic(p);
  };
  const RunReport r = biped::sweep::run_sweep(spec, o);
  EXPECT_FALSE(r.complete);
  EXPECT_NE(r.error.find(".tmp"), std::string::npos) << r.error;
  EXPECT_EQ(r.computed, 6u);  // a failed snapshot stops nothing: the journal holds the results
  // the journal has every point; the file left is the last good snapshot, readable
  const auto jc = biped::sweep::read_journal(biped::sweep::journal_path(out));
  EXPECT_EQ(jc.points.size(), 6u);
  const SweepFileContent before = biped::store::read_sweep_file(out);
  EXPECT_EQ(before.status, "running");
  std::size_t in_file = 0;
  for (const auto& p : before.points) in_file += p.status != PointStatus::kNotRun;
  EXPECT_EQ(in_file, 2u);  // the snapshot after point 1, the last that could be written
  // once the obstacle is gone, --resume writes every point, computing none again
  fs::remove_all(out + ".tmp");
  RunOptions again = quiet(out, 2);
  again.resume = true;
  again.point_runner = [](std::size_t p, const biped::config::RunConfig&, const std::string&) {
    ADD_FAILURE() << "point " << p << " computed twice";
    return synthetic(p);
  };
  const RunReport r2 = biped::sweep::run_sweep(spec, again);
  EXPECT_TRUE(r2.error.empty()) << r2.error;
  EXPECT_TRUE(r2.complete);
  EXPECT_EQ(r2.already_done, 6u);
  EXPECT_EQ(r2.computed, 0u);
  const SweepFileContent c = biped::store::read_sweep_file(out);
  EXPECT_EQ(c.status, "complete");
  for (std::size_t p = 0; p < 6; ++p) EXPECT_EQ(c.points[p].figure("E_m"), 1.0 + static_cast<double>(p)) << p;
  EXPECT_FALSE(fs::exists(biped::sweep::journal_path(out)));
}

TEST(SweepFaults, ASecondSweepOnTheSameOutputIsRefusedWhileTheFirstRuns) {
  TempDir d;
  const SweepSpec spec = load(six_text(), d);
  const std::string out = d.file("out.h5");
  std::promise<void> started, release;
  std::shared_future<void> go = release.get_future().share();
  RunOptions o = quiet(out, 1);
  o.point_runner = [&](std::size_t p, const biped::config::RunConfig&, const std::string&) {
    if (p == 0) {
      started.set_value();
      go.wait();
    }
    return synthetic(p);
  };
  RunReport first;
  std::thread a([&] { first = biped::sweep::run_sweep(spec, o); });
  started.get_future().wait();  // the first sweep holds the journal and is inside point 0
  // in this process: refused, with --resume (locked) and without (exists)
  RunOptions second = quiet(out, 1);
  second.point_runner = [](std::size_t p, const biped::config::RunConfig&, const std::string&) {
    ADD_FAILURE() << "the second sweep computed point " << p;
    return synthetic(p);
  };
  second.resume = true;
  try {
    biped::sweep::run_sweep(spec, second);
    ADD_FAILURE() << "no SweepInputError";
  } catch (const biped::sweep::SweepInputError& e) {
    EXPECT_NE(std::string(e.what()).find("is locked: another biped sweep is writing this output"), std::string::npos)
        << e.what();
  }
  second.resume = false;
  EXPECT_THROW(biped::sweep::run_sweep(spec, second), biped::sweep::SweepInputError);
  // another process: exit code 2 and why
  const std::string cmd = std::string("'") + BIPED_BINARY + "' sweep '" + d.file("sweep.yaml") + "' -o '" + out + "'";
  const Shell s = shell(cmd + " --resume", d);
  EXPECT_EQ(s.code, 2) << s.err;
  EXPECT_NE(s.err.find("is locked"), std::string::npos) << s.err;
  EXPECT_EQ(shell(cmd, d).code, 2);
  release.set_value();
  a.join();
  EXPECT_TRUE(first.error.empty()) << first.error;
  EXPECT_TRUE(first.complete);
  EXPECT_EQ(first.computed, 6u);
  const SweepFileContent c = biped::store::read_sweep_file(out);
  EXPECT_EQ(c.status, "complete");
  ASSERT_EQ(c.invocations.size(), 1u);
  for (std::size_t p = 0; p < 6; ++p) EXPECT_EQ(c.points[p].figure("E_m"), 1.0 + static_cast<double>(p)) << p;
}

TEST(SweepFaults, AKillInsideJournalCreationLeavesNoJournalWithoutHeader) {
  TempDir d;
  const SweepSpec spec = load(six_text(), d);
  const std::string out = d.file("out.h5");
  const std::string jpath = biped::sweep::journal_path(out);
  // what a kill between creating the journal and writing its header leaves: PATH.new, cut short
  std::ofstream(biped::sweep::journal_new_path(jpath)) << "BSJ";
  EXPECT_FALSE(fs::exists(jpath));
  // no journal under its name: --resume (as the kill trial runs it) starts afresh and finishes
  RunOptions o = quiet(out, 2);
  o.resume = true;
  o.point_runner = [](std::size_t p, const biped::config::RunConfig&, const std::string&) { return synthetic(p); };
  const RunReport r = biped::sweep::run_sweep(spec, o);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.computed, 6u);
  EXPECT_FALSE(fs::exists(jpath));
  EXPECT_FALSE(fs::exists(biped::sweep::journal_new_path(jpath)));
  // a journal that exists is never replaced by a new one
  biped::sweep::JournalHeader h;
  h.sweep_hash = 1;
  h.points = 1;
  biped::sweep::Journal::create(jpath, h).close();
  EXPECT_THROW(biped::sweep::Journal::create(jpath, h), biped::sweep::JournalError);
  EXPECT_EQ(biped::sweep::read_journal(jpath).header.sweep_hash, 1u);
}

TEST(SweepFaults, AFullDiskStopsTheSweepWithAMessageAndResumeFinishesIt) {
  TempDir d;
  load(six_text(), d);
  const std::string out = d.file("out.h5");
  // a file-size limit of 16 kB, SIGXFSZ ignored: writes fail with EFBIG as on a full disk
  const std::string cmd = std::string("'") + BIPED_BINARY + "' sweep '" + d.file("sweep.yaml") + "' -o '" + out +
                          "' --threads 2";
  const Shell s = shell("bash -c \"trap '' XFSZ; ulimit -f 16; exec " + cmd + "\"", d);
  EXPECT_EQ(s.code, 1) << s.err;
  EXPECT_NE(s.err.find("biped sweep: stopped: "), std::string::npos) << s.err;
  // whatever was journaled is kept: --resume without the limit computes the rest
  const Shell r = shell(cmd + " --resume", d);
  EXPECT_NE(r.code, 2) << r.err;
  const SweepFileContent c = biped::store::read_sweep_file(out);
  EXPECT_EQ(c.status, "complete");
  for (const auto& p : c.points) EXPECT_NE(p.status, PointStatus::kNotRun);
  EXPECT_FALSE(fs::exists(biped::sweep::journal_path(out)));
}

}  // namespace
