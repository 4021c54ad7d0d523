// biped simulate CONFIG [-o OUT.h5] [--set key=value ...] [--json]: one run, written to HDF5.
//
// The steps (each a block below):
//   1. load the config strictly, --set overrides on top       (ConfigError → exit 2)
//   2. pick the driver of controller.type (driver_for: THE dispatch point) and build the
//      initial state: initial_state.q / qdot when q is given, else the posture — standing:
//      the soles drop_height above the floor, with qdot; walking: gait::walking_start_state
//      (q and q̇ of initial_state.walking). Contact modes from the geometry (plant::make_state:
//      penetrating points stick where they are)            (not available → exit 2)
//   3. open the output file: -o, or output/<config stem>.h5  (cannot create it → exit 2)
//   4. stamp the file with what made it (store::write_run_metadata, status "running"), so a
//      run killed half-way leaves a file that says so
//   5. run the driver
//   6. write /runs/0 (store::write_trajectory), /summary, and the final status
//   7. print the summary (a short table, or one JSON object with --json)
//
// Output file (besides the root attributes of store/metadata.hpp and /runs/0 of
// store/trajectory.hpp), group /summary, attributes:
//   status ("completed" | "failed"), message, controller (config's controller.type),
//   duration_s (requested), t_end_s (reached), cpu_seconds, real_time_factor (simulated
//   seconds per CPU second; > 1 is faster than real time), samples, events (recorded contact
//   mode switches), events_dropped, initial_hip_height_m, final_hip_height_m, cvode_steps,
//   rhs_evals.
//
// Exit codes (app/commands.hpp): 0 completed; 1 the run failed numerically (the file is
// still written, status "failed" with the message) or the file could not be finished;
// 2 bad input: the config, a flag, or an output path that cannot be created.
#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/json.hpp"
#include "app/simulate_walk.hpp"
#include "config/error.hpp"
#include "config/run_config.hpp"
#include "gait/initial_posture.hpp"
#include "model/dynamics.hpp"
#include "plant/passive_run.hpp"
#include "plant/recorder.hpp"
#include "plant/state.hpp"
#include "store/hdf5.hpp"
#include "store/metadata.hpp"
#include "store/trajectory.hpp"
#include "store/walk_start.hpp"

namespace biped::app {

namespace {

namespace fs = std::filesystem;

// A run's recording beyond this many samples is refused as bad input (≈ 1.5 GB in memory).
constexpr double kMaxSamples = 1e7;

// What any controller's run hands back to the command: enough to write the file and the
// summary. Walking runs (the gait layer) add their descriptors here.
struct RunOutcome {
  bool failed = false;
  std::string status;  // "completed", "failed" (walking adds "walked", "fell")
  std::string message;
  plant::Trajectory trajectory;
  double cpu_seconds = 0.0;
  long cvode_steps = 0;
  long rhs_evals = 0;
  long events_dropped = 0;
};

const char* controller_name(config::ControllerType t) {
  switch (t) {
    case config::ControllerType::kNone: return "none";
    case config::ControllerType::kQdmc: return "qdmc";
  }
  return "unknown";
}

// Bad input found after loading (a setting this command cannot run): exit code 2.
class BadInput : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- 2. the initial state ----

// The walk's start for controller qdmc (the walking posture or a recorded walk's toe-off;
// initial_state.q does not apply to a walk).
gait::StartState walk_start(const config::RunConfig& c) {
  try {
    return store::walk_start_of(c);
  } catch (const store::StoreError& e) {
    throw BadInput(e.what());
  }
}

plant::PlantState initial_state(const config::RunConfig& c) {
  if (!c.initial.has_q && c.initial.posture == config::Posture::kRecorded) {
    plant::PlantState s = walk_start(c).state;
    if (!s.x.allFinite()) throw BadInput("initial_state: the recorded state is not finite");
    return s;
  }
  model::VecQd q = model::VecQd::Constant(std::nan(""));
  model::VecQd qd = model::VecQd::Zero();
  for (int i = 0; i < model::kNq; ++i) qd[i] = c.initial.qdot[i];  // radians already
  if (c.initial.has_q) {
    for (int i = 0; i < model::kNq; ++i) q[i] = c.initial.q[i];
  } else {
    switch (c.initial.posture) {
      case config::Posture::kStanding:
        q = model::standing_posture(c.model, c.initial.drop_height_m);
        break;
      case config::Posture::kWalking:
        gait::walking_start_state(c.model, c.initial.walking, q, qd);
        break;
      case config::Posture::kRecorded:
        break;  // above
    }
  }
  if (!q.allFinite() || !qd.allFinite())
    throw BadInput("initial_state: this posture gives no finite initial state");
  return plant::make_state(c.model, q, qd, 0.0);
}

// ---- 2. the controller dispatch ----

RunOutcome from_passive(plant::PassiveRunResult&& r) {
  RunOutcome o;
  o.failed = r.status != plant::RunStatus::kCompleted;
  o.status = plant::to_string(r.status);
  o.message = std::move(r.message);
  o.trajectory = std::move(r.trajectory);
  o.cpu_seconds = r.cpu_seconds;
  o.cvode_steps = r.stats.steps;
  o.rhs_evals = r.stats.rhs_evals;
  o.events_dropped = r.events_dropped;
  return o;
}

// A run of the plant from the initial state, driven by one controller.
using Driver = std::function<RunOutcome(const plant::PlantState& x0)>;

// THE dispatch point: controller.type selects what drives the plant. A new controller adds
// one case here returning a Driver (e.g. the QDMC walker of the gait layer, which may ignore
// x0 and start from initial_state.walking); the file, the summary and the exit code then
// follow unchanged. A type without a driver is bad input (exit 2), found before any output.
Driver driver_for(const config::RunConfig& c) {
  switch (c.controller.type) {
    case config::ControllerType::kNone:
      return [&c](const plant::PlantState& x0) {
        plant::PassiveRunSettings s;
        s.duration_s = c.simulation.duration_s;
        s.record_rate_Hz = c.simulation.record_rate_Hz;
        return from_passive(plant::run_passive(c.model, c.integrator, x0, s));
      };
    case config::ControllerType::kQdmc:
      return nullptr;  // walking writes its own layout: app/simulate_walk.cpp (step 5)
  }
  throw BadInput(fmt::format("controller.type: {}: biped simulate cannot run this controller yet",
                             controller_name(c.controller.type)));
}

// ---- helpers of 3, 4, 7 ----

// The command line of this process, shell-quoted (Linux: /proc/self/cmdline).
std::string this_command_line(const SimulateArgs& a) {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string raw((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  std::string cur;
  for (char ch : raw) {
    if (ch == '\0') { args.push_back(cur); cur.clear(); } else cur += ch;
  }
  if (!cur.empty()) args.push_back(cur);
  if (args.empty()) {  // no /proc: rebuild it from the parsed flags
    args = {"biped", "simulate", a.config};
    if (!a.output.empty()) args.insert(args.end(), {"-o", a.output});
    for (const auto& o : a.overrides) args.insert(args.end(), {"--set", o});
    if (a.json) args.emplace_back("--json");
  }
  std::vector<const char*> argv;
  for (const auto& s : args) argv.push_back(s.c_str());
  return store::command_line(static_cast<int>(argv.size()), argv.data());
}

// Why `path` cannot be created, in words, after HDF5 refused to.
std::string why_not_writable(const std::string& path, const std::string& store_error) {
  const fs::path p(path);
  const fs::path dir = p.has_parent_path() ? p.parent_path() : fs::path(".");
  std::error_code ec;
  if (!fs::exists(dir, ec)) return fmt::format("the directory '{}' does not exist", dir.string());
  if (!fs::is_directory(dir, ec)) return fmt::format("'{}' is not a directory", dir.string());
  if (fs::is_directory(p, ec)) return "it is a directory";
  if (::access(dir.c_str(), W_OK) != 0) return fmt::format("no permission to write in '{}'", dir.string());
  if (fs::exists(p, ec) && ::access(p.c_str(), W_OK) != 0) return "no permission to overwrite it";
  return store_error;
}

double hip_height(const plant::Trajectory& tr, bool last) {
  if (tr.size() == 0) return std::nan("");
  return (last ? tr.q.back() : tr.q.front())[model::kHipY];
}

struct Summary {
  std::string status, message, controller, output, config;
  double duration_s = 0, t_end_s = 0, cpu_seconds = 0, real_time_factor = 0;
  double hip0_m = 0, hip1_m = 0;
  long samples = 0, events = 0, events_dropped = 0, cvode_steps = 0, rhs_evals = 0;
};

Summary summarize(const config::RunConfig& c, const RunOutcome& o, const std::string& output) {
  Summary s;
  s.status = o.status;
  s.message = o.message;
  s.controller = controller_name(c.controller.type);
  s.output = output;
  s.config = c.source_path;
  s.duration_s = c.simulation.duration_s;
  s.t_end_s = o.trajectory.size() ? o.trajectory.time_s.back() : 0.0;
  s.cpu_seconds = o.cpu_seconds;
  s.real_time_factor = o.cpu_seconds > 0 ? s.t_end_s / o.cpu_seconds : std::nan("");
  s.hip0_m = hip_height(o.trajectory, false);
  s.hip1_m = hip_height(o.trajectory, true);
  s.samples = static_cast<long>(o.trajectory.size());
  s.events = static_cast<long>(o.trajectory.events.size());
  s.events_dropped = o.events_dropped;
  s.cvode_steps = o.cvode_steps;
  s.rhs_evals = o.rhs_evals;
  return s;
}

void write_summary(store::File& f, const Summary& s) {
  store::Group g = f.create_group("summary");
  g.write_attr_string("description",
                      "outcome of the run; names carry units (_s seconds, _m metres); "
                      "real_time_factor = t_end_s / cpu_seconds");
  g.write_attr_string("status", s.status);
  g.write_attr_string("message", s.message);
  g.write_attr_string("controller", s.controller);
  g.write_attr_double("duration_s", s.duration_s);
  g.write_attr_double("t_end_s", s.t_end_s);
  g.write_attr_double("cpu_seconds", s.cpu_seconds);
  g.write_attr_double("real_time_factor", s.real_time_factor);
  g.write_attr_int64("samples", s.samples);
  g.write_attr_int64("events", s.events);
  g.write_attr_int64("events_dropped", s.events_dropped);
  g.write_attr_double("initial_hip_height_m", s.hip0_m);
  g.write_attr_double("final_hip_height_m", s.hip1_m);
  g.write_attr_int64("cvode_steps", s.cvode_steps);
  g.write_attr_int64("rhs_evals", s.rhs_evals);
}

std::string to_json(const Summary& s) {
  std::string j = "{";
  j += fmt::format("\"status\": {}, ", json::string(s.status));
  j += fmt::format("\"message\": {}, ", json::string(s.message));
  j += fmt::format("\"config\": {}, ", json::string(s.config));
  j += fmt::format("\"controller\": {}, ", json::string(s.controller));
  j += fmt::format("\"duration\": {}, ", json::number(s.duration_s));
  j += fmt::format("\"t_end\": {}, ", json::number(s.t_end_s));
  j += fmt::format("\"cpu_seconds\": {}, ", json::number(s.cpu_seconds));
  j += fmt::format("\"real_time_factor\": {}, ", json::number(s.real_time_factor));
  j += fmt::format("\"samples\": {}, ", json::integer(s.samples));
  j += fmt::format("\"events\": {}, ", json::integer(s.events));
  j += fmt::format("\"events_dropped\": {}, ", json::integer(s.events_dropped));
  j += fmt::format("\"initial_hip_height\": {}, ", json::number(s.hip0_m));
  j += fmt::format("\"final_hip_height\": {}, ", json::number(s.hip1_m));
  j += fmt::format("\"cvode_steps\": {}, ", json::integer(s.cvode_steps));
  j += fmt::format("\"rhs_evals\": {}, ", json::integer(s.rhs_evals));
  j += fmt::format("\"output\": {}", json::string(s.output));
  return j + "}\n";
}

std::string to_table(const Summary& s) {
  std::string t = fmt::format("biped simulate: {} (controller: {})\n", s.config, s.controller);
  t += fmt::format("  status          {}\n", s.status);
  if (!s.message.empty()) t += fmt::format("  message         {}\n", s.message);
  t += fmt::format("  simulated time  {:.3f} s of {:.3f} s\n", s.t_end_s, s.duration_s);
  t += fmt::format("  CPU time        {:.3f} s   (real-time factor {:.2f}: simulated s per CPU s)\n",
                   s.cpu_seconds, s.real_time_factor);
  t += fmt::format("  CVODE           {} steps, {} RHS evaluations\n", s.cvode_steps, s.rhs_evals);
  t += fmt::format("  contact events  {}{}\n", s.events,
                   s.events_dropped ? fmt::format(" (+{} not recorded)", s.events_dropped) : "");
  t += fmt::format("  hip height      {:.4f} m -> {:.4f} m\n", s.hip0_m, s.hip1_m);
  t += fmt::format("  output          {} ({} samples)\n", s.output, s.samples);
  return t;
}

}  // namespace

int run_simulate(const SimulateArgs& a) {
  // 1. the config
  config::RunConfig c;
  if (!load_config(a.config, a.overrides, c)) return kExitBadInput;
  const double samples = c.simulation.duration_s * c.simulation.record_rate_Hz;
  if (samples > kMaxSamples) {
    std::fprintf(stderr,
                 "%s: simulation.duration × simulation.record_rate = %.3g samples; expected at most "
                 "%.0f (lower the record rate)\n",
                 a.config.c_str(), samples, kMaxSamples);
    return kExitBadInput;
  }

  // 2. the driver and the initial state
  Driver driver;
  plant::PlantState x0;
  gait::StartState start;  // the walk's (driver empty: controller qdmc)
  try {
    driver = driver_for(c);
    if (driver)
      x0 = initial_state(c);
    else
      start = walk_start(c);
  } catch (const BadInput& e) {
    std::fprintf(stderr, "%s: %s\n", a.config.c_str(), e.what());
    return kExitBadInput;
  }

  // 3. the output file
  std::string output = a.output;
  if (output.empty()) {
    output = (fs::path("output") / fs::path(a.config).stem()).string() + ".h5";
    std::error_code ec;
    fs::create_directories("output", ec);
    if (ec) {
      std::fprintf(stderr, "biped simulate: cannot create the output directory 'output': %s\n",
                   ec.message().c_str());
      return kExitBadInput;
    }
  }
  store::File file;
  try {
    file = store::File(output, store::FileMode::kCreateTruncate);
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "biped simulate: cannot create the output file '%s': %s\n", output.c_str(),
                 why_not_writable(output, e.what()).c_str());
    return kExitBadInput;
  }

  try {
    // 4. what made the file
    store::RunMetadata meta;
    meta.config_yaml = c.resolved_yaml;
    meta.config_path = c.source_path;
    meta.command = this_command_line(a);
    meta.status = "running";
    store::write_run_metadata(file, meta);
    file.flush();

    // 5. the run (walking, controller qdmc, has its own run, file layout and summary)
    if (!driver) return simulate_walk(c, start, output, file, a.json);
    const RunOutcome o = driver(x0);

    // 6. the results
    store::Group run = file.create_group("runs/0");
    store::write_trajectory(run, o.trajectory);
    const Summary s = summarize(c, o, output);
    write_summary(file, s);
    store::write_run_status(file, o.status, o.message);
    file.close();

    // 7. the summary
    const std::string text = a.json ? to_json(s) : to_table(s);
    std::fputs(text.c_str(), stdout);
    if (o.failed) std::fprintf(stderr, "biped simulate: the run failed: %s\n", o.message.c_str());
    return o.failed ? kExitRunFailed : kExitOk;
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "biped simulate: writing '%s' failed: %s\n", output.c_str(), e.what());
    return kExitRunFailed;
  }
}

}  // namespace biped::app
