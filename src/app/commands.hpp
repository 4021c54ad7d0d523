#pragma once
// The subcommands of the biped executable. Each lives in its own app/cmd_<name>.cpp and
// returns the process exit code: 0 success, 1 a run or sweep had failures (results still
// written), 2 bad input (config, flags). main.cpp parses the flags and dispatches.
#include <string>
#include <vector>

namespace biped::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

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

}  // namespace biped::app
