#pragma once
// The biped as the QDMC controller sees it (control/controlled_plant.hpp): the plant state,
// the actuated joint torques as inputs, the phase's outputs, and the linearization with the
// contact modes frozen (DESIGN.md "The controller", step 1).
//
//   x = (q, q̇) (18), u = torques of the actuated joints (nu ≤ 6), y = the phase's outputs.
//   A_c = ∂F/∂x, B_c = ∂F/∂u at the current state, modes and anchors frozen;
//   C = ∂y/∂x (angles are linear in q; the CoM velocity and the contact normal forces are
//   differentiated by central differences).
// The prediction (free response y*) integrates a copy of the state with this object's own
// CVODE plant, which handles touch-downs inside the horizon exactly as the real plant does.
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "control/controlled_plant.hpp"
#include "gait/outputs.hpp"
#include "plant/plant.hpp"

namespace biped::gait {

struct BipedState : control::ControlledPlant::State {
  plant::PlantState s;
  // A prediction that has stopped at a touch-down (set_predict_until_touch_down): advance()
  // leaves the state where it is, so its outputs are held.
  bool held = false;
};

class BipedPlant : public control::ControlledPlant {
 public:
  BipedPlant(const model::Model& m, const plant::IntegratorSettings& prediction_settings);

  int num_states() const override { return model::kNx; }
  int num_inputs() const override { return static_cast<int>(actuated_.size()); }
  int num_outputs() const override { return static_cast<int>(outputs_.size()); }

  // The outputs of the current phase and the legs' roles (sets PlantInput::stance too).
  void set_outputs(const std::vector<ResolvedOutput>& outputs, const std::array<bool, 2>& stance);
  // Contact points that the LINEARIZATION treats as off the ground even while they touch it
  // (the nonlinear free response always uses the true modes). In double support the back
  // heel: push-off is the back foot pivoting on its ball, and a heel frozen in stick would
  // make the linear model's ankle push the body backwards (the flat-foot ankle strategy).
  void set_linearize_as_air(const std::array<bool, model::kNumContacts>& mask) { as_air_ = mask; }
  // Contact points in the air that the LINEARIZATION treats as pinned where they are: a stick
  // spring-damper (K_gx, K_gy, D_gx, D_gy along the ground's tangent and normal) anchored at
  // the point, carrying no force at the linearization point, so that A gains
  //   ∂q̈/∂q −= M⁻¹ Jᵀ K J,   ∂q̈/∂q̇ −= M⁻¹ Jᵀ D J      (J the point's 2 × 9 Jacobian)
  // exactly the linearization of a touching point at rest. In double support the front ball
  // before it lands (controller.push_off_front_ball_pinned): the foot lands flat within a
  // few samples, but a ball frozen in the air lets the linear model turn the foot freely
  // about its heel for the whole horizon.
  void set_linearize_pinned(const std::array<bool, model::kNumContacts>& mask) { pinned_ = mask; }
  // Contact points that the PREDICTION (free and nonlinear step responses) lets pass through
  // the ground while they are in the air (plant::Plant::set_no_touch_down): the swing foot,
  // so that the free response agrees with the linearization, which has it in the air.
  void set_predict_in_air(const std::array<bool, model::kNumContacts>& mask) { plant_.set_no_touch_down(mask); }
  // Contact points at whose first touch-down (air to a ground mode) the PREDICTION stops:
  // advance() ends at that event, and every later advance() of that state leaves it there, so
  // the outputs after it are the touch-down's (the swing foot: its end points are for the
  // heel contact, not for the posture after the floor has turned the foot flat).
  void set_predict_until_touch_down(const std::array<bool, model::kNumContacts>& mask) {
    until_touch_down_ = mask;
    any_until_touch_down_ = std::find(mask.begin(), mask.end(), true) != mask.end();
  }

  void linearize(const State& s, const Eigen::Ref<const Eigen::VectorXd>& u, Eigen::Ref<Eigen::MatrixXd> A_c,
                 Eigen::Ref<Eigen::MatrixXd> B_c, Eigen::Ref<Eigen::MatrixXd> C) override;
  void outputs(const State& s, Eigen::Ref<Eigen::VectorXd> y) override;
  bool advance(State& s, const Eigen::Ref<const Eigen::VectorXd>& u, double dt_s) override;
  void copy_state(const State& src, State& dst) const override;
  std::unique_ptr<State> clone_state(const State& s) const override;
  const std::string& last_error() const override { return plant_.last_error(); }

  // Torques of all six joints from the input vector (zero for passive joints).
  model::PlantInput plant_input(const Eigen::Ref<const Eigen::VectorXd>& u) const;
  const std::vector<int>& actuated_joints() const { return actuated_; }
  const plant::PlantStats& prediction_stats() const { return plant_.stats(); }

  // The value of one resolved output at a state.
  static double output_value(const model::Model& m, const ResolvedOutput& o, const plant::PlantState& s);

 private:
  void add_pinned_points(const plant::PlantState& s, Eigen::Ref<Eigen::MatrixXd> A_c) const;
  const model::Model& model_;
  plant::Plant plant_;
  std::vector<int> actuated_;
  std::vector<ResolvedOutput> outputs_;
  std::array<bool, 2> stance_{};
  std::array<bool, model::kNumContacts> as_air_{};
  std::array<bool, model::kNumContacts> pinned_{};
  std::array<bool, model::kNumContacts> until_touch_down_{};
  bool any_until_touch_down_ = false;
  plant::EventBuffer events_;  // the touch-downs of one advance (fixed capacity: no allocation)
};

}  // namespace biped::gait
