#pragma once
// What a gait run is asked to do: the gait descriptors (Sect. 2.2), the objectives of each
// phase (Table C2) and the controller's settings (Sect. 2.3). Plain data with the paper's
// defaults; the config layer fills it from YAML.
//
// Table C2 (angles in degrees, speeds in m/s; R = reconstructed, App. B):
//   swing phase:  swing knee flexion 4 (end point, γ 200), swing femur R (end point, γ 2e3),
//                 stance knee flexion 0 (continuous, γ 60), trunk 0 (continuous, γ 200)
//   push off:     CoM speed x R (end point, γ 100), front knee flexion 20 (end point, γ 100),
//                 trunk 0 (continuous, γ 200)
// The weights γ multiply the output errors in the units of gait/outputs.hpp (SI: rad, m/s;
// see there why the paper's weights must mean radians).
//
// Choices the paper leaves open, each a setting here (defaults and why):
//   sample_time 0.03 s       — 14 samples for the paper's 0.42 s swing, 6 for its 0.17 s
//                              double support. Measured on the basic gait: at 0.01 s the
//                              second swing overran its plan by 90 % and landed at 0.43 m; at
//                              0.03 s both first steps land within 3 % of the commanded
//                              0.75 m (0.767 and 0.762 m), at a third of the CPU time. Each
//                              move then acts for 30 ms, and the linear model is trusted over
//                              fewer, longer samples.
//   move_suppression λ       — not given by the paper (Eq. 11b). Per N m of torque move; see
//                              the defaults in ControllerSpec and the README for the reasoning.
//   min_horizon 3 samples    — the shrinking horizon's last samples leave few degrees of
//                              freedom; below 3 the end-point objective is held at 3.
//   toe-off                  — push-off objectives hold until the back toe leaves the ground
//                              or the planned double-support time has elapsed, whichever is
//                              first; then the swing phase begins (its objectives pull the
//                              toe off if it is still down).
#include "control/successive_qdmc.hpp"
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gait/outputs.hpp"
#include "plant/settings.hpp"

namespace biped::gait {

struct Objective {
  OutputSpec output;
  bool reconstructed = false;  // reference from App. B (swing femur or swing hip, CoM speed)
  bool trunk_reference = false;  // reference = gait.trunk_angle
  double reference = 0.0;      // in the output's units (gait/outputs.hpp): rad, m/s
  double weight = 0.0;         // γ
  bool end_point = false;      // false: continuous
};

// A constraint on an output over the horizon (Eq. 16); ±inf = absent. The limit holds only
// for predicted samples between start_fraction and active_fraction of the phase's planned
// duration (a swing-foot clearance limit must start after toe-off and let the foot come down
// for heel contact); 0 and 1: the whole horizon.
struct OutputLimit {
  OutputSpec output;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  double start_fraction = 0.0;
  double active_fraction = 1.0;
};

struct PhaseSpec {
  std::vector<Objective> objectives;
  std::vector<OutputLimit> limits;
};

// The descriptors of one leg: S and T of the step it takes as the swing leg, V_TO of the
// push-off it makes as the back leg. Exactly two of the three are given.
struct LegDescriptors {
  std::optional<double> step_length_m;
  std::optional<double> step_time_s;
  std::optional<double> push_off_speed_m_per_s;
};

struct GaitSpec {
  std::array<LegDescriptors, 2> leg;  // [right, left]
  double double_support_time_s = 0.17;
  double trunk_angle_rad = 0.0;       // forward lean positive
  int cycles = 10;
  double swing_knee_flexion_at_contact_rad = 4.0 * M_PI / 180.0;  // App. B posture at HC
  double swing_ankle_at_contact_rad = 0.0;
  // Not in Table C2: an end-point objective on the back knee at the end of double support
  // (human toe-off ≈ 40° of knee flexion, REFERENCE.md §5): without it the back knee leaves
  // the ground straight, on its extension stop, and the swing begins with the toe on the
  // ground. 0 disables it.
  double back_knee_flexion_at_toe_off_rad = 0.0;
  double back_knee_weight = 100.0;
  // Not in Table C2: a continuous objective keeping the stance foot flat on the ground in
  // the swing phase (the paper's model keeps it flat during single stance, Sect. 3.1): the
  // force limits only guard points in contact, so a stance toe that lifts is unprotected
  // and the stance ankle becomes a lever for the swing objectives. 0 disables it.
  double stance_foot_flat_weight = 0.0;
  // Not in Table C2: an end-point objective on the swing ankle at heel contact, reference
  // swing_ankle_at_contact_rad (the App. B posture): how flat the foot lands decides how
  // hard its ball slaps down after heel strike. 0 disables it.
  double swing_ankle_weight = 0.0;
  // Not in Table C2: a continuous objective in double support lowering the front foot from
  // its angle at heel contact to flat (the ground slope) along a straight reference that
  // reaches flat front_foot_flat_time_s after heel contact, flat after that. Table C2's
  // double-support objectives say nothing about the front foot, and with the ball in the air
  // the linearization sees a plantarflexing front ankle as pushing the shank forward: the
  // foot slaps down onto its ball within 50 ms and the CoM speed drops by a third (README
  // "Walking"). Humans lower the foot with eccentric dorsiflexor (tibialis anterior) work and
  // reach foot flat at ~8-12 % of the gait cycle (~0.1 s). 0 disables it; the basic gait
  // and the experiments use γ 50 since session 25 (README "The front foot lowered to flat").
  double front_foot_flat_weight = 0.0;
  double front_foot_flat_time_s = 0.1;
  // true: that objective keeps the front foot down rather than lowering it. It starts when
  // the front ball first touches the ground after heel contact (foot flat; till then the
  // foot turns down about its heel by itself, as it does without the objective), with the
  // reference flat from there on and no ramp. A ramp the foot runs ahead of asks for
  // dorsiflexion: the QP then holds the forefoot up against the floor. Measured, not used:
  // the ramp's braking of the foot's fall is what steadies the gait (README "The front foot
  // lowered to flat").
  bool front_foot_flat_after_ball_contact = false;
  PhaseSpec swing;
  PhaseSpec push_off;
};

struct ControllerSpec {
  double sample_time_s = 0.03;
  // λ per joint, in 1/(N m) units of the cost (Eq. 11b): hip, knee, ankle (both sides).
  // Not given by the paper. A move of Δu N m costs (λ Δu)²; with outputs in rad and m/s
  // and Table C2's γ, λ = 1 makes a 35 N m move cost as much as 1° of swing-femur error at
  // heel contact (γ 2e3). In double support the ankles get λ = 0.2: the push-off must be
  // able to spend ~100 N m of ankle torque on 0.3–0.4 m/s of CoM speed (γ 100), which
  // costs (0.2·100)² = 400 against (100·0.3)² = 900 and would never pay at λ = 1
  // ((1·100)² = 1e4). See README "Walking".
  std::array<double, 3> move_suppression = {1.0, 1.0, 1.0};
  // λ of hips, knees and ankles in double support (push-off). The ankles get 0.2 (above); in
  // the swing phase they keep move_suppression's value, so the stance ankle is not the
  // cheapest lever for the swing objectives.
  std::array<double, 3> push_off_move_suppression = {1.0, 1.0, 0.2};
  // λ of the stance leg's hip, knee and ankle in the swing phase (not in the paper); none: the
  // joint type's move_suppression, as for the swing leg. The paper's stance foot stays flat
  // in single stance and its stance ankle does almost no work (Table 2: +0.6/−4.8 J in a
  // swing); with one λ per joint type the stance ankle's plantarflexion moves cost the same
  // as the knee's and can extend the stance knee through the foot (tipping it onto its ball).
  std::array<std::optional<double>, 3> stance_move_suppression{};
  // λ of the FRONT leg's hip, knee and ankle in double support; none: push_off_move_suppression
  // (both legs alike). The push-off's cheap ankle λ is meant for the back ankle's push: the
  // front ankle at 0.2 is a free lever that the linearization (front ball in the air after
  // heel strike) sees as pushing the shank forward, while it slaps the foot down onto its
  // ball (README "Walking").
  std::array<std::optional<double>, 3> push_off_front_move_suppression{};
  // Not in the paper (session 16): a weight ρ on the torques themselves over the horizon,
  // ρ² Σ_i u(k+i)² per joint (QdmcObjectives::input_weight, per N m and sample), 0 = none,
  // the paper's Eq. 19. Eq. 11b penalizes only moves, so a torque that no objective needs any
  // more is held at no cost (the stance ankle's plantarflexion after the stance knee reaches
  // its stop, README "Walking"); with ρ > 0 such a torque decays. Per joint type in the
  // swing phase and in double support, and the stance leg's own in the swing (none: the
  // joint type's).
  std::array<double, 3> torque_weight = {0.0, 0.0, 0.0};
  std::array<double, 3> push_off_torque_weight = {0.0, 0.0, 0.0};
  std::array<std::optional<double>, 3> stance_torque_weight{};
  int min_horizon = 3;
  // |u| ≤ limit (Eq. 15) and |Δu| ≤ limit per sample (Eq. 18); ≥ kNoLimit_Nm means none
  static constexpr double kNoLimit_Nm = 1e4;
  double torque_limit_Nm = 250.0;  // physiological bound (the paper's unconstrained peaks ≤ 140 N m)
  double move_limit_Nm = kNoLimit_Nm;
  // Normal force of the stance foot's contact points kept ≥ this over the horizon (Eq. 16
  // output limits): the linearized contact cannot pull (DESIGN.md "Where walking ...").
  bool stance_force_limits = true;
  double min_normal_force_N = 0.0;
  bool back_heel_force_limit = false;  // in double support also limit the back heel's force
  bool push_off_force_limits = true;   // the force limits also in double support
  bool back_ball_force_limit = true;   // in double support limit the back ball's force (it lifts off at toe-off)
  bool push_off_on_ball = true;  // double support: linearize with the back heel off the ground
  // double support: linearize with the front ball pinned where it is while it is still in the
  // air (BipedPlant::set_linearize_pinned; not in the paper, off: session 22)
  bool push_off_front_ball_pinned = false;
  bool relax_swing_leg_at_toe_off = true;  // the swing leg's torques restart from zero at toe-off
  // Not in the paper: the stance ankle's torque restarts from zero at toe-off too, instead of
  // holding the front ankle's push-off torque into the swing (where no objective asks for
  // it, so no move removes it and its CoP ahead of the ankle brakes the body all swing). App.
  // B plans the swing as an inverted pendulum about the stance ankle with no ankle moment.
  bool relax_stance_ankle_at_toe_off = false;
  // Re-plan the swing's end at every sample (not in the paper, which reconstructs at the
  // start of each phase): App. B run again from the current CoM state gives the time still
  // needed to reach the heel-contact angle, so the end point follows the body's actual
  // progress instead of a clock set at toe-off. The femur reference (from S) is unchanged.
  bool replan_swing_every_sample = false;
  // A diagnostic, not in the paper (session 16): s added to App. B's step time wherever it sets
  // the swing's horizon (the plan at the toe-off and every re-plan); the femur's reference is
  // unchanged. App. B's passive pendulum runs ahead of the braked body, so its horizon ends
  // before the foot lands; this asks whether end points at the landing would walk better.
  double swing_time_offset_s = 0.0;
  // What a swing does when App. B has no answer at its start (the paper does not say): the
  // heel-contact posture for S exists, but the pendulum from the actual CoM state does not
  // reach it within App. B's range of T (too slow: it stops and falls back before the top, or
  // it is already past it). false: the run ends there as "fell" ("no heel contact
  // reachable"), a prediction of the pendulum, not a fall of the body. true (not in the
  // paper): the swing begins anyway, with that posture's femur reference and the previous
  // swing's planned T (the per-sample re-plan takes over once App. B answers), and the body's
  // own dynamics and the fall criteria decide — the paper reports such walks by what the body
  // did (Sect. 3.3.1: the upright model on r = 0.2 falls backwards). The first swing of a run
  // has no previous plan and ends the run either way.
  bool swing_without_reachable_contact = false;
  // P_min in double support: its end is the planned double-support time (a clock, not an
  // event), so its end point can be placed exactly there; min_horizon holds an end point
  // P_min samples ahead, which in the last samples of double support asks for the push-off
  // speed up to two samples after toe-off. 0: use min_horizon.
  int push_off_min_horizon = 0;
  // Step responses from the linearization at x(k) (the paper) or from nonlinear runs with each
  // input stepped by step_response_delta_Nm (control/successive_qdmc.hpp, StepResponseMethod).
  control::StepResponseMethod step_response = control::StepResponseMethod::kLinearized;  // swing phase
  control::StepResponseMethod push_off_step_response = control::StepResponseMethod::kLinearized;  // double support
  double step_response_delta_Nm = 10.0;
  // Where the step responses are linearized (control::LinearizationPoint): at every sample (the
  // paper's successive linearization, Sect. 2.3) or once at the phase's first sample and kept
  // (Fig. 3's steps 2–7 repeated without step 1). Swing phase / double support.
  control::LinearizationPoint linearization = control::LinearizationPoint::kEverySample;
  control::LinearizationPoint push_off_linearization = control::LinearizationPoint::kEverySample;
  // QPs per sample (SuccessiveQdmc::set_iterations): 1 is the paper's scheme; more refine the
  // plan against the nonlinear model (Gauss–Newton, each one more nonlinear run).
  int iterations = 1;
  // Free-response reuse (SuccessiveQdmc::set_free_response_refresh; not in the paper, issue
  // 7's approximation): 1 integrates the nonlinear free response at every sample; N > 1 lets
  // up to N − 1 samples in a row shift the last prediction instead, while the phase's outputs
  // and contact flags stay the same.
  int free_response_refresh = 1;
  // Output Jacobians along the free response (SuccessiveQdmc::
  // set_output_jacobian_along_free_response; not in the paper): S_i = C(x*_i) W_i.
  bool output_jacobian_along_free_response = false;
  // The free response from the last sample's plan (SuccessiveQdmc::
  // set_free_response_along_last_plan; not in the paper, session 15): the nonlinear run along
  // the inputs the previous sample planned, less the linear model's response to them; in the
  // swing phase, and in double support.
  bool free_response_along_last_plan = false;
  bool push_off_free_response_along_last_plan = false;
  // A QP made infeasible by the output limits is solved again without them (its sample record
  // keeps qp_status infeasible with sample_status ok) instead of holding the inputs.
  bool drop_limits_when_infeasible = false;
  // a QP whose Hessian's condition estimate exceeds this (or whose Cholesky fails) is solved
  // again from a QR square-root factor (control::QdmcSettings::square_root_condition); none: never
  std::optional<double> qp_square_root_condition;
  // Swing-foot clearance (not in Table C2: the paper found knee flexion sufficient, our
  // controller drags the toe without it): heel and ball ≥ clearance_m above the ground from
  // clearance_start_fraction to clearance_active_fraction of the planned swing (not at its
  // very start: a foot that has just left the ground cannot be 1 cm up one sample later).
  // 0 m disables it.
  double clearance_m = 0.01;
  double clearance_start_fraction = 0.15;
  double clearance_active_fraction = 0.6;
  // Not in the paper: after the clearance window, up to the horizon's last sample but one,
  // heel and ball at least this high (m; about 0: the ground). The linearized plan knows no
  // ground (the swing foot is linearized in the air), and without it plans the foot through
  // the ground once the window ends (README "Walking"); the plant then lands it there. The
  // end point is left free: heel contact. nullopt: off.
  std::optional<double> clearance_ground_m;
  // Not in the paper: the clearance window lasts at least until the swing shank passes the
  // vertical (estimated at its present rate; never the horizon's last sample): the swing
  // foot's lowest point on its arc, which a fixed fraction of a short planned swing misses.
  bool clearance_until_shank_vertical = false;
  // When the swing ends. false (DESIGN.md): at the swing foot's first touch-down in front of
  // the stance foot. true (the paper's Sect. 2.1: "the beginning of the double-support phase
  // is defined as the moment at which the heel or toe of the previous swing leg reaches zero
  // velocity"): at the first swing-foot point that comes to rest (sticks) in front of the
  // stance foot; a touch-down that slides and lifts off again (a scuff at the bottom of the
  // foot's arc) leaves the swing going, and while the swing foot touches, it is linearized
  // in the air (as it is planned).
  bool swing_ends_at_rest = true;
  // When double support ends. false: at the back toe's lift-off or when its planned duration
  // (gait.double_support_time) is over, whichever comes first — the clock usually, with the
  // back ball still on the ground. true (the paper's Sect. 2.1: "the end of the
  // double-support phase is defined as the moment at which the toe of the back leg leaves the
  // ground"): at the lift-off only; past its planned duration the push-off's end point is held
  // the minimum horizon ahead, and at twice the planned duration the clock ends it anyway.
  bool double_support_ends_at_toe_off = false;
  // Not in the paper's text, which does not say where the controller's samples lie (session
  // 16): true: the sample in which the swing ends at its heel contact is cut at that instant
  // and the double support's first sample starts there, so that the push-off's control and its
  // planned duration count from the heel contact itself. false: the controller keeps its fixed
  // grid of sample times, and the swing's torques and objectives act until the grid's next
  // sample, up to one sample time after the heel contact (the double support's start, and so
  // the toe-off, then jump by a whole sample as the heel contact crosses a grid time).
  bool samples_start_at_heel_contact = false;
  // Not in the paper: in the swing phase the prediction (free response y*) lets the swing
  // foot pass through the ground, as the linearization (swing foot in the air) does. With
  // the torques held the free response lands the foot within the horizon from early in the
  // swing on, and y* + AΔu then adds in-air corrections to a landed foot (README "Walking").
  bool swing_foot_predicted_in_air = false;
  // Not in the paper (session 15): in the swing phase the prediction (free response y* and the
  // refinements' planned runs) stops at the swing foot's first touch-down, and its outputs are
  // held there for the rest of the horizon. The swing ends at the heel contact, and the end
  // points are meant for that instant; with the foot landing inside the horizon the
  // prediction otherwise hands them the posture after the floor has turned the foot flat,
  // which the linear model (foot in the air) does not have (README "How steady, over the
  // starts").
  bool swing_prediction_ends_at_touch_down = false;
  int move_blocks = 0;  // 0: no blocking; else moves grouped into this many blocks per input
  plant::IntegratorSettings prediction;  // the free response's integrator
};

// The paper's basic gait (Sect. 3.1): S 0.75 m, V_TO 1.25 m/s, double support 0.17 s, and
// the objectives of Table C2.
GaitSpec basic_gait();

// λ of every joint (model::Joint order) in this phase: move_suppression in the swing phase,
// the stance leg's (stance_or_front) replaced by stance_move_suppression where given; in
// double support push_off_move_suppression, the front leg's (stance_or_front) replaced by
// push_off_front_move_suppression where given.
std::array<double, model::kNumJoints> move_suppression_of(const ControllerSpec& c, bool double_support,
                                                          int stance_or_front);
// ρ of every joint in this phase, the same way: torque_weight in the swing phase (the stance
// leg's replaced by stance_torque_weight where given), push_off_torque_weight in double support.
std::array<double, model::kNumJoints> torque_weight_of(const ControllerSpec& c, bool double_support,
                                                       int stance_or_front);

// The reference of a `reconstructed` objective (App. B), in the output's units: V_TO for
// com_velocity_x; for the swing femur, App. B's thigh angle at heel contact, as the segment
// angle (swing_thigh_angle, Table C2's "Swing Femur") or as the swing hip's flexion
// (swing_hip_flexion, not in the paper: θ_hip = φ_thigh − φ_trunk with the trunk at its
// commanded forward lean, φ_trunk = −trunk_lean_rad, so that the two agree at heel contact
// when the trunk is where it is commanded; the hip's angle is blind to a rotation of the
// whole body, which the thigh's absolute angle is not).
double reconstructed_reference(const Objective& o, double push_off_speed_m_per_s, double swing_thigh_rad,
                               double trunk_lean_rad);

// Table C2's objectives of each phase.
PhaseSpec table_c2_swing();
PhaseSpec table_c2_push_off();

}  // namespace biped::gait
