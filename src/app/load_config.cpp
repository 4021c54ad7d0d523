// app::load_config (commands.hpp): the config loading every subcommand that reads a run
// config shares.
#include <cstdio>

#include "app/commands.hpp"
#include "config/error.hpp"
#include "config/run_config.hpp"

namespace biped::app {

bool load_config(const std::string& path, const std::vector<std::string>& overrides, config::RunConfig& out) {
  try {
    out = config::load_run_config(path, overrides);
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return false;
  }
  return true;
}

}  // namespace biped::app
