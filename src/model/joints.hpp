#pragma once
// Passive joint structures (Sect. 2.1; App. C, Table C1).
//
// Each joint carries a linear spring and damper about the neutral standing posture
// (Table C1: hip K 5, D 4; knee K 35, D 3; ankle K 58, D 1.32; K in N m/rad, D in N m s/rad)
// plus smooth range-of-motion stops:
//
//   M_passive(θ, θ̇) = −K (θ − θ₀) − D θ̇ + k_stop [ r(θ_min − θ) − r(θ − θ_max) ]
//                      − c_stop [ r'(θ_min − θ) + r'(θ − θ_max) ] θ̇
//
// where r is a C¹ ramp: r(d) = 0 for d ≤ 0, d²/(2δ) for 0 < d < δ, d − δ/2 for d ≥ δ, and r'
// its slope (0, d/δ, 1). The stop is exactly zero inside [θ_min, θ_max], a linear spring of
// k_stop outside, and its corner is smoothed over δ (gait2dc uses 5000 N m/rad; we smooth over
// 2°). Not in the paper: c_stop, a damper that acts only in a stop and grows with r' over its
// corner (as OpenSim's CoordinateLimitForce damps in its transition region); 0 by default,
// which makes a stop a perfectly elastic wall (the joint's own D is Table C1's, a few N m s/rad).
//
// Deviation from the paper: the paper's nonlinear stop characteristics come from Yoon &
// Mansour (1982) and Mansour & Audu (1986), whose coefficients we do not have; the soft
// stops above are documented in REFERENCE.md §3. Default ranges (joint angle θ as in
// types.hpp): hip −30°…120° (flexion +), knee −140°…0° (flexion −, no hyperextension),
// ankle −35°…30° (dorsiflexion +).
//
// Phase-dependent passive properties (Sect. 3.2.3, the knee "locked in stance"): a joint may
// carry a second spring/damper pair used while its leg is the stance leg; the gait layer
// tells the plant which leg stands (PlantInput::stance_variant).
#include <array>
#include <cmath>

#include "model/types.hpp"

namespace biped::model {

struct SpringDamper {
  double stiffness_Nm_per_rad = 0.0;
  double damping_Nms_per_rad = 0.0;
};

struct JointParams {
  SpringDamper passive;              // Table C1
  bool has_stance_variant = false;   // use `stance` while this leg is the stance leg
  SpringDamper stance;
  double neutral_rad = 0.0;          // spring rest angle θ₀
  double min_rad = 0.0;              // range-of-motion stop, lower
  double max_rad = 0.0;              // range-of-motion stop, upper
  double stop_stiffness_Nm_per_rad = 5000.0;
  double stop_smoothing_rad = 2.0 * M_PI / 180.0;  // δ = 2°
  double stop_damping_Nms_per_rad = 0.0;            // c_stop: damping inside a stop (0: none)
  bool actuated = true;              // false: no active torque (passive joint)
};

// Table C1 defaults and the ranges above, for every joint of both legs.
std::array<JointParams, kNumJoints> default_joints();

// C¹ ramp used by the stops.
template <typename T>
inline T smooth_ramp(const T& d, double delta) {
  if (d <= 0.0) return T(0.0);
  if (d < delta) return d * d / (2.0 * delta);
  return d - 0.5 * delta;
}

// Slope r'(d) of the C¹ ramp: 0, d/δ over the corner, 1 beyond.
template <typename T>
inline T smooth_ramp_slope(const T& d, double delta) {
  if (d <= 0.0) return T(0.0);
  if (d < delta) return d / delta;
  return T(1.0);
}

// Range-of-motion stop moment at joint angle θ (positive in the direction of increasing θ).
template <typename T>
inline T stop_moment(const JointParams& j, const T& theta) {
  return j.stop_stiffness_Nm_per_rad *
         (smooth_ramp(T(j.min_rad - theta), j.stop_smoothing_rad) -
          smooth_ramp(T(theta - j.max_rad), j.stop_smoothing_rad));
}

// Whole passive moment; `stance` selects the stance variant where the joint has one.
template <typename T>
inline T passive_moment(const JointParams& j, const T& theta, const T& theta_dot, bool stance,
                        bool with_damping, bool with_stops) {
  const SpringDamper& sd = (stance && j.has_stance_variant) ? j.stance : j.passive;
  T m = -sd.stiffness_Nm_per_rad * (theta - j.neutral_rad);
  if (with_damping) m -= sd.damping_Nms_per_rad * theta_dot;
  if (with_stops) {
    m += stop_moment(j, theta);
    if (with_damping && j.stop_damping_Nms_per_rad > 0.0)
      m -= j.stop_damping_Nms_per_rad *
           (smooth_ramp_slope(T(j.min_rad - theta), j.stop_smoothing_rad) +
            smooth_ramp_slope(T(theta - j.max_rad), j.stop_smoothing_rad)) *
           theta_dot;
  }
  return m;
}

// Riener & Edrich (1999), J. Biomech. 32:539–544 (REFERENCE.md §3): passive moments measured
// on human subjects, coupled across the joints of a leg by the two-joint muscles. With their
// angles in degrees (hip φH and knee φK + in flexion, ankle φA + in plantarflexion) and each
// moment + in the direction of its own angle, N m:
//
//   M_H = exp(1.4655 − 0.0034 φK − 0.0750 φH) − exp(1.3403 − 0.0226 φK + 0.0305 φH) + 8.072
//   M_K = exp(1.800 − 0.0460 φA − 0.0352 φK + 0.0217 φH)
//       − exp(−3.971 − 0.0004 φA + 0.0495 φK − 0.0128 φH) − 4.820 + exp(2.220 − 0.150 φK)
//   M_A = exp(2.1016 − 0.0843 φA − 0.0176 φK) − exp(−7.9763 + 0.1949 φA + 0.0008 φK) − 1.792
//
// In types.hpp's convention (hip θ + flexion, knee θ − flexion, ankle θ + dorsiflexion; a
// moment + towards increasing θ): φH = θ_hip, φK = −θ_knee, φA = −θ_ankle (degrees), and the
// moments on hip, knee and ankle are +M_H, −M_K, −M_A. Not in the paper: a stand-in for the
// nonlinear passive structures it takes from human data (Yoon & Mansour 1982, Mansour &
// Audu 1986), whose coefficients we do not have. They are whole moments, non-zero at the
// neutral posture (+8.6, +10.4, +6.4 N m in their convention), and are added to Table C1's
// springs as the paper adds its human-data structures (`physics.riener_edrich`: none,
// hips_knees, ankles or all; none in the built-in defaults, all in configs/basic_gait.yaml
// and the experiments since session 23). They are not the gradient of a potential (the
// coupling terms are not symmetric), so no energy is defined for them and
// potential_energy() leaves them out.
template <typename T>
struct LegPassiveMoments {
  T hip, knee, ankle;  // N m, types.hpp's convention
};

template <typename T>
inline LegPassiveMoments<T> riener_edrich_moments(const T& hip_rad, const T& knee_rad,
                                                  const T& ankle_rad) {
  using std::exp;
  constexpr double kToDeg = 180.0 / M_PI;
  const T pH = hip_rad * kToDeg;
  const T pK = -knee_rad * kToDeg;
  const T pA = -ankle_rad * kToDeg;
  const T mH = exp(1.4655 - 0.0034 * pK - 0.0750 * pH) - exp(1.3403 - 0.0226 * pK + 0.0305 * pH) + 8.072;
  const T mK = exp(1.800 - 0.0460 * pA - 0.0352 * pK + 0.0217 * pH) -
               exp(-3.971 - 0.0004 * pA + 0.0495 * pK - 0.0128 * pH) - 4.820 + exp(2.220 - 0.150 * pK);
  const T mA = exp(2.1016 - 0.0843 * pA - 0.0176 * pK) - exp(-7.9763 + 0.1949 * pA + 0.0008 * pK) - 1.792;
  return {mH, -mK, -mA};
}

// Potential energy stored in a joint's spring and stops (for energy checks).
double passive_energy(const JointParams& j, double theta, bool stance, bool with_stops);

}  // namespace biped::model
