// The `biped simulate` command, run as a process: exit codes, the JSON summary, the HDF5
// file it writes (read back through the store API) and the physics of the two passive
// example configs (configs/passive_drop.yaml, configs/quiet_standing.yaml).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "config/run_config.hpp"
#include "model/types.hpp"
#include "store/hdf5.hpp"
#include "store/metadata.hpp"
#include "store/trajectory.hpp"

namespace {

namespace fs = std::filesystem;
using biped::store::File;
using biped::store::FileMode;

struct Result {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string temp_base() {
  static int n = 0;
  return (fs::temp_directory_path() /
          ("biped_simulate_cli_" + std::to_string(::getpid()) + "_" + std::to_string(n++)))
      .string();
}

// Runs `biped <args>` (args shell-quoted where needed) in the source directory; with
// pipe_to, stdout goes through that command and r.out is its output.
Result run_biped(const std::string& args, const std::string& pipe_to = "") {
  const std::string base = temp_base();
  Result r;
  std::string cmd = "cd " + quote(BIPED_SOURCE_DIR) + " && " + quote(BIPED_BINARY) + " " + args +
                    " 2>" + quote(base + ".err");
  cmd += pipe_to.empty() ? " >" + quote(base + ".out")
                         : " | " + pipe_to + " >" + quote(base + ".out") + " 2>&1";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return r;
}

std::string config(const std::string& name) { return std::string(BIPED_SOURCE_DIR) + "/configs/" + name; }

std::string fmt_count(std::int64_t n) { return std::to_string(n); }

bool have_python() { return fs::exists("/usr/bin/python3"); }

// A temporary output file, removed at the end of the test.
struct TempH5 {
  std::string path = temp_base() + ".h5";
  ~TempH5() { fs::remove(path); }
};

}  // namespace

// The passive drop: exits 0, prints one JSON object with the documented keys, writes every
// dataset and root attribute, and the body really fell: the hip ends lower than it started
// and the feet's touch-down was recorded as contact events.
TEST(SimulateCli, PassiveDropWritesTrajectoryAndCollapses) {
  TempH5 out;
  const std::string args = "simulate " + quote(config("passive_drop.yaml")) + " -o " + quote(out.path) + " --json";
  const Result r = run_biped(args);
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  for (const char* key : {"\"status\": \"completed\"", "\"t_end\": 1.5", "\"cpu_seconds\"",
                          "\"real_time_factor\"", "\"events\"", "\"output\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " in " << r.out;

  if (have_python()) {
    const Result p = run_biped(args, "/usr/bin/python3 -c 'import json,sys; d = json.load(sys.stdin); "
                                     "print(d[\"status\"], d[\"events\"] > 0, d[\"output\"])'");
    ASSERT_EQ(p.rc, 0) << p.out << p.err;
    EXPECT_EQ(p.out, "completed True " + out.path + "\n");
  }

  File f(out.path, FileMode::kReadOnly);
  const biped::store::RunMetadata meta = biped::store::read_run_metadata(f);
  EXPECT_EQ(meta.status, "completed");
  EXPECT_EQ(meta.message, "");
  EXPECT_EQ(meta.config_path, config("passive_drop.yaml"));
  EXPECT_NE(meta.config_yaml.find("drop_height: 0.03"), std::string::npos) << meta.config_yaml;
  EXPECT_NE(meta.command.find("simulate"), std::string::npos) << meta.command;
  EXPECT_FALSE(meta.git_commit.empty());
  for (const char* path : {"runs/0/time", "runs/0/q", "runs/0/grf", "runs/0/events/time", "summary"})
    EXPECT_TRUE(f.exists(path)) << path;

  const biped::plant::Trajectory tr = biped::store::read_trajectory(f.open_group("runs/0"));
  ASSERT_EQ(tr.size(), 751u);  // 1.5 s at 500 Hz, both ends
  EXPECT_DOUBLE_EQ(tr.time_s.front(), 0.0);
  EXPECT_DOUBLE_EQ(tr.time_s.back(), 1.5);
  const double hip0 = tr.q.front()[biped::model::kHipY];
  const double hip1 = tr.q.back()[biped::model::kHipY];
  // a collapse, not a landing: the hip drops by far more than the 3 cm of the drop
  EXPECT_LT(hip1, hip0 - 0.10) << "hip " << hip0 << " -> " << hip1;
  EXPECT_GE(tr.events.size(), 4u);  // at least each of the four points touched down
  EXPECT_GT(tr.events.front().t_s, 0.0);  // released in the air: touch-down comes later

  const biped::store::Group s = f.open_group("summary");
  EXPECT_EQ(s.read_attr_string("status"), "completed");
  EXPECT_EQ(s.read_attr_int64("events"), static_cast<std::int64_t>(tr.events.size()));
  EXPECT_DOUBLE_EQ(s.read_attr_double("final_hip_height_m"), hip1);
  EXPECT_DOUBLE_EQ(s.read_attr_double("t_end_s"), 1.5);
  EXPECT_GT(s.read_attr_double("cpu_seconds"), 0.0);
  EXPECT_GT(s.read_attr_double("real_time_factor"), 0.0);
}

// A walk's flight phases (gait/flight.hpp) as the three outputs give them: the text line,
// the JSON keys, and /runs/0/flights with the summary's attributes, all the same figures.
// The passive-ankle walk with T and V_TO commanded (Sect. 3.2.2) has one: its first push-off
// over the passive foot launches the body for 0.24 s (README "Reproduction"; until session 15
// the passive-ankle walk with S and V_TO did, which no longer flies from its start). With the
// stance hip's λ at 1, the gait of sessions 15-17 (at the config's 0.25, session 18's, it
// falls at 1.11 s without a flight).
// Independently of the contact modes the flights are read from, the recorded ground reaction
// force is zero at every sample inside a flight.
TEST(SimulateCli, WalkReportsItsFlightPhasesAlike) {
  TempH5 out;
  const std::string args = "simulate " + quote(config("passive_ankle_T_V.yaml")) + " -o " + quote(out.path) +
                           " --set controller.move_suppression.stance_hip=1";
  const Result text = run_biped(args);
  ASSERT_EQ(text.rc, 1) << text.err << text.out;  // it falls (README "Reproduction")
  EXPECT_NE(text.out.find("  flight phases   "), std::string::npos) << text.out;
  File f(out.path, FileMode::kReadOnly);
  const biped::store::Group s = f.open_group("runs/0/summary");
  const std::int64_t n = s.read_attr_int64("flights");
  ASSERT_GE(n, 1);
  const auto start = f.open_group("runs/0/flights").read_array<double>("t_start");
  const auto duration = f.open_group("runs/0/flights").read_array<double>("duration");
  ASSERT_EQ(static_cast<std::int64_t>(duration.data.size()), n);
  ASSERT_EQ(start.data.size(), duration.data.size());
  double total = 0.0, longest = 0.0;
  for (double d : duration.data) {
    EXPECT_GT(d, 0.0);
    total += d;
    longest = std::max(longest, d);
  }
  EXPECT_NEAR(s.read_attr_double("flight_time"), total, 1e-12);
  EXPECT_EQ(s.read_attr_double("longest_flight"), longest);
  EXPECT_NE(text.out.find(fmt_count(n) + ": longest"), std::string::npos) << text.out;

  const biped::plant::Trajectory tr = biped::store::read_trajectory(f.open_group("runs/0"));
  int inside = 0;
  for (std::size_t i = 0; i < tr.size(); ++i)
    for (std::size_t k = 0; k < start.data.size(); ++k)
      if (tr.time_s[i] > start.data[k] + 1e-9 && tr.time_s[i] < start.data[k] + duration.data[k] - 1e-9) {
        ++inside;
        for (double g : tr.grf_N[i]) EXPECT_EQ(g, 0.0) << "t = " << tr.time_s[i];
      }
  EXPECT_GT(inside, 100);  // the longest flight alone lasts well over 0.1 s at 1 kHz

  if (have_python()) {
    TempH5 out2;  // an existing output file is not overwritten
    const Result p = run_biped("simulate " + quote(config("passive_ankle_T_V.yaml")) + " -o " + quote(out2.path) +
                                   " --set controller.move_suppression.stance_hip=1 --json",
                               "/usr/bin/python3 -c 'import json,sys; d = json.load(sys.stdin); "
                               "print(d[\"flights\"], len(d[\"flights_detail\"]), "
                               "abs(sum(x[\"duration\"] for x in d[\"flights_detail\"]) - d[\"flight_time\"]) < 1e-12)'");
    EXPECT_EQ(p.out, fmt_count(n) + " " + fmt_count(n) + " True\n") << p.err;
  }
}

// A walk's convergence (gait/summary.hpp, StrideChange), as the three outputs give it: the
// text's two per-stride lines, the JSON list and /runs/0/convergence, one row per stride
// (three cycles of the basic gait: 8 steps, each from the third on compared with the step two
// before it, 6 strides).
TEST(SimulateCli, WalkReportsItsStrideToStrideConvergenceAlike) {
  TempH5 out;
  const std::string args = "simulate " + quote(config("basic_gait.yaml")) + " --set gait.cycles=3 -o " + quote(out.path);
  const Result text = run_biped(args);
  ASSERT_EQ(text.rc, 0) << text.err << text.out;
  EXPECT_NE(text.out.find("  convergence     state change between same-leg heel contacts, per stride (6 strides)"),
            std::string::npos) << text.out;
  File f(out.path, FileMode::kReadOnly);
  const auto g = f.open_group("runs/0/convergence");
  const auto t = g.read_array<double>("t_heel_contact").data;
  const auto angle = g.read_array<double>("angle").data;
  const auto rate = g.read_array<double>("rate").data;
  const auto hc = f.open_group("runs/0/steps").read_array<double>("t_heel_contact").data;
  ASSERT_EQ(hc.size(), 8u);
  ASSERT_EQ(t.size(), 6u);
  ASSERT_EQ(angle.size(), 6u);
  ASSERT_EQ(rate.size(), 6u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(t[k], hc[k + 2]) << k;  // stride k ends at step k + 2's heel contact
    EXPECT_GT(angle[k], 0.0) << k;
    EXPECT_TRUE(std::isfinite(rate[k])) << k;
  }
  char first[32];
  std::snprintf(first, sizeof first, "deg)     %.1f", angle[0]);
  EXPECT_NE(text.out.find(first), std::string::npos) << text.out;
  if (have_python()) {
    TempH5 out2;
    const Result p = run_biped("simulate " + quote(config("basic_gait.yaml")) + " --set gait.cycles=3 -o " +
                                   quote(out2.path) + " --json",
                               "/usr/bin/python3 -c 'import json,sys; d = json.load(sys.stdin); "
                               "print(len(d[\"convergence\"]), \"%.17g\" % d[\"convergence\"][0][\"angle_deg\"])'");
    char want[64];
    std::snprintf(want, sizeof want, "6 %.17g\n", angle[0]);
    EXPECT_EQ(p.out, want) << p.err;
  }
}

// Quiet standing with stiff joints: once the landing has rung down, the vertical ground
// reaction forces of the four points carry the body weight within 0.5 % (the residual is
// the last of the contact springs' oscillation; measured well below 0.1 %).
TEST(SimulateCli, QuietStandingCarriesBodyWeight) {
  TempH5 out;
  const Result r = run_biped("simulate " + quote(config("quiet_standing.yaml")) + " -o " + quote(out.path));
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("completed"), std::string::npos) << r.out;

  const biped::config::RunConfig c = biped::config::load_run_config(config("quiet_standing.yaml"));
  const double weight = c.model.body.total_mass_kg() * c.model.gravity_m_per_s2;
  File f(out.path, FileMode::kReadOnly);
  const biped::plant::Trajectory tr = biped::store::read_trajectory(f.open_group("runs/0"));
  ASSERT_GT(tr.size(), 1u);
  double fy = 0.0;
  for (int p = 0; p < biped::model::kNumContacts; ++p) {
    EXPECT_NE(tr.contact_mode.back()[p], 0) << biped::model::kContactNames[p] << " is in the air";
    fy += tr.grf_N.back()[2 * p + 1];
  }
  EXPECT_NEAR(fy, weight, 0.005 * weight);
}

// posture: walking starts from the gait layer's walking start (gait::walking_start_state):
// the hip moves forward at initial_state.walking.speed and the stance foot is on the ground.
// Without a controller the biped then falls; the run itself completes.
TEST(SimulateCli, WalkingPostureStartsFromTheWalkingStart) {
  TempH5 out;
  const Result r = run_biped("simulate " + quote(config("passive_drop.yaml")) + " -o " + quote(out.path) +
                             " --set initial_state.posture=walking --set simulation.duration=0.2 --json");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  const biped::config::RunConfig c = biped::config::load_run_config(
      config("passive_drop.yaml"), {"initial_state.posture=walking"});
  File f(out.path, FileMode::kReadOnly);
  const biped::plant::Trajectory tr = biped::store::read_trajectory(f.open_group("runs/0"));
  ASSERT_EQ(tr.size(), 101u);
  EXPECT_NEAR(tr.qd.front()[biped::model::kHipX], c.initial.walking.speed_m_per_s, 1e-9);
  const int stance = c.initial.walking.stance_side;
  EXPECT_NE(tr.contact_mode.front()[biped::model::heel_of(stance)], 0);  // in the ground at t = 0
  EXPECT_EQ(tr.contact_mode.front()[biped::model::heel_of(1 - stance)], 0);  // swing foot in the air
}

// A numerical failure is a status, not a crash: the file is written with status "failed"
// and the message, and the exit code is 1. (One CVODE step per call cannot reach 2 ms.)
TEST(SimulateCli, NumericalFailureExitsOneAndStillWritesTheFile) {
  TempH5 out;
  const Result r = run_biped("simulate " + quote(config("passive_drop.yaml")) + " -o " + quote(out.path) +
                             " --set integrator.max_steps_per_call=1 --json");
  EXPECT_EQ(r.rc, 1) << r.err << r.out;
  EXPECT_NE(r.out.find("\"status\": \"failed\""), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("failed"), std::string::npos) << r.err;
  File f(out.path, FileMode::kReadOnly);
  const biped::store::RunMetadata meta = biped::store::read_run_metadata(f);
  EXPECT_EQ(meta.status, "failed");
  EXPECT_NE(meta.message.find("integration failed at t ="), std::string::npos) << meta.message;
  EXPECT_GE(biped::store::read_trajectory(f.open_group("runs/0")).size(), 1u);
}

// Bad input exits 2 and says what is wrong: a config error names the file and the key.
TEST(SimulateCli, BadConfigExitsTwoNamingTheKey) {
  const Result r = run_biped("simulate " + quote(std::string(BIPED_SOURCE_DIR) + "/tests/data/bad_configs/unknown_key.yaml") +
                             " -o " + quote(temp_base() + ".h5"));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find("unknown_key.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("unknown key"), std::string::npos) << r.err;

  const Result o = run_biped("simulate " + quote(config("passive_drop.yaml")) +
                             " --set simulation.duration=-1 -o " + quote(temp_base() + ".h5"));
  EXPECT_EQ(o.rc, 2) << o.err;
  EXPECT_NE(o.err.find("simulation.duration"), std::string::npos) << o.err;

  const Result m = run_biped("simulate " + quote(config("does_not_exist.yaml")));
  EXPECT_EQ(m.rc, 2) << m.err;
  EXPECT_NE(m.err.find("does_not_exist.yaml"), std::string::npos) << m.err;
}

// A recorded start that cannot be read is bad input (exit 2, before any output is made),
// with the key and the file; a value that is not text is refused with its place.
TEST(SimulateCli, RecordedStartThatCannotBeReadExitsTwo) {
  TempH5 out;
  const std::string missing = temp_base() + "_missing.h5";
  for (const char* cfg : {"basic_gait.yaml", "passive_drop.yaml"}) {  // walk, and passive run
    const Result r = run_biped("simulate " + quote(config(cfg)) + " -o " + quote(out.path) +
                               " --set initial_state.posture=recorded --set initial_state.recorded.file=" +
                               quote(missing));
    EXPECT_EQ(r.rc, 2) << cfg << ": " << r.err;
    EXPECT_NE(r.err.find("initial_state.recorded"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(missing), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out.path)) << cfg;
  }
  const Result t = run_biped("simulate " + quote(config("basic_gait.yaml")) + " -o " + quote(out.path) +
                             " --set 'initial_state.recorded.file=[1, 2]'");
  EXPECT_EQ(t.rc, 2) << t.err;
  EXPECT_NE(t.err.find("initial_state.recorded.file"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("expected text"), std::string::npos) << t.err;
}

TEST(SimulateCli, UnwritableOutputExitsTwoNamingThePath) {
  const std::string path = "/nonexistent_biped_dir/sub/run.h5";
  const Result r = run_biped("simulate " + quote(config("passive_drop.yaml")) + " -o " + quote(path));
  EXPECT_EQ(r.rc, 2) << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("does not exist"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;  // refused before running

  const Result d = run_biped("simulate " + quote(config("passive_drop.yaml")) + " -o " +
                             quote(fs::temp_directory_path().string()));
  EXPECT_EQ(d.rc, 2) << d.err;
  EXPECT_NE(d.err.find("cannot create the output file"), std::string::npos) << d.err;

  // a device is refused before HDF5 opens it (HDF5 1.10 crashed at exit on -o /dev/null)
  const Result n = run_biped("simulate " + quote(config("passive_drop.yaml")) + " -o /dev/null");
  EXPECT_EQ(n.rc, 2) << n.err;
  EXPECT_NE(n.err.find("'/dev/null' exists and is not a regular file"), std::string::npos) << n.err;
  EXPECT_TRUE(n.out.empty()) << n.out;
}

TEST(SimulateCli, UnknownFlagExitsTwo) {
  const Result r = run_biped("simulate " + quote(config("passive_drop.yaml")) + " --no-such-flag");
  EXPECT_EQ(r.rc, 2) << r.err;
}

// The README's table of config keys is the code's own (config::keys_markdown): it fails when
// a key, default, unit or doc changed and the README did not. To regenerate it in place:
//   BIPED_UPDATE_README=1 build/biped_tests --gtest_filter='SimulateDocs.*'
TEST(SimulateDocs, ReadmeConfigKeyTableIsTheCodes) {
  const std::string path = std::string(BIPED_SOURCE_DIR) + "/README.md";
  const std::string text = slurp(path);
  const std::string begin = "<!-- config-keys:begin (generated: do not edit by hand) -->\n";
  const std::string end = "<!-- config-keys:end -->";
  const std::size_t b = text.find(begin);
  ASSERT_NE(b, std::string::npos) << path << " lacks the line " << begin;
  const std::size_t from = b + begin.size();
  const std::size_t e = text.find(end, from);
  ASSERT_NE(e, std::string::npos) << path << " lacks the line " << end;
  const std::string want = biped::config::keys_markdown(biped::config::run_config_keys());
  const std::string have = text.substr(from, e - from);
  if (have != want && std::getenv("BIPED_UPDATE_README") != nullptr) {
    std::ofstream(path, std::ios::binary) << text.substr(0, from) << want << text.substr(e);
    std::printf("rewrote the config key table of %s\n", path.c_str());
    return;
  }
  EXPECT_EQ(have, want) << "the config key table of README.md is stale; regenerate it with\n"
                           "  BIPED_UPDATE_README=1 build/biped_tests --gtest_filter='SimulateDocs.*'";
}
