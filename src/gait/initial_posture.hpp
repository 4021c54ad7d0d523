#pragma once
// The walking start: the biped at the beginning of a swing phase (just after toe-off),
// moving forward — "from initial conditions a symmetric cyclic gait is generated within one
// step" (Sect. 3.1). The stance foot is flat on the ground, the stance knee straight and the
// stance leg inclined so that the hip is behind the ankle; the swing leg is behind, knee
// flexed, toe down, clear of the ground. The velocities rotate the stance leg about its
// ankle (the stance foot does not move), so the hip moves at `speed` along the leg's arc.
#include "model/dynamics.hpp"

namespace biped::gait {

struct WalkingStart {
  int stance_side = model::kRight;
  double speed_m_per_s = 1.25;                     // hip horizontal velocity
  double stance_leg_angle_rad = 15.0 * M_PI / 180; // φ of the straight stance leg (ankle ahead of hip: +)
  double swing_thigh_angle_rad = -15.0 * M_PI / 180;
  double swing_knee_flexion_rad = 40.0 * M_PI / 180;  // toe-off: knee flexed ~40° (REFERENCE §5)
  double swing_foot_angle_rad = -30.0 * M_PI / 180;  // toe down
  double swing_thigh_rate_rad_per_s = 3.0;           // the swing leg already moving forward
  double swing_knee_flexion_rate_rad_per_s = 3.0;    // knee still flexing at toe-off
  double trunk_angle_rad = 0.0;                      // forward lean +
  double penetration_m = 2.0e-4;                     // stance sole in the ground (≈ static load)
  double stance_ankle_x_m = 0.0;
};

// q and q̇ of the walking start on the model's ground.
void walking_start_state(const model::Model& m, const WalkingStart& w, model::VecQd& q, model::VecQd& qd);

}  // namespace biped::gait
