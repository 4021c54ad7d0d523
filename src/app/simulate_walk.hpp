#pragma once
// biped simulate, controller qdmc: walk, write /runs/0 (store/walk.hpp), print, exit code.
#include <string>

#include "config/run_config.hpp"
#include "gait/walker.hpp"
#include "store/hdf5.hpp"

namespace biped::app {

// Runs the walk of config c from `start` (store::walk_start_of(c)) into the open file (root
// metadata already written) and prints its summary (a table, or JSON). Returns 0 when the
// biped walked all cycles, 1 when it fell or failed (the file holds the run either way).
int simulate_walk(const config::RunConfig& c, const gait::StartState& start, const std::string& output,
                  store::File& file, bool json);

}  // namespace biped::app
