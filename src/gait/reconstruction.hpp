#pragma once
// Reconstruction of the dependent gait descriptor (Sect. 2.2, App. B, Fig. 19, Table C2):
// step length S, step time T and CoM horizontal speed at push-off V_TO are tied together by
// the ballistic motion of the CoM during the swing phase, so any two of them give the third.
//
// App. B in our words. During swing the stance knee is straight and the trunk upright, so
// the ankle moment can hardly change the CoM's motion: the body is an inverted pendulum, all
// mass at the CoM on a massless rod pivoting on the stance ankle (Fig. 19A). From the CoM
// state at the start of swing (push-off), the pendulum gives the CoM at the end of the swing
// time T. At heel contact (HC) the posture of the legs is specified (the swing knee and ankle
// angles) and the swing heel is, by definition, on the ground; that fixes the thigh angles,
// hence the swing heel's position and S (Fig. 19B). Reconstructing T from (S, V_TO) or V_TO
// from (S, T) inverts that relation.
//
// Pendulum (θ the rod's angle from the vertical, forward positive, l the ankle–CoM distance
// at push-off, both measured from the world vertical, not the ground normal):
//
//   θ̈ = (g/l) sin θ,   θ(0) = θ₀ = atan2(x_CoM − x_ankle, y_CoM − y_ankle),
//   θ̇(0) = θ̇₀ = V_TO / (l cos θ₀)                     (V_TO horizontal: ẋ = l cos θ · θ̇)
//
// integrated by classical RK4 with a fixed step h (ReconstructionSettings, default 1e-3 s)
// and one final partial step, so that θ(T) is continuous in T. Its global error, measured
// against h = 1e-5 s and against the energy relation θ̇² = θ̇₀² + (2g/l)(cos θ₀ − cos θ), is
// 5e-13 rad over a 0.42 s swing and 3e-12 rad over 1.5 s at h = 1e-3 s (it scales as
// (ωh)⁴, ω = √(g/l) ≈ 3.1 /s: 3e-14 rad at 5e-4 s, 5e-9 rad at 1e-2 s), far below anything
// the pendulum approximation itself could resolve; h = 1e-4 s costs ten times more for no
// gain.
//
// Heel-contact configuration (the full 9 coordinates, model/types.hpp conventions):
//   stance foot  flat on the ground (φ = atan r) with its ankle where it was at push-off;
//   stance leg   shank angle α (unknown), knee at its commanded flexion (default 0, straight):
//                φ_thigh = α + flexion;
//   trunk        at its commanded absolute angle (default 0, upright);
//   swing leg    thigh angle φ (unknown), knee at its commanded flexion (Table C2: 4°),
//                φ_shank = φ − flexion, ankle at its commanded joint angle (default 0):
//                φ_foot = φ_shank + θ_ankle;
//   hip          from the stance ankle up the stance leg.
// Two conditions fix (α, φ):
//   (a) the whole-body CoM, model::com_position of this configuration (not a constant hip
//       offset: the swing leg moving ahead shifts the CoM by several cm), is seen from the
//       stance ankle at the pendulum's angle: atan2(x_CoM − x_ankle, y_CoM − y_ankle) = θ(T);
//   (b) the swing heel is on the ground: (p_heel − p_ground)·n = 0 (model::Ground, level or
//       slope r; the same gap as the contact model's, contact.hpp).
// With the swing knee and ankle fixed the swing leg is one rigid body about the hip, heel
// = hip + R(φ) w, so (b) is solved for φ in closed form for each α (A cos φ + B sin φ = c;
// of its two roots the one with the heel further forward); (a) is then a bracketed 1-D root
// in α (regula falsi, Illinois variant). An α for which the swing heel cannot reach the
// ground (hip higher than the swing leg is long) is outside the search; a request beyond
// the reachable range is a status (ok = false, message), never an exception.
//
// The 1-D roots rely on Θ(α) and S(α) decreasing with α (a stance leg further behind carries
// hip, swing leg and CoM forward); we checked this on a fine grid over the whole search range
// for r = −0.1, 0, 0.1, and the tests check S(T) and S(V) are increasing.
//
//   S = x_heel,swing − x_heel,stance        (heel to heel, horizontal, at HC)
//
// Both heels are the HC configuration's: the stance heel is that of the flat stance foot
// about the push-off ankle, the same point as the planted heel when the stance foot is flat
// at push-off (as it is in single support).
//
// The three pairings:
//   reconstruct_step_length(T, V):   θ(T) from the pendulum, then (a)+(b) → S.
//   reconstruct_step_time(S, V):     (b) and S = x_heel,sw − x_heel,st fix α and φ, hence the
//                                    CoM angle θ_HC; T is the first time the pendulum reaches
//                                    θ_HC (RK4 steps, then the crossing inside the last step
//                                    solved on the same partial RK4 step reconstruct_step_length
//                                    uses, so the two are exact inverses). T must lie in
//                                    [min_step_time_s, max_step_time_s] (default 0.05…1.5 s).
//                                    Equivalent to a 1-D root of S(T) − S, without nesting.
//   reconstruct_push_off_speed(S,T): θ_HC from S as above; θ̇₀ solving θ(T; θ̇₀) = θ_HC by
//                                    Newton on the RK4 sensitivity ∂θ(T)/∂θ̇₀ (exact for the
//                                    discrete integrator), safeguarded by a bracket; then
//                                    V = θ̇₀ l cos θ₀. θ(T) increases with θ̇₀ while |θ| < π/2.
//
// Approximations (all App. B's or forced by it):
//   * point-mass pendulum on the stance ankle: no ankle moment, no rotational inertia of the
//     body about its CoM, rod length l constant (the CoM's distance from the ankle in the HC
//     configuration generally differs from l; Reconstruction::com_distance_mismatch_m reports
//     it; only the angle is matched, as Fig. 19 does);
//   * the V_TO that enters is the CoM's horizontal velocity; its vertical part is dropped
//     (the pendulum's velocity is perpendicular to the rod);
//   * stance knee straight (or at its commanded flexion) and stance foot flat at HC;
//   * swing knee and ankle exactly at their commanded values at HC (Table C2's end points);
//   * at the start of double support, for the S & T pairing, the push-off has not happened
//     yet: swing_start_predicted_at_toe_off moves the current CoM horizontally by (current
//     CoM horizontal velocity × planned double-support time) at constant height, and pivots
//     the pendulum on the front ankle placed where it will be once the front foot is flat
//     about its heel (equal to the current ankle if the foot is already flat). The CoM is in
//     fact accelerated during push-off and rises or falls; the reconstruction is redone from
//     the actual state at the start of swing.
// Not in the paper: the swing ball's gap at HC is reported (swing_ball_gap_m); a negative
// value means the commanded swing ankle would put the ball under the ground (for instance a
// neutral ankle with a vertical shank uphill), i.e. not a heel-first contact; it is the
// caller's to reject.
//
// Configurable: the HC posture (ContactPosture: swing knee flexion, swing ankle angle, trunk
// angle, stance knee flexion), the pendulum step and the step-time search interval
// (ReconstructionSettings), the ground (model.ground) and gravity (model.gravity_m_per_s2).
//
// Pure functions: (model, swing start, posture, two descriptors) → Reconstruction; no hidden
// state, safe to call from any thread. Cost (h = 1e-3 s): a hundred RK4 steps per 0.1 s of
// step time and a few dozen CoM evaluations; measured (Release, one core) about 25 µs for
// reconstruct_step_length, 20 µs for _step_time and 65 µs for _push_off_speed.
#include <Eigen/Core>
#include <string>

#include "model/dynamics.hpp"

namespace biped::gait {

// The CoM state at the start of the swing phase (push-off), relative to the stance ankle.
struct SwingStart {
  int stance_side = model::kRight;                  // model::kRight or model::kLeft
  Eigen::Vector2d ankle_m = Eigen::Vector2d::Zero();  // stance ankle (pendulum pivot), world
  Eigen::Vector2d com_m = Eigen::Vector2d::Zero();    // whole-body CoM, world
  double com_vx_m_per_s = 0.0;  // CoM horizontal velocity (measured; informational: the
                                // reconstruct_* functions take V explicitly)
};

// The commanded posture at heel contact (Table C2). Angles in radians, types.hpp signs.
struct ContactPosture {
  double swing_knee_flexion_rad = 4.0 * M_PI / 180.0;  // flexion > 0 (knee joint θ = −flexion)
  double swing_ankle_rad = 0.0;   // swing ankle joint angle θ = φ_foot − φ_shank (dorsiflexion > 0)
  double trunk_phi_rad = 0.0;     // trunk absolute angle (> 0 leans BACKWARD; the paper's
                                  // "trunk 10° forward" is −10°)
  double stance_knee_flexion_rad = 0.0;  // flexion > 0; 0 is straight
};

struct ReconstructionSettings {
  double pendulum_step_s = 1e-3;  // RK4 step h (error: see the header comment)
  double min_step_time_s = 0.05;  // accepted range of T (reconstruct_step_time)
  double max_step_time_s = 1.5;
  // false: reconstruct_step_time does not format its own failure messages (a T out of range
  // leaves the message empty; a step length the leg cannot reach keeps only the contact
  // solver's message, unprefixed): the walker's per-sample re-plan of the swing, which
  // discards failures (near the swing's end T falls below its minimum at every sample), then
  // allocates nothing.
  bool describe_failures = true;
};

struct Reconstruction {
  bool ok = false;
  std::string message;                  // why not, when !ok; empty when ok
  double step_length_m = 0.0;           // S, heel to heel, horizontal
  double step_time_s = 0.0;             // T
  double push_off_speed_m_per_s = 0.0;  // V_TO (horizontal)
  double swing_thigh_rad = 0.0;         // φ of the swing thigh at HC: Table C2's "swing femur" reference
  // reconstruct_step_time: the heel-contact posture for S was found (swing_thigh_rad, q_contact
  // are valid), so a failure (!ok) is the pendulum's: its CoM does not reach θ_HC in range
  bool contact_posture_found = false;
  double stance_thigh_rad = 0.0;        // φ of the stance thigh at HC
  model::VecQd q_contact = model::VecQd::Zero();  // full configuration at HC
  Eigen::Vector2d com_contact_m = Eigen::Vector2d::Zero();  // model::com_position(q_contact)
  // diagnostics
  double theta0_rad = 0.0;              // pendulum angle at push-off
  double theta_contact_rad = 0.0;       // pendulum angle at HC, θ(T)
  double pendulum_length_m = 0.0;       // l
  double com_distance_mismatch_m = 0.0; // |CoM_HC − ankle| − l
  double swing_ball_gap_m = 0.0;        // swing ball's gap at HC (< 0: under the ground)
};

// --- building a swing start from a model state ------------------------------------------------

// At the start of swing, from the actual state: the stance ankle, the CoM and its
// horizontal velocity (model::com_velocity).
SwingStart swing_start_from_state(const model::Model& model, const model::VecQd& q,
                                  const model::VecQd& qd, int stance_side);

// At the start of double support, before push-off (for the S & T pairing): the CoM moved
// horizontally by v_x × double_support_time_s at constant height, pivot on the front foot's
// ankle as it will be once that foot is flat about its heel (see the header comment).
SwingStart swing_start_predicted_at_toe_off(const model::Model& model, const model::VecQd& q,
                                            const model::VecQd& qd, int front_side,
                                            double double_support_time_s);

// --- the three pairings ---------------------------------------------------------------------

Reconstruction reconstruct_step_length(const model::Model& model, const SwingStart& start,
                                       const ContactPosture& posture, double step_time_s,
                                       double push_off_speed_m_per_s,
                                       const ReconstructionSettings& settings = {});

Reconstruction reconstruct_step_time(const model::Model& model, const SwingStart& start,
                                     const ContactPosture& posture, double step_length_m,
                                     double push_off_speed_m_per_s,
                                     const ReconstructionSettings& settings = {});

Reconstruction reconstruct_push_off_speed(const model::Model& model, const SwingStart& start,
                                          const ContactPosture& posture, double step_length_m,
                                          double step_time_s,
                                          const ReconstructionSettings& settings = {});

// --- the building blocks (exposed for tests and diagnostics) ---------------------------------

struct PendulumState {
  double theta_rad = 0.0;
  double theta_dot_rad_per_s = 0.0;
};

// θ̈ = g_over_l · sin θ from `initial` over `duration_s` (RK4, fixed step, final partial step).
PendulumState integrate_pendulum(const PendulumState& initial, double g_over_l_per_s2,
                                 double duration_s, double step_s);

// The HC configuration whose CoM is seen from the stance ankle at θ_contact (conditions a, b).
// Fills ok/message, step_length_m, the thigh angles, q_contact, com_contact_m,
// theta_contact_rad, swing_ball_gap_m; leaves T and V alone.
Reconstruction solve_contact_for_angle(const model::Model& model, const SwingStart& start,
                                       const ContactPosture& posture, double theta_contact_rad);

// The HC configuration with the swing heel on the ground at step length S (condition b and
// S); theta_contact_rad is the CoM angle it implies.
Reconstruction solve_contact_for_step_length(const model::Model& model, const SwingStart& start,
                                             const ContactPosture& posture, double step_length_m);

}  // namespace biped::gait
