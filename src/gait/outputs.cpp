#include "gait/outputs.hpp"

#include <cmath>

namespace biped::gait {

namespace {
constexpr double kRadToDeg = 1.0;  // outputs are in radians (see outputs.hpp)

bool starts_with(const std::string& s, const std::string& p, std::string& rest) {
  if (s.compare(0, p.size(), p) != 0) return false;
  rest = s.substr(p.size());
  return true;
}
}  // namespace

bool parse_output_name(const std::string& name, OutputSpec& out) {
  out = OutputSpec{};
  out.name = name;
  if (name == "trunk_angle") {
    out.quantity = Quantity::kSegmentAngle;
    out.part = 0;
    return true;
  }
  if (name == "trunk_rate") {
    out.quantity = Quantity::kSegmentRate;
    out.part = 0;
    return true;
  }
  if (name == "com_velocity_x") {
    out.quantity = Quantity::kComVelocityX;
    return true;
  }
  if (name == "angular_momentum") {
    out.quantity = Quantity::kAngularMomentum;
    return true;
  }
  static const std::pair<const char*, LegRole> roles[] = {
      {"swing_", LegRole::kSwing}, {"stance_", LegRole::kStance}, {"front_", LegRole::kFront},
      {"back_", LegRole::kBack},   {"right_", LegRole::kRight},   {"left_", LegRole::kLeft}};
  std::string rest;
  for (const auto& r : roles) {
    if (!starts_with(name, r.first, rest)) continue;
    out.role = r.second;
    if (rest == "hip_flexion") { out.quantity = Quantity::kJointFlexion; out.part = 0; return true; }
    if (rest == "knee_flexion") { out.quantity = Quantity::kJointFlexion; out.part = 1; return true; }
    if (rest == "ankle_dorsiflexion") { out.quantity = Quantity::kJointFlexion; out.part = 2; return true; }
    if (rest == "thigh_angle") { out.quantity = Quantity::kSegmentAngle; out.part = 1; return true; }
    if (rest == "shank_angle") { out.quantity = Quantity::kSegmentAngle; out.part = 2; return true; }
    if (rest == "foot_angle") { out.quantity = Quantity::kSegmentAngle; out.part = 3; return true; }
    if (rest == "heel_normal_force") { out.quantity = Quantity::kNormalForce; out.part = 0; return true; }
    if (rest == "ball_normal_force") { out.quantity = Quantity::kNormalForce; out.part = 1; return true; }
    if (rest == "heel_height") { out.quantity = Quantity::kPointHeight; out.part = 0; return true; }
    if (rest == "ball_height") { out.quantity = Quantity::kPointHeight; out.part = 1; return true; }
    if (rest == "hip_rate") { out.quantity = Quantity::kJointRate; out.part = 0; return true; }
    if (rest == "knee_rate") { out.quantity = Quantity::kJointRate; out.part = 1; return true; }
    if (rest == "ankle_rate") { out.quantity = Quantity::kJointRate; out.part = 2; return true; }
    if (rest == "thigh_rate") { out.quantity = Quantity::kSegmentRate; out.part = 1; return true; }
    if (rest == "shank_rate") { out.quantity = Quantity::kSegmentRate; out.part = 2; return true; }
    if (rest == "foot_rate") { out.quantity = Quantity::kSegmentRate; out.part = 3; return true; }
    if (rest == "heel_velocity") { out.quantity = Quantity::kPointVelocityX; out.part = 0; return true; }
    if (rest == "ball_velocity") { out.quantity = Quantity::kPointVelocityX; out.part = 1; return true; }
    if (rest == "com_radial_velocity") { out.quantity = Quantity::kComRadialVelocity; return true; }
    if (rest == "center_of_pressure") { out.quantity = Quantity::kCenterOfPressure; return true; }
    return false;
  }
  return false;
}

std::string output_name_help() {
  return "trunk_angle, trunk_rate, com_velocity_x, angular_momentum, or <leg>_<what> with <leg> one of swing, stance, front, back, "
         "right, left and <what> one of hip_flexion, knee_flexion, ankle_dorsiflexion, thigh_angle, "
         "shank_angle, foot_angle, thigh_rate, shank_rate, foot_rate, hip_rate, knee_rate, ankle_rate, "
         "heel_normal_force, "
         "ball_normal_force, heel_height, ball_height, heel_velocity, ball_velocity, com_radial_velocity, "
         "center_of_pressure";
}

ResolvedOutput resolve(const OutputSpec& o, const Roles& roles) {
  ResolvedOutput r;
  r.quantity = o.quantity;
  int side = model::kRight;
  switch (o.role) {
    case LegRole::kSwing:
    case LegRole::kBack: side = roles.swing_or_back; break;
    case LegRole::kStance:
    case LegRole::kFront: side = roles.stance_or_front; break;
    case LegRole::kRight: side = model::kRight; break;
    case LegRole::kLeft: side = model::kLeft; break;
    case LegRole::kNone: break;
  }
  switch (o.quantity) {
    case Quantity::kJointFlexion:
    case Quantity::kJointRate:
      r.index = model::joint_of(side, o.part);
      r.sign = (o.part == 1) ? -1.0 : 1.0;
      r.scale = kRadToDeg;
      break;
    case Quantity::kSegmentAngle:
    case Quantity::kSegmentRate:
      if (o.part == 0) {
        r.index = model::kTrunk;
        r.sign = -1.0;
      } else {
        r.index = (o.part == 1) ? model::thigh_of(side) : (o.part == 2) ? model::shank_of(side) : model::foot_of(side);
        r.sign = 1.0;
      }
      r.scale = kRadToDeg;
      break;
    case Quantity::kComVelocityX:
    case Quantity::kAngularMomentum:
      break;
    case Quantity::kNormalForce:
    case Quantity::kPointHeight:
    case Quantity::kPointVelocityX:
      r.index = (o.part == 0) ? model::heel_of(side) : model::ball_of(side);
      break;
    case Quantity::kComRadialVelocity:
    case Quantity::kCenterOfPressure:
      r.index = model::foot_of(side);
      break;
  }
  return r;
}

}  // namespace biped::gait
