#pragma once
// The subcommands of the biped executable. Each lives in its own app/cmd_<name>.cpp and
// returns the process exit code: 0 success, 1 a run or sweep had failures (results still
// written), 2 bad input (config, flags). main.cpp parses the flags and dispatches.
#include <limits>
#include <string>
#include <vector>

namespace biped::config {
struct RunConfig;
}

namespace biped::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

// Loads CONFIG with its --set overrides into `out`; on a config error prints it (file:line:col,
// key, value, expected) to stderr and returns false: the caller exits with kExitBadInput.
bool load_config(const std::string& path, const std::vector<std::string>& overrides, config::RunConfig& out);

struct ModelArgs {
  std::string config;  // empty: the defaults
  std::vector<std::string> overrides;  // --set key=value
  bool json = false;
};
int run_model(const ModelArgs& a);

struct SimulateArgs {
  std::string config;
  std::string output;  // -o; empty: output/<config stem>.h5
  std::vector<std::string> overrides;
  bool json = false;
};
int run_simulate(const SimulateArgs& a);

struct SweepArgs {
  std::string sweep;   // the sweep YAML (sweep/sweep_spec.hpp)
  std::string output;  // -o; empty: output/<sweep stem>.h5
  int threads = 0;     // --threads; 0: OpenMP's default (OMP_NUM_THREADS or the cores)
  bool resume = false; // --resume: compute only the points the journal lacks
};
int run_sweep(const SweepArgs& a);  // app/cmd_sweep.cpp

struct AnalyzeArgs {
  std::string file;  // a sweep's HDF5 file
  bool json = false;
  double max_flight_s = std::numeric_limits<double>::infinity();  // --max-flight (analysis/optimal_step.hpp)
  std::string replicates;             // --replicates KEY: the grid axis whose values repeat each point
  double min_walked_fraction = 0.5;   // --min-walked-fraction F (analysis/sweep_analysis.hpp)
};
int run_analyze(const AnalyzeArgs& a);  // app/cmd_analyze.cpp

struct BenchArgs {
  std::string config = "configs/basic_gait.yaml";
  std::vector<std::string> overrides;  // --set key=value
  bool json = false;
  int repeat = 1;  // --repeat: walks in this process; the fastest is reported
  std::vector<std::string> against;  // --against key=value: a baseline's extra overrides
};
int run_bench(const BenchArgs& a);  // app/cmd_bench.cpp

}  // namespace biped::app
