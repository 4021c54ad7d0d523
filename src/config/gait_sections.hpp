#pragma once
// YAML bindings of the walking sections: gait (Sect. 2.2, Table C2), the QDMC controller's
// settings (Sect. 2.3) and the walking start (Sect. 3.1). See config/binding.hpp.
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "gait/gait_spec.hpp"
#include "gait/initial_posture.hpp"

namespace biped::config {

template <class V>
void visit(V& v, gait::LegDescriptors& d) {
  v.optional_number("step_length", d.step_length_m, Unit::kM, Range::positive(3),
                    "S: heel-to-heel step length of this leg's step (m)");
  v.optional_number("step_time", d.step_time_s, Unit::kS, Range::positive(3),
                    "T: swing time of this leg's step (s)");
  v.optional_number("push_off_speed", d.push_off_speed_m_per_s, Unit::kMPerS, Range::positive(5),
                    "V_TO: CoM horizontal speed at this leg's toe-off (m/s)");
}

// ---- Table C2 per phase: objectives and output limits --------------------------------------
inline bool valid_output_name(const std::string& name) {
  gait::OutputSpec o;
  return gait::parse_output_name(name, o);
}
// The YAML unit of an output's references and limits (the struct holds SI: rad, m/s, N, m).
inline Unit output_unit(const gait::OutputSpec& o) {
  switch (o.quantity) {
    case gait::Quantity::kJointFlexion:
    case gait::Quantity::kSegmentAngle: return Unit::kDeg;
    case gait::Quantity::kSegmentRate:
    case gait::Quantity::kJointRate: return Unit::kDegPerS;
    case gait::Quantity::kComVelocityX:
    case gait::Quantity::kComRadialVelocity:
    case gait::Quantity::kPointVelocityX: return Unit::kMPerS;
    case gait::Quantity::kNormalForce: return Unit::kN;
    case gait::Quantity::kPointHeight:
    case gait::Quantity::kCenterOfPressure: return Unit::kM;
    case gait::Quantity::kAngularMomentum: return Unit::kKgM2PerS;
  }
  return Unit::kNone;
}
inline bool is_angle(const gait::OutputSpec& o) {
  return o.quantity == gait::Quantity::kJointFlexion || o.quantity == gait::Quantity::kSegmentAngle;
}

template <class V>
void visit(V& v, gait::Objective& o) {
  v.text("output", o.output.name, valid_output_name, "an output name: " + gait::output_name_help(),
         "controlled variable (gait/outputs.hpp)");
  v.on_load([&] {
    const std::string name = o.output.name;  // parse_output_name resets its output, name included
    gait::parse_output_name(name, o.output);
  });
  // the words a reference may be: App. B's value for the swing femur (as the thigh's angle or
  // as the swing hip's flexion) and the CoM speed, the gait's trunk angle for an angle
  std::vector<std::string> words;
  if (o.output.name == "swing_thigh_angle" || o.output.name == "swing_hip_flexion" || o.output.name == "com_velocity_x")
    words.emplace_back("reconstructed");
  if (is_angle(o.output)) words.emplace_back("trunk");
  int word = -1;
  for (std::size_t i = 0; i < words.size(); ++i)
    if ((words[i] == "reconstructed" && o.reconstructed) || (words[i] == "trunk" && o.trunk_reference))
      word = static_cast<int>(i);
  v.number_or_word("reference", o.reference, word, words, output_unit(o.output), Range::any(),
                   "y_ref in the output's unit (deg for angles, deg/s for rates, m/s, N, m, kg m²/s), or reconstructed (App. B: "
                   "swing_thigh_angle, swing_hip_flexion, com_velocity_x) or trunk (gait.trunk_angle)");
  v.on_load([&] {
    o.reconstructed = word >= 0 && words[static_cast<std::size_t>(word)] == "reconstructed";
    o.trunk_reference = word >= 0 && words[static_cast<std::size_t>(word)] == "trunk";
  });
  v.field("weight", o.weight, Unit::kNone, Range::non_negative(1e9), "γ, per SI unit of the output (rad, rad/s, m/s, N, m, kg m²/s)");
  v.choice("type", o.end_point,
           Choices<bool>{{"end_point", true, "at the phase's end"}, {"continuous", false, "at every sample"}},
           "objective type");
}

template <class V>
void visit(V& v, gait::OutputLimit& l) {
  v.text("output", l.output.name, valid_output_name, "an output name: " + gait::output_name_help(),
         "limited variable (gait/outputs.hpp)");
  v.on_load([&] {
    const std::string name = l.output.name;
    gait::parse_output_name(name, l.output);
  });
  std::optional<double> lo, hi;
  if (std::isfinite(l.min)) lo = l.min;
  if (std::isfinite(l.max)) hi = l.max;
  v.optional_number("min", lo, output_unit(l.output), Range::any(), "lower limit (Eq. 16), ~ for none");
  v.optional_number("max", hi, output_unit(l.output), Range::any(), "upper limit (Eq. 16), ~ for none");
  v.on_load([&] {
    l.min = lo ? *lo : -std::numeric_limits<double>::infinity();
    l.max = hi ? *hi : std::numeric_limits<double>::infinity();
  });
  v.field("from", l.start_fraction, Unit::kNone, Range::between(0, 1), "holds from this fraction of the phase ...");
  v.field("to", l.active_fraction, Unit::kNone, Range::between(0, 1), "... to this fraction");
}

template <class V>
void visit(V& v, gait::PhaseSpec& p) {
  v.list_of("objectives", p.objectives, "the phase's objectives (Table C2); a list replaces the whole list");
  v.list_of("limits", p.limits, "output limits over the horizon (Eq. 16)");
}

template <class V>
void visit_gait(V& v, gait::GaitSpec& g, gait::LegDescriptors& both) {
  // the descriptors for both legs, then per-leg overrides (asymmetric gaits, Fig. 14)
  visit(v, both);
  v.on_load([&] {
    if (both.step_length_m || both.step_time_s || both.push_off_speed_m_per_s) g.leg[0] = g.leg[1] = both;
  });
  v.section("right", g.leg[0], "descriptors of the right leg's steps (override the common ones)");
  v.section("left", g.leg[1], "descriptors of the left leg's steps (override the common ones)");
  v.field("double_support_time", g.double_support_time_s, Unit::kS, Range::positive(2),
          "planned double-support (push-off) duration (paper: 0.17 s)");
  v.field("trunk_angle", g.trunk_angle_rad, Unit::kDeg, Range::between(-60, 60),
          "trunk reference, forward lean positive (deg)");
  v.field("cycles", g.cycles, Range::between(1, 1000), "gait cycles (strides) to walk");
  v.field("swing_knee_flexion_at_contact", g.swing_knee_flexion_at_contact_rad, Unit::kDeg,
          Range::between(0, 90), "swing knee at heel contact in the App. B reconstruction (Table C2: 4)");
  v.field("swing_ankle_at_contact", g.swing_ankle_at_contact_rad, Unit::kDeg, Range::between(-40, 40),
          "swing ankle (dorsiflexion +) at heel contact in the App. B reconstruction");
  v.field("back_knee_flexion_at_toe_off", g.back_knee_flexion_at_toe_off_rad, Unit::kDeg, Range::between(0, 90),
          "not in Table C2: end-point objective on the back knee at the end of double support; 0: off");
  v.field("back_knee_weight", g.back_knee_weight, Unit::kNone, Range::non_negative(1e6),
          "γ of that objective (per rad)");
  v.field("stance_foot_flat_weight", g.stance_foot_flat_weight, Unit::kNone, Range::non_negative(1e6),
          "not in Table C2: γ of a continuous objective keeping the stance foot flat in swing; 0: off");
  v.field("swing_ankle_weight", g.swing_ankle_weight, Unit::kNone, Range::non_negative(1e6),
          "not in Table C2: γ of an end-point objective on the swing ankle at heel contact (reference "
          "swing_ankle_at_contact); 0: off");
  v.field("front_foot_flat_weight", g.front_foot_flat_weight, Unit::kNone, Range::non_negative(1e6),
          "not in Table C2: γ of a continuous objective in double support lowering the front foot from its "
          "heel-contact angle to flat by front_foot_flat_time (a straight reference); 0: off");
  v.field("front_foot_flat_time", g.front_foot_flat_time_s, Unit::kS, Range::positive(2),
          "time after heel contact at which that reference reaches flat (human foot flat ~0.1 s)");
  v.field("front_foot_flat_after_ball_contact", g.front_foot_flat_after_ball_contact,
          "true: that objective starts when the front ball first touches the ground after heel contact, "
          "with the reference flat and no ramp (keeps the foot down rather than lowering it)");
  v.section("swing", g.swing, "the swing phase's objectives and limits (Table C2, left)");
  v.section("push_off", g.push_off, "the double-support (push-off) phase's objectives and limits (Table C2, right)");
}

template <class V>
void visit(V& v, gait::ControllerSpec& c) {
  v.field("sample_time", c.sample_time_s, Unit::kS, Range::positive(0.2), "QDMC sample time Δt (s)");
  v.section_fn("move_suppression", "λ of Eq. 11b per joint type (cost per N m of torque move)", [&](auto& v) {
    v.field("hip", c.move_suppression[0], Unit::kNone, Range::positive(1e6), "λ of the hips");
    v.field("knee", c.move_suppression[1], Unit::kNone, Range::positive(1e6), "λ of the knees");
    v.field("ankle", c.move_suppression[2], Unit::kNone, Range::positive(1e6), "λ of the ankles (swing phase)");
    v.field("push_off_hip", c.push_off_move_suppression[0], Unit::kNone, Range::positive(1e6),
            "λ of the hips in double support (push-off)");
    v.field("push_off_knee", c.push_off_move_suppression[1], Unit::kNone, Range::positive(1e6),
            "λ of the knees in double support");
    v.field("push_off_ankle", c.push_off_move_suppression[2], Unit::kNone, Range::positive(1e6),
            "λ of the ankles in double support");
    v.optional_number("stance_hip", c.stance_move_suppression[0], Unit::kNone, Range::positive(1e6),
                      "not in the paper: λ of the stance leg's hip in the swing phase; ~: hip (both legs alike)");
    v.optional_number("stance_knee", c.stance_move_suppression[1], Unit::kNone, Range::positive(1e6),
                      "not in the paper: λ of the stance knee in the swing phase; ~: knee");
    v.optional_number("stance_ankle", c.stance_move_suppression[2], Unit::kNone, Range::positive(1e6),
                      "not in the paper: λ of the stance ankle in the swing phase; ~: ankle");
    v.optional_number("push_off_front_hip", c.push_off_front_move_suppression[0], Unit::kNone, Range::positive(1e6),
                      "λ of the front leg's hip in double support; ~: push_off_hip (both legs alike)");
    v.optional_number("push_off_front_knee", c.push_off_front_move_suppression[1], Unit::kNone,
                      Range::positive(1e6), "λ of the front leg's knee in double support; ~: push_off_knee");
    v.optional_number("push_off_front_ankle", c.push_off_front_move_suppression[2], Unit::kNone,
                      Range::positive(1e6),
                      "λ of the front leg's ankle in double support; ~: push_off_ankle (the push-off's "
                      "cheap ankle is then the front ankle's too)");
  });
  v.section_fn("torque_weight",
               "not in the paper: ρ on the torques themselves, ρ² Σ u² over the horizon (per N m and sample; 0: none)",
               [&](auto& v) {
    v.field("hip", c.torque_weight[0], Unit::kNone, Range::non_negative(1e3), "ρ of the hips (swing phase)");
    v.field("knee", c.torque_weight[1], Unit::kNone, Range::non_negative(1e3), "ρ of the knees (swing phase)");
    v.field("ankle", c.torque_weight[2], Unit::kNone, Range::non_negative(1e3), "ρ of the ankles (swing phase)");
    v.field("push_off_hip", c.push_off_torque_weight[0], Unit::kNone, Range::non_negative(1e3),
            "ρ of the hips in double support");
    v.field("push_off_knee", c.push_off_torque_weight[1], Unit::kNone, Range::non_negative(1e3),
            "ρ of the knees in double support");
    v.field("push_off_ankle", c.push_off_torque_weight[2], Unit::kNone, Range::non_negative(1e3),
            "ρ of the ankles in double support");
    v.optional_number("stance_hip", c.stance_torque_weight[0], Unit::kNone, Range::non_negative(1e3),
                      "ρ of the stance leg's hip in the swing phase; ~: hip");
    v.optional_number("stance_knee", c.stance_torque_weight[1], Unit::kNone, Range::non_negative(1e3),
                      "ρ of the stance knee in the swing phase; ~: knee");
    v.optional_number("stance_ankle", c.stance_torque_weight[2], Unit::kNone, Range::non_negative(1e3),
                      "ρ of the stance ankle in the swing phase; ~: ankle");
  });
  v.field("min_horizon", c.min_horizon, Range::between(1, 100), "minimum horizon (samples)");
  v.field("push_off_min_horizon", c.push_off_min_horizon, Range::between(0, 100),
          "minimum horizon in double support (samples; 0: min_horizon)");
  v.field("torque_limit", c.torque_limit_Nm, Unit::kNm, Range::positive(1e5),
          "|u| ≤ limit on every active torque (Eq. 15), N m");
  v.field("move_limit", c.move_limit_Nm, Unit::kNm, Range::positive(1e5), "|Δu| ≤ limit per sample (Eq. 18), N m");
  v.field("move_blocks", c.move_blocks, Range::between(0, 40),
          "0: one move per sample (the paper); n: moves in n blocks of lengths 1,1,2,2,4,4,...");
  v.field("stance_force_limits", c.stance_force_limits,
          "keep the stance feet's normal forces ≥ min_normal_force over the horizon (Eq. 16)");
  v.field("min_normal_force", c.min_normal_force_N, Unit::kN, Range::non_negative(1e4), "N");
  v.field("back_heel_force_limit", c.back_heel_force_limit, "in double support also limit the back heel");
  v.field("push_off_force_limits", c.push_off_force_limits, "the stance force limits also in double support");
  v.field("back_ball_force_limit", c.back_ball_force_limit, "in double support limit the back ball");
  v.field("push_off_on_ball", c.push_off_on_ball,
          "double support: linearize with the back heel off the ground (foot pivoting on its ball)");
  v.field("push_off_front_ball_pinned", c.push_off_front_ball_pinned,
          "double support: linearize with the front ball pinned where it is while it is still in the "
          "air (the foot as if flat)");
  v.field("relax_stance_ankle_at_toe_off", c.relax_stance_ankle_at_toe_off,
          "not in the paper: the stance ankle's torque restarts from zero at toe-off (App. B's pendulum "
          "has no ankle moment); false: it holds the push-off's");
  v.field("relax_swing_leg_at_toe_off", c.relax_swing_leg_at_toe_off,
          "the swing leg's torques restart from zero at toe-off");
  v.choice("step_response", c.step_response,
           Choices<control::StepResponseMethod>{
               {"linearized", control::StepResponseMethod::kLinearized,
                "S_i from the linearization at x(k), contacts and stops frozen (the paper)"},
               {"nonlinear", control::StepResponseMethod::kNonlinear,
                "S_i from nonlinear runs with each input stepped by step_response_delta"}},
           "how the step responses of the dynamic matrix are obtained in the swing phase");
  v.choice("push_off_step_response", c.push_off_step_response,
           Choices<control::StepResponseMethod>{
               {"linearized", control::StepResponseMethod::kLinearized, "as step_response"},
               {"nonlinear", control::StepResponseMethod::kNonlinear, "as step_response"}},
           "... and in double support");
  v.choice("linearization", c.linearization,
           Choices<control::LinearizationPoint>{
               {"every_sample", control::LinearizationPoint::kEverySample,
                "at x(k), every sample (Sect. 2.3's successive linearization)"},
               {"phase_start", control::LinearizationPoint::kPhaseStart,
                "once, at the phase's first sample; its step responses kept for the phase (Fig. 3's "
                "steps 2-7 repeated without step 1)"}},
           "where the swing phase's linearized step responses are taken (with step_response: linearized)");
  v.choice("push_off_linearization", c.push_off_linearization,
           Choices<control::LinearizationPoint>{
               {"every_sample", control::LinearizationPoint::kEverySample, "as linearization"},
               {"phase_start", control::LinearizationPoint::kPhaseStart, "as linearization"}},
           "... and double support's");
  v.field("step_response_delta", c.step_response_delta_Nm, Unit::kNm, Range::positive(1e3),
          "input step of the nonlinear step responses (N m)");
  v.field("iterations", c.iterations, Range::between(1, 20),
          "QPs per sample: 1 the paper's; n > 1 refines the plan against the nonlinear model (Gauss-Newton)");
  v.field("free_response_refresh", c.free_response_refresh, Range::between(1, 100),
          "not in the paper: 1 integrates the free response y* at every sample; n > 1 lets up to n - 1 "
          "samples in a row shift the last prediction (DMC's update) while the outputs stay the same");
  v.field("output_jacobian_along_free_response", c.output_jacobian_along_free_response,
          "not in the paper: step responses S_i = C(x*_i) W_i with the output Jacobian at the free "
          "response's state after i samples (false: C at x(k), the paper's)");
  v.field("free_response_along_last_plan", c.free_response_along_last_plan,
          "not in the paper: the free response is the nonlinear run along the inputs the previous "
          "sample planned, less the linear model's response to them, in the swing phase (false: inputs "
          "held, the paper's)");
  v.field("push_off_free_response_along_last_plan", c.push_off_free_response_along_last_plan,
          "the same in double support");
  v.field("drop_limits_when_infeasible", c.drop_limits_when_infeasible,
          "a QP the output limits make infeasible is solved again without them (else the inputs are held)");
  v.optional_number("qp_square_root_condition", c.qp_square_root_condition, Unit::kNone, Range::positive(),
                    "not in the paper: a QP whose Hessian's condition (estimated, /runs/0/samples/qp_condition) "
                    "exceeds this, or whose Cholesky fails, is solved again from the QR factor of its stacked "
                    "least-squares matrix [ΓA; Λ] (accurate to √cond·ε, not cond·ε); ~: never");
  v.field("swing_foot_predicted_in_air", c.swing_foot_predicted_in_air,
          "not in the paper: in the swing phase the free response lets the swing foot pass through the ground, "
          "as the linearization (swing foot in the air) does");
  v.field("swing_prediction_ends_at_touch_down", c.swing_prediction_ends_at_touch_down,
          "not in the paper: in the swing phase the prediction stops at the swing foot's first touch-down "
          "and holds its outputs there for the rest of the horizon (the end points are for the heel contact)");
  v.field("swing_ends_at_rest", c.swing_ends_at_rest,
          "the swing ends when a swing-foot point comes to rest in front of the stance foot (the paper's "
          "Sect. 2.1: zero velocity); false: at its first touch-down there");
  v.field("double_support_ends_at_toe_off", c.double_support_ends_at_toe_off,
          "double support ends when the back toe leaves the ground (the paper's Sect. 2.1), at the latest "
          "at twice its planned duration; false: also when its planned duration is over");
  v.field("samples_start_at_heel_contact", c.samples_start_at_heel_contact,
          "the sample in which the swing ends is cut at the heel contact and the double support's samples "
          "start there (its planned duration counts from the heel contact); false: a fixed grid of sample times");
  v.field("swing_time_offset", c.swing_time_offset_s, Unit::kS, Range::between(-0.5, 0.5),
          "a diagnostic, not in the paper: s added to App. B's step time wherever it sets the swing's horizon "
          "(at the toe-off and at every re-plan); the femur's reference is unchanged");
  v.field("replan_swing", c.replan_swing_every_sample,
          "re-run App. B at every swing sample from the current CoM state (the swing's end follows the body)");
  v.field("swing_without_reachable_contact", c.swing_without_reachable_contact,
          "not in the paper: when App. B's pendulum cannot reach the heel contact for S at a swing start, swing "
          "anyway with the previous swing's planned T (the body's dynamics decide whether it falls); false: the run "
          "ends there as fell");
  v.section_fn("clearance", "swing-foot clearance limit (not in Table C2; gait_spec.hpp)", [&](auto& v) {
    v.field("height", c.clearance_m, Unit::kM, Range::non_negative(0.2), "heel and ball at least this high (m)");
    v.field("start_fraction", c.clearance_start_fraction, Unit::kNone, Range::between(0, 1),
            "from this fraction of the planned swing ...");
    v.field("active_fraction", c.clearance_active_fraction, Unit::kNone, Range::between(0, 1),
            "... to this fraction of the planned swing");
    v.field("until_shank_vertical", c.clearance_until_shank_vertical,
            "not in the paper: the window lasts at least until the swing shank passes the vertical (the foot's "
            "lowest point), estimated at its present rate");
    v.optional_number("ground", c.clearance_ground_m, Unit::kM, Range::between(-0.05, 0.05),
                      "not in the paper: after that window, to the horizon's last sample but one, heel and ball at "
                      "least this high (m, ~0: the ground; the plan may not put the foot through it); ~: off");
  });
  v.section("prediction", c.prediction, "integrator of the free response y*");
}

template <class V>
void visit(V& v, gait::WalkingStart& w) {
  v.choice("stance_leg", w.stance_side,
           Choices<int>{{"right", model::kRight, "right foot on the ground"}, {"left", model::kLeft, "left foot"}},
           "the stance leg at t = 0");
  v.field("speed", w.speed_m_per_s, Unit::kMPerS, Range::between(0, 5), "hip horizontal velocity (m/s)");
  v.field("stance_leg_angle", w.stance_leg_angle_rad, Unit::kDeg, Range::between(-45, 45),
          "straight stance leg from the vertical, ankle ahead of the hip + (deg)");
  v.field("swing_thigh_angle", w.swing_thigh_angle_rad, Unit::kDeg, Range::between(-90, 90), "deg");
  v.field("swing_knee_flexion", w.swing_knee_flexion_rad, Unit::kDeg, Range::between(0, 140), "deg");
  v.field("swing_foot_angle", w.swing_foot_angle_rad, Unit::kDeg, Range::between(-90, 90), "deg, toe up +");
  v.field("swing_thigh_rate", w.swing_thigh_rate_rad_per_s, Unit::kRadPerS, Range::between(-20, 20), "rad/s");
  v.field("swing_knee_flexion_rate", w.swing_knee_flexion_rate_rad_per_s, Unit::kRadPerS, Range::between(-20, 20),
          "rad/s");
  v.field("trunk_angle", w.trunk_angle_rad, Unit::kDeg, Range::between(-60, 60), "forward lean + (deg)");
  v.field("penetration", w.penetration_m, Unit::kM, Range::between(0, 0.01), "stance sole in the ground (m)");
}

}  // namespace biped::config
