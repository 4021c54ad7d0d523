#pragma once
// Integrator settings of the plant (CVODE, BDF with a dense direct linear solver).
namespace biped::plant {

struct IntegratorSettings {
  double relative_tolerance = 1e-6;
  double absolute_tolerance = 1e-8;   // on q (m, rad) and q̇ (m/s, rad/s)
  double max_step_s = 0.0;            // 0: no limit
  int max_steps_per_call = 20000;     // CVODE mxstep per advance()
  int max_events_per_call = 200;      // mode switches per advance() before giving up (chattering)
};

}  // namespace biped::plant
