#pragma once
// The passive run: the plant (plant.hpp) integrated with zero active joint torque, u = 0 in
//
//   M(q) q̈ = f(q, q̇, u = 0)          (Eq. 1: gravity, passive joint structures, contact)
//
// from a given state over [t₀, t₀ + duration], recording a sample every 1/record_rate s
// (and one at t₀ and one at the end), and stopping at the first numerical failure.
//
// It is what `biped simulate` runs for `controller: {type: none}`: a passive drop, a
// collapse, quiet standing with stiff joints. The plant is advanced one recording interval
// per call (so the integrator is re-initialised at least every 1/record_rate s, as under a
// controller that samples at that rate); mode switches inside an interval are found by the
// root functions and recorded as events.
//
// Stance variants of the passive joints (JointParams::stance, Sect. 3.2.3) are never used
// here: PlantInput::stance is false for both legs, because which leg is the stance leg is a
// phase of the gait, which only the gait controller knows.
//
// The function takes the model, the integrator settings and the initial state rather than a
// RunConfig because the plant layer sits below config (DESIGN.md, "Architecture"); the app
// builds those from the config (app/cmd_simulate.cpp).
//
// A failure is a status with a message, never an exception: the trajectory then ends at the
// last good state, which is recorded as the final sample.
#include <string>

#include "model/model.hpp"
#include "plant/plant.hpp"
#include "plant/recorder.hpp"
#include "plant/settings.hpp"
#include "plant/state.hpp"

namespace biped::plant {

enum class RunStatus { kCompleted = 0, kFailed };
// "completed", "failed" (the names stored in HDF5 and printed).
const char* to_string(RunStatus s);

struct PassiveRunSettings {
  double duration_s = 1.0;        // simulated time from the initial state's t_s
  double record_rate_Hz = 500.0;  // samples per second (> 0)
};

struct PassiveRunResult {
  RunStatus status = RunStatus::kCompleted;
  std::string message;      // why it failed ("" when completed), with the simulated time
  Trajectory trajectory;    // samples at t₀, t₀ + 1/rate, …, the end (or the failure)
  PlantState final_state;   // the state at the last sample
  double cpu_seconds = 0.0; // CPU time of the calling thread spent in the run
  PlantStats stats;         // CVODE steps, RHS and Jacobian evaluations, mode switches
  int events_dropped = 0;   // mode switches past an interval's EventBuffer capacity (not in
                            // trajectory.events; counted in stats.events)
};

// Runs the plant with u = 0 from `initial`. Throws only std::invalid_argument for settings
// that are not positive and finite; every failure of the run itself is in the result.
PassiveRunResult run_passive(const model::Model& model, const IntegratorSettings& integrator,
                             const PlantState& initial, const PassiveRunSettings& settings);

}  // namespace biped::plant
