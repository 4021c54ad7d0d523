#pragma once
// Walking: the phase machine of Sects. 2.2 and 2.4 driving the QDMC global controller.
//
//   swing ──(swing foot touches down: heel contact, HC)──▶ landing
//   landing ──(a point of the landed foot reaches zero velocity: stick)──▶ double support
//   double support ──(back toe leaves the ground, or the planned double-support time is
//                     over)──▶ swing of the back leg
//
// At the start of every phase the dependent gait descriptor is reconstructed from the
// actual state by App. B (gait/reconstruction.hpp), which sets the end-point references
// (swing femur, CoM speed) and the phase's horizon P = duration / sample time. Each sample
// the controller re-linearizes, predicts, solves the QP and applies the first move
// (control/successive_qdmc.hpp). The horizon shrinks by one sample per sample down to the
// minimum horizon, where the end-point objective is held until the event comes.
// Falls (hip too low, trunk past its limit, a knee, the hip or the head at the ground) end
// the run with status "fell"; a numerical failure with status "failed".
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "gait/gait_spec.hpp"
#include "gait/initial_posture.hpp"
#include "plant/plant.hpp"
#include "plant/recorder.hpp"

namespace biped::gait {

enum class Phase : int { kSwing = 0, kLanding = 1, kDoubleSupport = 2 };
const char* to_string(Phase p);

// One step: the swing of one leg and the double support that follows its landing.
struct StepRecord {
  int swing_side = 0;
  double t_toe_off_s = 0.0;       // swing start
  double t_heel_contact_s = 0.0;  // swing end
  double t_stick_s = 0.0;         // double support start
  double t_next_toe_off_s = 0.0;  // double support end (0 while open)
  double step_length_m = 0.0;     // heel to heel at HC
  double push_off_speed_m_per_s = 0.0;  // CoM horizontal velocity at toe-off (swing start)
  // what the reconstruction asked for at the start of the swing
  double planned_step_time_s = 0.0;
  double planned_step_length_m = 0.0;
  double swing_thigh_reference_deg = 0.0;
  double push_off_reference_m_per_s = 0.0;  // for the double support that follows
  bool complete = false;  // its double support ended too
  std::array<double, model::kNx> x_at_contact{};  // state at HC (stride-to-stride convergence)
};

// One controller sample, for diagnosis.
struct SampleRecord {
  double t_s = 0.0;
  Phase phase = Phase::kSwing;
  int horizon = 0;
  int qp_status = 0;      // control::QpStatus
  int qp_iterations = 0;
  int qp_active = 0;      // constraints active at the QP's solution (limits of Eqs. 15–18)
  int sample_status = 0;  // control::SampleStatus (0 ok; else inputs held)
  double qp_condition = std::numeric_limits<double>::quiet_NaN();   // cond₂(H) estimate (QpResult)
  double linear_growth_per_s = std::numeric_limits<double>::quiet_NaN();  // max Re λ(A_c), 1/s
  bool qp_square_root = false;  // solved from the QR factor (ControllerSpec::qp_square_root_condition)
};

struct StageTiming {
  double linearize_s = 0.0, step_response_s = 0.0, matrices_s = 0.0, free_response_s = 0.0, qp_s = 0.0,
         plant_s = 0.0, bookkeeping_s = 0.0;
};

struct WalkResult {
  std::string status = "walked";  // walked | fell | failed
  std::string message;
  double t_end_s = 0.0;
  int cycles_completed = 0;
  int scuffs = 0;  // swing-foot touch-downs behind the stance foot (no heel contact)
  int brushes = 0; // swing_ends_at_rest: touch-downs in front of it that did not end the swing
  // swing_without_reachable_contact: swings begun on the previous plan because App. B's
  // pendulum could not reach the heel contact from their start
  int unplanned_swings = 0;
  plant::Trajectory trajectory;
  std::vector<StepRecord> steps;
  std::vector<SampleRecord> samples;
  StageTiming timing;
  double cpu_seconds = 0.0;
  plant::PlantStats plant_stats;       // CVODE's work: the real plant ...
  plant::PlantStats prediction_stats;  // ... and the controller's free responses
};

struct WalkSettings {
  double record_rate_hz = 1000.0;  // trajectory samples per second (work integrals use them)
  double max_duration_s = 30.0;    // safety stop
  double fall_hip_height_fraction = 0.6;  // of the standing hip height
  double fall_trunk_angle_rad = 60.0 * M_PI / 180.0;
};

// Where a walk begins: the plant's whole state (q, q̇, contact modes and stick anchors) at
// the start of a swing phase of the leg opposite `stance_side`, and the active joint
// torques held from the sample before (u(k−1), which Eq. 11b's move suppression is measured
// from; per joint, model::kJointNames order; passive joints' entries are ignored). The
// toe-off resets of ControllerSpec (relax_swing_leg_at_toe_off, relax_stance_ankle_at_toe_off)
// apply to them as at every toe-off. From the walking posture (initial_posture.hpp) the
// torques are zero; from a recorded walk (store/walk_start.hpp) they are that walk's.
struct StartState {
  plant::PlantState state;
  int stance_side = model::kRight;
  std::array<double, model::kNumJoints> u_Nm{};
};

// The walking posture's start: walking_start_state, its contact modes from the geometry
// (plant::make_state), zero torques.
StartState start_state(const model::Model& m, const WalkingStart& w);

WalkResult walk(const model::Model& m, const GaitSpec& gait, const ControllerSpec& ctrl,
                const plant::IntegratorSettings& plant_settings, const StartState& start,
                const WalkSettings& settings = {});

// The same from the walking posture: walk(m, ..., start_state(m, start), settings).
WalkResult walk(const model::Model& m, const GaitSpec& gait, const ControllerSpec& ctrl,
                const plant::IntegratorSettings& plant_settings, const WalkingStart& start,
                const WalkSettings& settings = {});

}  // namespace biped::gait
