// biped simulate: placeholder until the plant lands.
#include <cstdio>

#include "app/commands.hpp"

namespace biped::app {
int run_simulate(const SimulateArgs&) {
  std::fprintf(stderr, "biped simulate: not implemented yet\n");
  return kExitRunFailed;
}
}  // namespace biped::app
