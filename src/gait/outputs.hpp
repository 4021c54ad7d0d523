#pragma once
// The controlled outputs of the global controller (Table C2), and the outputs used only
// as constraints ("exposed by the environment and the biped itself", Sect. 2.2).
//
// Units of every output (the weights γ of Table C2 are only meaningful with them): SI.
//   joint flexion      rad   hip flexion +, knee flexion +, ankle dorsiflexion +
//   segment angle      rad   angle from the vertical, pointing forward + (a thigh or shank
//                            ahead of the joint above it; the trunk leaning forward)
//   CoM velocity x     m/s   whole-body centre of mass, horizontal
// Table C2 lists its references in degrees, but its weights only make sense for outputs in
// radians: in degrees an error of 0.3 m/s in the CoM speed (γ 100) would weigh 30 against
// 2400 for 24° of front knee flexion (γ 100), and the push-off would not regulate V_TO at
// all; in radians they weigh 30 and 42. So outputs are SI and references are converted.
//   normal force       N     ground normal force of a contact point (constraint outputs)
//   point height       m     a contact point's distance above the ground, along the normal
//                            (foot clearance constraints)
//   segment rate       rad/s the rate of a segment angle (<leg>_thigh_rate, _shank_rate,
//                            _foot_rate)
//   joint rate         rad/s the rate of a joint flexion (<leg>_hip_rate, _knee_rate, _ankle_rate)
//   point velocity     m/s   a contact point's velocity along the ground, forward +
//                            (<leg>_heel_velocity, _ball_velocity)
//   centre of pressure m     a foot's CoP ahead of its ankle, along the ground (kCenterOfPressure)
//   angular momentum   kg m²/s  the whole body's about its own CoM (kAngularMomentum,
//                            "angular_momentum"), counter-clockwise + (x forward, y up: the
//                            sense of a leg swinging forward, of the trunk leaning back)
// In terms of types.hpp: hip flexion = θ_hip, knee flexion = −θ_knee, ankle dorsiflexion =
// θ_ankle; thigh/shank/foot angle = φ, trunk forward lean = −φ_trunk.
//
// Outputs name legs by their role in the current phase: in the swing phase "swing" and
// "stance", in double support "front" (the leg that just landed) and "back" (the leg pushing
// off); "right" and "left" name a leg outright.
#include <string>

#include "model/model.hpp"

namespace biped::gait {

// kComRadialVelocity: d/dt |CoM − ankle| of a leg's ankle (the App. B pendulum's rod
// lengthening; 0 = the CoM moves on the pendulum's arc, > 0 = the body leaves it, as in a
// flight phase), m/s.
// kSegmentRate: a segment angle's rate (rad/s, same sign as the angle); kJointRate: a joint's
// flexion rate (rad/s, same sign as its kJointFlexion: <leg>_ankle_rate > 0 dorsiflexing);
// kPointVelocityX: a
// contact point's velocity along the ground (m/s, forward +): with an end-point reference 0 the
// swing leg arrives at heel contact at rest against the ground (swing-leg retraction).
// kCenterOfPressure: the point of application of a foot's ground normal forces (heel and
// ball, each by the frozen contact's spring-damper law, 0 in the air), its distance ahead of
// that foot's ankle along the ground, m; 0 for a foot with no load. In single stance the
// ankle's moment is about this distance times the body weight (foot mass neglected): a
// CoP under the ankle is a flat, passive stance foot (the paper's), one at the ball a foot
// pushing off.
// kAngularMomentum: model::angular_momentum_about_com. App. B's pendulum is a point mass, so
// it has none; where the body's changes, the ground's force is not aimed at the CoM, and the
// CoM's speed changes otherwise than the pendulum's (README "Where the swing's speed goes").
// Humans keep it small over the whole cycle (Herr & Popovic 2008, J. Exp. Biol. 211: 467).
enum class Quantity {
  kJointFlexion, kSegmentAngle, kComVelocityX, kNormalForce, kPointHeight, kComRadialVelocity,
  kSegmentRate, kPointVelocityX, kCenterOfPressure, kJointRate, kAngularMomentum
};
enum class LegRole { kNone, kSwing, kStance, kFront, kBack, kRight, kLeft };

// An output as named in the config, before the phase assigns legs to roles.
struct OutputSpec {
  Quantity quantity = Quantity::kJointFlexion;
  LegRole role = LegRole::kNone;
  int part = 0;  // joint: 0 hip, 1 knee, 2 ankle; segment: 0 trunk, 1 thigh, 2 shank, 3 foot;
                 // contact point: 0 heel, 1 ball
  std::string name;  // as in the config, e.g. "swing_knee_flexion"
};

// Parses names such as "swing_knee_flexion", "stance_hip_flexion", "back_ankle_dorsiflexion",
// "swing_thigh_angle", "swing_shank_angle", "trunk_angle", "trunk_rate", "com_velocity_x",
// "front_heel_normal_force". Returns false for an unknown name.
bool parse_output_name(const std::string& name, OutputSpec& out);
// Every accepted output name pattern, for error messages and docs.
std::string output_name_help();

// An output with its legs assigned: evaluated on a state.
struct ResolvedOutput {
  Quantity quantity = Quantity::kJointFlexion;
  int index = 0;  // joint (model::Joint), segment (model::Segment) or contact point
  double sign = 1.0;
  double scale = 1.0;  // rad → deg for angles
  bool operator==(const ResolvedOutput& o) const {
    return quantity == o.quantity && index == o.index && sign == o.sign && scale == o.scale;
  }
};

// Legs by role: which side swings (swing phase) or is in front (double support).
struct Roles {
  int swing_or_back = model::kLeft;   // side of the swing leg / back leg
  int stance_or_front = model::kRight;  // side of the stance leg / front leg
  bool double_support = false;
};

ResolvedOutput resolve(const OutputSpec& o, const Roles& roles);

}  // namespace biped::gait
