#pragma once
// The immutable model: everything that defines the mechanical system of one simulation.
// Loaded and validated once, then shared read-only by every thread and every run.
#include <array>

#include "model/body.hpp"
#include "model/contact.hpp"
#include "model/joints.hpp"

namespace biped::model {

enum class HumanPassiveJoints { kNone, kHipsKnees, kAnkles, kAll };

struct Model {
  BodyParams body;
  std::array<JointParams, kNumJoints> joints;
  ContactParams contact;
  Ground ground;
  double gravity_m_per_s2 = 9.81;
  // Switches for tests of invariants (energy, momentum); all on for walking.
  bool joint_damping = true;
  bool joint_stops = true;
  // Riener & Edrich's passive moments from human data added to Table C1's (joints.hpp), at
  // no joint, at the hips and knees (the joints for which the paper cites human data), at
  // the ankles only, or at every joint; none: the paper's linear springs and our soft stops.
  HumanPassiveJoints riener_edrich = HumanPassiveJoints::kNone;
};

// The default model: Winter's body scaled to the given mass and height, Table C1 joints,
// App. C contact, level ground.
Model default_model(double mass_kg = 80.0, double height_m = 1.90);

// Per-sample inputs to the plant: active joint torques (held constant over a sample: zero-
// order hold) and which leg is the stance leg (selects phase-dependent passive properties).
struct PlantInput {
  std::array<double, kNumJoints> torque_Nm{};
  std::array<bool, 2> stance{};  // [right, left]: leg currently bears weight
};

// Discrete contact state of the four points: the plant owns and copies it.
struct ContactState {
  std::array<ContactMode, kNumContacts> mode{};
  std::array<double, kNumContacts> anchor_x{};  // stick anchor, world
  std::array<double, kNumContacts> anchor_y{};
};

}  // namespace biped::model
