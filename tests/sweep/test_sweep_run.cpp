// Sweeps end to end (sweep/runner.hpp, store/sweep_file.hpp): a 4-point sweep of real walks
// (tests/data/sweep/base.yaml: one gait cycle, so a point costs a second or two of CPU
// whatever its outcome) into HDF5 and read back; the same sweep on 1 and 2 threads gives the
// same /points bits; a sweep killed (SIGKILL) after its first journaled point and resumed
// computes exactly the missing points and ends with the same /points as the uninterrupted
// one; an existing output needs --resume; a journal of another sweep is refused.
//
// The walking outcome does not matter here (today most points fall after a step or two):
// every status is a result.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "store/hdf5.hpp"
#include "store/sweep_file.hpp"
#include "sweep/journal.hpp"
#include "sweep/runner.hpp"
#include "sweep/sweep_spec.hpp"
#include "../common/temp_dir.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using biped::store::File;
using biped::store::FileMode;
using biped::store::PointStatus;
using biped::store::SweepFileContent;
using biped::sweep::RunOptions;
using biped::sweep::RunReport;
using biped::sweep::SweepSpec;

const std::string kBase = std::string(BIPED_SOURCE_DIR) + "/tests/data/sweep/base.yaml";

std::string sweep_text(bool trajectories) {
  return "description: four points for the tests\n"
         "base: " + kBase + "\n"
         "grid:\n"
         "  gait.push_off_speed: [1.1, 1.25]\n"
         "  gait.step_length: {from: 0.70, to: 0.75, step: 0.05}\n"
         "store_trajectories: " + std::string(trajectories ? "true" : "false") + "\n";
}

using biped::testing::TempDir;

RunOptions quiet(const std::string& out, int threads) {
  RunOptions o;
  o.output = out;
  o.threads = threads;
  o.progress = nullptr;
  o.log = nullptr;
  o.snapshot_interval_s = 0.0;  // a snapshot after every point: the path a kill can hit
  o.command = "test";
  return o;
}

// Every /points dataset of two files is the same, bit for bit (but those marked not
// reproducible: cpu_seconds).
void expect_same_points(const std::string& a, const std::string& b) {
  File fa(a, FileMode::kReadOnly), fb(b, FileMode::kReadOnly);
  const auto pa = fa.open_group("points"), pb = fb.open_group("points");
  const auto names = pa.children();
  EXPECT_EQ(names, pb.children());
  for (const auto& name : names) {
    const auto da = pa.open_dataset(name), db = pb.open_dataset(name);
    if (da.has_attr("reproducible") && da.read_attr_int64("reproducible") == 0) continue;
    if (da.element_type() == biped::store::ElementType::kString) {
      EXPECT_EQ(da.read_strings(), db.read_strings()) << name;
    } else if (da.element_type() == biped::store::ElementType::kDouble) {
      const auto x = da.read<double>().data, y = db.read<double>().data;
      ASSERT_EQ(x.size(), y.size()) << name;
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(double)), 0) << name;
    } else {
      EXPECT_EQ(da.read<std::int64_t>().data, db.read<std::int64_t>().data) << name;
    }
    EXPECT_EQ(da.units(), db.units()) << name;
  }
}

class SweepRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir;
    spec_path_ = dir_->file("four.yaml");
    std::ofstream(spec_path_) << sweep_text(true);
    spec_ = new SweepSpec(biped::sweep::load_sweep_file(spec_path_));
    reference_ = dir_->file("reference.h5");
  }
  static void TearDownTestSuite() {
    delete report_;
    delete spec_;
    delete dir_;
    report_ = nullptr;
  }
  // The uninterrupted reference: 4 points, 2 threads, trajectories stored; run once per
  // process, by the first test that needs it (ctest runs each test in its own process).
  static const RunReport& reference() {
    if (!report_) report_ = new RunReport(biped::sweep::run_sweep(*spec_, quiet(reference_, 2)));
    return *report_;
  }
  static TempDir* dir_;
  static std::string spec_path_, reference_;
  static SweepSpec* spec_;
  static RunReport* report_;
};
TempDir* SweepRun::dir_ = nullptr;
std::string SweepRun::spec_path_, SweepRun::reference_;
SweepSpec* SweepRun::spec_ = nullptr;
RunReport* SweepRun::report_ = nullptr;

TEST_F(SweepRun, FourPointsIntoHdf5AndBack) {
  const RunReport& r = reference();
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.total, 4u);
  EXPECT_EQ(r.computed, 4u);
  EXPECT_EQ(r.walked + r.fell + r.failed, 4u);
  EXPECT_EQ(r.not_run, 0u);
  // the journal and the per-point run files are gone once the file is final
  EXPECT_FALSE(fs::exists(biped::sweep::journal_path(reference_)));
  EXPECT_FALSE(fs::exists(biped::sweep::runs_dir(reference_)));

  const SweepFileContent c = biped::store::read_sweep_file(reference_);
  EXPECT_EQ(c.status, "complete");
  EXPECT_EQ(c.sweep_hash, spec_->hash);
  EXPECT_EQ(c.sweep_yaml, sweep_text(true));
  EXPECT_EQ(c.description, "four points for the tests");
  EXPECT_NE(c.config_yaml.find("type: qdmc"), std::string::npos);
  ASSERT_EQ(c.points.size(), 4u);
  ASSERT_EQ(c.axes.size(), 2u);
  EXPECT_EQ(c.point_numbers(0), (std::vector<double>{1.1, 1.1, 1.25, 1.25}));
  EXPECT_EQ(c.point_numbers(1), (std::vector<double>{0.7, 0.75, 0.7, 0.75}));
  for (std::size_t p = 0; p < 4; ++p) {
    const auto& pt = c.points[p];
    EXPECT_NE(pt.status, PointStatus::kNotRun) << p;
    if (pt.status != PointStatus::kWalked) EXPECT_FALSE(pt.message.empty()) << p;
    EXPECT_GT(pt.figure("cpu_seconds"), 0.0) << p;
    EXPECT_GT(pt.figure("t_end"), 0.0) << p;
    // flight phases (gait/flight.hpp): a count, and the longest within the total
    const double flights = pt.figure("flights");
    EXPECT_TRUE(flights >= 0.0 && flights == std::floor(flights)) << p << ": " << flights;
    EXPECT_LE(pt.figure("longest_flight"), pt.figure("flight_time")) << p;
    EXPECT_EQ(flights == 0.0, pt.figure("flight_time") == 0.0) << p;
    if (pt.status == PointStatus::kWalked) {
      EXPECT_TRUE(std::isfinite(pt.figure("E_m"))) << p;
      EXPECT_TRUE(std::isfinite(pt.figure("mean_speed"))) << p;
    }
  }
  ASSERT_EQ(c.invocations.size(), 1u);
  EXPECT_EQ(c.invocations[0].points_computed, 4);
  EXPECT_FALSE(c.invocations[0].resumed);
  EXPECT_EQ(c.config_overrides[3], "--set gait.push_off_speed=1.25 --set gait.step_length=0.75");

  // the datasets, with units, as a reader sees them
  File f(reference_, FileMode::kReadOnly);
  EXPECT_EQ(f.read_attr_string("kind"), "sweep");
  EXPECT_EQ(f.read_attr_int64("points_done"), 4);
  const auto pts = f.open_group("points");
  for (const auto& fig : biped::store::point_figures()) {
    ASSERT_TRUE(pts.exists(fig.name)) << fig.name;
    const auto d = pts.open_dataset(fig.name);
    EXPECT_EQ(d.shape(), (std::vector<hsize_t>{4}));
    EXPECT_EQ(d.units(), fig.units) << fig.name;
  }
  const auto st = pts.open_dataset("status");
  EXPECT_EQ(st.read_attr_strings("value_names"), (std::vector<std::string>{"walked", "fell", "failed"}));
  EXPECT_EQ(pts.open_dataset("gait.step_length").units(), "m");
  EXPECT_EQ(pts.open_dataset("gait.push_off_speed").units(), "m/s");
  // every run's trajectory under /runs/<p>
  for (int p = 0; p < 4; ++p) {
    EXPECT_TRUE(f.exists("runs/" + std::to_string(p) + "/time")) << p;
    EXPECT_TRUE(f.exists("runs/" + std::to_string(p) + "/summary")) << p;
  }
  f.close();

  // an existing output needs --resume
  EXPECT_THROW(biped::sweep::run_sweep(*spec_, quiet(reference_, 1)), biped::sweep::SweepInputError);
  // --resume of a complete file: nothing to compute, the file untouched
  const auto before = fs::last_write_time(reference_);
  RunOptions o = quiet(reference_, 1);
  o.resume = true;
  const RunReport again = biped::sweep::run_sweep(*spec_, o);
  EXPECT_TRUE(again.nothing_to_do);
  EXPECT_EQ(again.computed, 0u);
  EXPECT_EQ(fs::last_write_time(reference_), before);
  // the command line says what to do, exit code 2
  const std::string cmd = std::string("'") + BIPED_BINARY + "' sweep '" + spec_path_ + "' -o '" + reference_ +
                          "' >/dev/null 2>'" + reference_ + ".err'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(reference_ + ".err");
  std::stringstream err;
  err << in.rdbuf();
  EXPECT_NE(err.str().find("use --resume"), std::string::npos) << err.str();
  fs::remove(reference_ + ".err");
}

TEST_F(SweepRun, OneAndTwoThreadsGiveTheSameBits) {
  reference();
  TempDir d;
  const std::string out = d.file("one_thread.h5");
  const RunReport r = biped::sweep::run_sweep(*spec_, quiet(out, 1));
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.threads, 1);
  EXPECT_EQ(reference().threads, 2);
  expect_same_points(reference_, out);
}

TEST_F(SweepRun, AKilledSweepResumesExactlyTheMissingPoints) {
  TempDir d;
  const std::string out = d.file("killed.h5");
  const std::string journal = biped::sweep::journal_path(out);
  // the sweep in a child process, one thread, killed once its first point is journaled
  std::vector<std::string> args = {BIPED_BINARY, "sweep", spec_path_, "-o", out, "--threads", "1"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, BIPED_BINARY, &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  std::size_t journaled = 0;
  bool exited = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    if (fs::exists(journal)) {
      try {
        journaled = biped::sweep::read_journal(journal).points.size();
      } catch (const biped::sweep::JournalError&) {
        journaled = 0;  // the header not yet written
      }
      if (journaled >= 1) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
  }
  ASSERT_FALSE(exited) << "the child sweep finished before it could be killed";
  ASSERT_GE(journaled, 1u) << "no point journaled within the deadline";
  // what survived the kill: the journal's records (a record being written may be cut short)
  const std::size_t survived = biped::sweep::read_journal(journal).points.size();
  ASSERT_GE(survived, journaled);
  ASSERT_LT(survived, 4u);
  // the file left behind, if any, is a readable sweep file with at most those points
  if (fs::exists(out)) {
    const SweepFileContent c = biped::store::read_sweep_file(out);
    EXPECT_EQ(c.status, "running");
    std::size_t done = 0;
    for (const auto& p : c.points) done += p.status != PointStatus::kNotRun;
    EXPECT_LE(done, survived);
  }

  // resume: exactly the missing points
  RunOptions o = quiet(out, 2);
  o.resume = true;
  const RunReport r = biped::sweep::run_sweep(*spec_, o);
  EXPECT_TRUE(r.error.empty()) << r.error;
  EXPECT_TRUE(r.complete);
  EXPECT_EQ(r.already_done, survived);
  EXPECT_EQ(r.computed, 4u - survived);
  const SweepFileContent c = biped::store::read_sweep_file(out);
  ASSERT_EQ(c.invocations.size(), 2u);
  EXPECT_EQ(c.invocations[0].points_computed, static_cast<std::int64_t>(survived));
  EXPECT_EQ(c.invocations[1].points_computed, static_cast<std::int64_t>(4u - survived));
  EXPECT_TRUE(c.invocations[1].resumed);
  EXPECT_EQ(c.status, "complete");
  EXPECT_FALSE(fs::exists(journal));
  reference();
  expect_same_points(reference_, out);
  File f(out, FileMode::kReadOnly);
  for (int p = 0; p < 4; ++p) EXPECT_TRUE(f.exists("runs/" + std::to_string(p) + "/time")) << p;
}

TEST_F(SweepRun, AJournalOfAnotherSweepIsRefused) {
  TempDir d;
  const std::string out = d.file("other.h5");
  biped::sweep::JournalHeader h;
  h.sweep_hash = spec_->hash ^ 1u;  // another sweep's
  h.points = 4;
  for (const auto& f : biped::store::point_figures()) h.figure_names.emplace_back(f.name);
  biped::sweep::Journal::create(biped::sweep::journal_path(out), h).close();
  RunOptions o = quiet(out, 1);
  o.resume = true;
  try {
    biped::sweep::run_sweep(*spec_, o);
    ADD_FAILURE() << "no SweepInputError";
  } catch (const biped::sweep::SweepInputError& e) {
    EXPECT_NE(std::string(e.what()).find("another sweep"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(SweepCli, ABadSweepFileIsExitCode2WithItsLocation) {
  TempDir d;
  const std::string bad = d.file("bad.yaml");
  std::ofstream(bad) << "base: " << kBase << "\ngrid:\n  gait.step_length: {from: 0.5, to: 0.85, step: 0.1}\n";
  const std::string err = d.file("err.txt");
  const std::string cmd = std::string("'") + BIPED_BINARY + "' sweep '" + bad + "' -o '" + d.file("x.h5") +
                          "' >/dev/null 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find(bad + ":3:21: grid.gait.step_length: step 0.1 does not divide"), std::string::npos)
      << s.str();
  EXPECT_FALSE(fs::exists(d.file("x.h5")));
}

}  // namespace
