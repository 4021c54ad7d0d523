// biped model: placeholder until the config loader lands.
#include <cstdio>

#include "app/commands.hpp"

namespace biped::app {
int run_model(const ModelArgs&) {
  std::fprintf(stderr, "biped model: not implemented yet\n");
  return kExitRunFailed;
}
}  // namespace biped::app
