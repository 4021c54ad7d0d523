#pragma once
// One sample of the global controller for the biped: the phase's objectives turned into a
// QDMC problem (Eqs. 2–21) and solved by successive linearization (control/successive_qdmc).
#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "gait/biped_plant.hpp"
#include "gait/gait_spec.hpp"

namespace biped::gait {

struct SampleRecord;
struct StageTiming;

// One output's role in this sample: an objective (weight > 0) and/or a limit.
struct SampleObjective {
  const std::string* name = nullptr;  // the output's config name (diagnostics), if it has one
  double weight = 0.0;
  bool end_point = false;
  double reference = 0.0;
  double y_min = -std::numeric_limits<double>::infinity();
  double y_max = std::numeric_limits<double>::infinity();
  int limit_samples = 0;  // > 0: the limits hold for samples 1..limit_samples only
  int limit_from = 1;     // ... and from sample limit_from on (earlier samples unlimited)
  // ramp_time_s > 0: the reference is not constant but a straight line from ramp_from now to
  // `reference` ramp_time_s later, `reference` after that (at predicted sample m:
  // reference + (ramp_from − reference)·max(0, 1 − m·Δt/ramp_time_s))
  double ramp_from = 0.0;
  double ramp_time_s = 0.0;
};

// The reference of `so` at predicted sample m ≥ 1 (sample time dt): `reference`, or its ramp.
double ramp_reference(const SampleObjective& so, int m, double dt);

struct SampleProblem {
  int horizon = 1;
  std::array<bool, 2> stance{};  // legs bearing weight (phase-dependent passive joints)
  std::array<bool, model::kNumContacts> linearize_as_air{};  // see BipedPlant::set_linearize_as_air
  std::array<bool, model::kNumContacts> linearize_pinned{};  // see BipedPlant::set_linearize_pinned
  std::array<bool, model::kNumContacts> predict_in_air{};    // see BipedPlant::set_predict_in_air
  std::array<bool, model::kNumContacts> predict_until_touch_down{};  // see BipedPlant::set_predict_until_touch_down
  std::array<double, model::kNumJoints> move_suppression{};  // λ of each joint this sample (Eq. 11b)
  std::array<double, model::kNumJoints> torque_weight{};     // ρ of each joint this sample (ControllerSpec)
  int min_horizon = 3;  // P_min of this sample (QdmcSettings::min_horizon)
  control::StepResponseMethod step_response = control::StepResponseMethod::kLinearized;  // this sample's S_i
  control::LinearizationPoint linearization = control::LinearizationPoint::kEverySample;  // this phase's
  bool phase_start = false;  // this sample is its phase's first
  bool free_response_along_plan = false;  // see SuccessiveQdmc::set_free_response_along_last_plan
  std::vector<ResolvedOutput> outputs;
  std::vector<SampleObjective> objectives;  // one per output
};

class ControlStep {
 public:
  ControlStep(BipedPlant& plant, const ControllerSpec& spec);
  ~ControlStep();
  // Computes u(k) from u(k−1) (in/out) at the current state.
  bool step(const BipedState& state, Eigen::VectorXd& u, const SampleProblem& p, SampleRecord& rec,
            StageTiming& timing);
  const std::string& last_error() const { return error_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string error_;
};

}  // namespace biped::gait
