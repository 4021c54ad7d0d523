#pragma once
// Bindings of the model and plant structs (see config/binding.hpp for the visitor API).
// YAML units: kg, m, s, N, degrees; the structs hold SI and radians (model/types.hpp).
#include <array>

#include "config/schema.hpp"
#include "model/model.hpp"
#include "plant/settings.hpp"

namespace biped::config {

// ---- body ----

template <class V>
void visit(V& v, model::SegmentParams& s) {
  v.field("mass", s.mass_kg, Unit::kKg, Range::positive(500), "segment mass");
  v.field("length", s.length_m, Unit::kM, Range::positive(3),
          "proximal to distal joint (trunk: hip to shoulder; foot: ankle to ball)");
  v.field("com", s.com_local_m, Unit::kM, Range::between(-3, 3),
          "centre of mass [x, y] in the segment frame (origin at the proximal joint; x forward, "
          "y up at φ = 0)");
  v.field("inertia", s.inertia_kgm2, Unit::kKgM2, Range::positive(100),
          "moment of inertia about the centre of mass");
}

template <class V>
void visit(V& v, model::FootGeometry& f) {
  v.field("heel", f.heel_local_m, Unit::kM, Range::between(-1, 1),
          "heel contact point [x, y] relative to the ankle, foot frame");
  v.field("ball", f.ball_local_m, Unit::kM, Range::between(-1, 1),
          "ball (metatarsal head) contact point [x, y] relative to the ankle");
  v.field("toe", f.toe_local_m, Unit::kM, Range::between(-1, 1),
          "toe tip [x, y] relative to the ankle (drawing only)");
}

// body: mass and height scale Winter's proportions (model::winter_body); THEN the optional
// per-segment and foot overrides apply, whatever their order in the file.
template <class V>
void visit_body(V& v, double& mass_kg, model::BodyParams& b) {
  v.field("mass", mass_kg, Unit::kKg, Range::positive(500),
          "body mass M that the segments are scaled from (Winter/Dempster proportions; "
          "paper: 80 kg)");
  v.field("height", b.height_m, Unit::kM, Range::positive(3),
          "body height H that the segments are scaled from (paper: 1.90 m)");
  v.on_load([&] { b = model::winter_body(mass_kg, b.height_m); });
  v.section_fn("segments", "segment overrides, applied after scaling (default: scaled values)",
               [&](auto& v) {
                 v.section("trunk", b.segment[model::kTrunk], "head-arms-trunk (HAT)");
                 v.shared_section("thigh", "both thighs", b.segment[model::kThighR],
                                  b.segment[model::kThighL]);
                 v.shared_section("shank", "both shanks", b.segment[model::kShankR],
                                  b.segment[model::kShankL]);
                 v.shared_section("foot", "both feet", b.segment[model::kFootR],
                                  b.segment[model::kFootL]);
               });
  v.section("foot", b.foot, "foot contact geometry, both feet (default: scaled from H)");
  v.field("head_top_above_hip", b.head_top_above_hip_m, Unit::kM, Range::positive(3),
          "top of the head above the hip, for drawing and the standing height (Winter: 0.470 H)");
}

// ---- joints ----

template <class V>
void visit(V& v, model::SpringDamper& s) {
  v.field("stiffness", s.stiffness_Nm_per_rad, Unit::kNmPerRad, Range::non_negative(),
          "linear spring K about the neutral angle (Table C1: hip 5, knee 35, ankle 58)");
  v.field("damping", s.damping_Nms_per_rad, Unit::kNmsPerRad, Range::non_negative(),
          "linear damper D (Table C1: hip 4, knee 3, ankle 1.32)");
}

template <class V>
void visit(V& v, model::JointParams& j) {
  v.field("actuated", j.actuated, "true: the controller may apply a torque; false: passive joint");
  visit(v, j.passive);
  v.field("neutral", j.neutral_rad, Unit::kDeg, Range::between(-180, 180),
          "spring rest angle θ₀ (joint angle: hip + flexion, knee − flexion, ankle + dorsiflexion)");
  v.interval("range", j.min_rad, j.max_rad, Unit::kDeg, Range::between(-180, 180),
             "range of motion [min, max]; soft stops outside (hip −30…120, knee −140…0, "
             "ankle −35…30)");
  v.field("stop_stiffness", j.stop_stiffness_Nm_per_rad, Unit::kNmPerRad, Range::non_negative(),
          "stiffness of the range-of-motion stops (gait2dc: 5000)");
  v.field("stop_smoothing", j.stop_smoothing_rad, Unit::kDeg, Range::positive(45),
          "width δ over which a stop's corner is smoothed (C1 ramp; 2°)");
  v.field("stop_damping", j.stop_damping_Nms_per_rad, Unit::kNmsPerRad, Range::non_negative(),
          "not in the paper: damping inside a stop, growing over its corner (0: an elastic stop)");
  // A stance variant starts from the joint's own spring and damper: keys not given in
  // `stance` keep those.
  v.on_load([&] {
    if (!j.has_stance_variant) j.stance = j.passive;
  });
  v.optional_section("stance", j.has_stance_variant,
                     "spring and damper used while this leg is the stance leg (Sect. 3.2.3); "
                     "keys not given keep the joint's own; ~: none",
                     [&](auto& v) { visit(v, j.stance); });
}

// joints: all_hips / all_knees / all_ankles apply to both sides first, then the per-side
// sections (right_hip, ...) apply on top of them.
template <class V>
void visit_joints(V& v, std::array<model::JointParams, model::kNumJoints>& js) {
  using namespace model;
  v.broadcast_section("all_hips", "keys of a joint, applied to right_hip and left_hip first",
                      js[kHipR], js[kHipL]);
  v.broadcast_section("all_knees", "keys of a joint, applied to right_knee and left_knee first",
                      js[kKneeR], js[kKneeL]);
  v.broadcast_section("all_ankles", "keys of a joint, applied to right_ankle and left_ankle first",
                      js[kAnkleR], js[kAnkleL]);
  for (int i = 0; i < kNumJoints; ++i)
    v.section(kJointNames[i], js[i], "passive structures and actuation of this joint (Table C1)");
}

// ---- contact, ground, physics ----

template <class V>
void visit(V& v, model::ContactParams& c) {
  v.field("stiffness_x", c.stiffness_x_N_per_m, Unit::kNPerM, Range::non_negative(),
          "tangential (stick) spring K_gx (App. C: 1e5)");
  v.field("stiffness_y", c.stiffness_y_N_per_m, Unit::kNPerM, Range::non_negative(),
          "normal spring K_gy (App. C: 1e6)");
  v.field("damping_x", c.damping_x_Ns_per_m, Unit::kNsPerM, Range::non_negative(),
          "tangential damper D_gx (App. C: 1e3)");
  v.field("damping_y", c.damping_y_Ns_per_m, Unit::kNsPerM, Range::non_negative(),
          "normal damper D_gy (App. C: 1e4)");
  v.field("friction", c.friction, Unit::kNone, Range::non_negative(),
          "Coulomb friction coefficient μ (App. C: 0.5)");
  v.field("normal_damper_pulls", c.normal_damper_pulls,
          "true: Eq. A1 as written, unclamped: the normal damper pulls a penetrating point that "
          "moves up (false: the normal force never pulls, DESIGN.md)");
  v.field("enabled", c.enabled, "false: no ground contact at all (tests, free fall)");
}

template <class V>
void visit(V& v, model::Ground& g) {
  v.field("slope", g.slope, Unit::kNone, Range::between(-1, 1),
          "direction coefficient r of the ground y = r x (0.1 is 5.7° uphill)");
}

template <class V>
void visit_physics(V& v, model::Model& m) {
  v.field("gravity", m.gravity_m_per_s2, Unit::kMPerS2, Range::non_negative(100),
          "gravitational acceleration g, along −y");
  v.field("joint_damping", m.joint_damping,
          "false: no passive joint damping (energy-conservation tests)");
  v.field("joint_stops", m.joint_stops, "false: no range-of-motion stops (tests)");
  v.choice("riener_edrich", m.riener_edrich,
           Choices<model::HumanPassiveJoints>{
               {"none", model::HumanPassiveJoints::kNone, "Table C1's springs and the soft stops only"},
               {"hips_knees", model::HumanPassiveJoints::kHipsKnees,
                "at the hips and knees, the joints for which the paper takes passive moments from "
                "human data (Yoon & Mansour 1982, Mansour & Audu 1986)"},
               {"ankles", model::HumanPassiveJoints::kAnkles, "at the ankles only"},
               {"all", model::HumanPassiveJoints::kAll, "at every joint"}},
           "Riener & Edrich's (1999) passive moments from human data, coupled across each leg's "
           "joints, added to Table C1's springs: a stand-in for the paper's (joints.hpp)");
}

// ---- plant ----

template <class V>
void visit(V& v, plant::IntegratorSettings& s) {
  v.field("relative_tolerance", s.relative_tolerance, Unit::kNone, Range::positive(0.1),
          "CVODE relative tolerance");
  v.field("absolute_tolerance", s.absolute_tolerance, Unit::kNone, Range::positive(1),
          "CVODE absolute tolerance on q (m, rad) and q̇ (m/s, rad/s)");
  v.field("max_step", s.max_step_s, Unit::kS, Range::non_negative(),
          "largest internal step; 0: no limit");
  v.field("max_steps_per_call", s.max_steps_per_call, Range::at_least(1),
          "CVODE mxstep: internal steps per advance() before it fails");
  v.field("max_events_per_call", s.max_events_per_call, Range::at_least(1),
          "contact mode switches per advance() before it fails (chattering)");
  v.choice("jacobian", s.jacobian,
           Choices<plant::JacobianMethod>{
               {"difference_quotient", plant::JacobianMethod::kDifferenceQuotient,
                "CVODE's dense difference quotients (18 right-hand sides each)"},
               {"analytic", plant::JacobianMethod::kAnalytic,
                "exact, by forward-mode AD of the dynamics (plant/linearize.hpp)"}},
           "the Jacobian of CVODE's Newton iteration (changes results only within the tolerances)");
  v.field("continuation", s.continuation,
          "an advance() starting where the last ended (same state, modes, input) continues CVODE "
          "instead of re-initialising it (changes results only within the tolerances)");
  v.choice("linear_solver", s.linear_solver,
           Choices<plant::LinearSolverKind>{
               {"sundials_dense", plant::LinearSolverKind::kSundialsDense, "SUNLinSol_Dense"},
               {"eigen_lu", plant::LinearSolverKind::kEigenLu,
                "the same partial-pivoting LU by Eigen's fixed-size 18 × 18 PartialPivLU"},
               {"schur", plant::LinearSolverKind::kSchur,
                "the same systems by their block structure: a 9 × 9 LU of the Schur complement"}},
           "the dense solver of CVODE's Newton systems (the three differ by rounding)");
  v.choice("vector_ops", s.vector_ops,
           Choices<plant::VectorOpsKind>{
               {"serial", plant::VectorOpsKind::kSerial, "SUNDIALS' serial N_Vector as it comes"},
               {"fixed_length", plant::VectorOpsKind::kFixedLength,
                "the same operations at compile-time length 18 (plant/vector_ops.hpp)"}},
           "CVODE's vector arithmetic (the two give the same bits; fixed_length is faster)");
}

}  // namespace biped::config
