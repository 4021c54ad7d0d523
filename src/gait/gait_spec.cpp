#include "gait/gait_spec.hpp"

#include <stdexcept>

namespace biped::gait {

namespace {
constexpr double kDeg = M_PI / 180.0;
Objective make(const std::string& name, double ref, double weight, bool end_point) {
  Objective o;
  if (!parse_output_name(name, o.output)) throw std::logic_error("unknown output " + name);
  o.reference = ref;
  o.weight = weight;
  o.end_point = end_point;
  return o;
}
}  // namespace

PhaseSpec table_c2_swing() {
  PhaseSpec p;
  p.objectives.push_back(make("swing_knee_flexion", 4.0 * kDeg, 200.0, true));
  Objective femur = make("swing_thigh_angle", 0.0, 2e3, true);
  femur.reconstructed = true;
  p.objectives.push_back(femur);
  p.objectives.push_back(make("stance_knee_flexion", 0.0, 60.0, false));
  Objective trunk = make("trunk_angle", 0.0, 200.0, false);
  trunk.trunk_reference = true;
  p.objectives.push_back(trunk);
  return p;
}

PhaseSpec table_c2_push_off() {
  PhaseSpec p;
  Objective speed = make("com_velocity_x", 0.0, 100.0, true);
  speed.reconstructed = true;
  p.objectives.push_back(speed);
  p.objectives.push_back(make("front_knee_flexion", 20.0 * kDeg, 100.0, true));
  Objective trunk = make("trunk_angle", 0.0, 200.0, false);
  trunk.trunk_reference = true;
  p.objectives.push_back(trunk);
  return p;
}

double reconstructed_reference(const Objective& o, double push_off_speed_m_per_s, double swing_thigh_rad,
                               double trunk_lean_rad) {
  if (o.output.quantity == Quantity::kComVelocityX) return push_off_speed_m_per_s;
  if (o.output.quantity == Quantity::kJointFlexion) return swing_thigh_rad + trunk_lean_rad;  // swing_hip_flexion
  return swing_thigh_rad;
}

GaitSpec basic_gait() {
  GaitSpec g;
  for (auto& l : g.leg) {
    l.step_length_m = 0.75;
    l.push_off_speed_m_per_s = 1.25;
  }
  g.swing = table_c2_swing();
  g.push_off = table_c2_push_off();
  return g;
}

namespace {
// per joint type in this phase, the stance (swing phase) or front (double support) leg's own
// value where given
using PerType = std::array<double, 3>;
using OwnPerType = std::array<std::optional<double>, 3>;
std::array<double, model::kNumJoints> per_joint(const PerType& swing, const PerType& push_off, const OwnPerType& stance,
                                                const OwnPerType& front, bool double_support, int stance_or_front) {
  std::array<double, model::kNumJoints> l{};
  for (int j = 0; j < model::kNumJoints; ++j) {
    const int type = j % 3;
    l[j] = double_support ? push_off[type] : swing[type];
    if (j / 3 != stance_or_front) continue;
    const auto& own = double_support ? front[type] : stance[type];
    if (own) l[j] = *own;
  }
  return l;
}
}  // namespace

std::array<double, model::kNumJoints> move_suppression_of(const ControllerSpec& c, bool double_support,
                                                          int stance_or_front) {
  return per_joint(c.move_suppression, c.push_off_move_suppression, c.stance_move_suppression,
                   c.push_off_front_move_suppression, double_support, stance_or_front);
}

std::array<double, model::kNumJoints> torque_weight_of(const ControllerSpec& c, bool double_support,
                                                       int stance_or_front) {
  return per_joint(c.torque_weight, c.push_off_torque_weight, c.stance_torque_weight, OwnPerType{}, double_support,
                   stance_or_front);
}

}  // namespace biped::gait
