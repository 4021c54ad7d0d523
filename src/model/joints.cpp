#include "model/joints.hpp"

#include <cmath>

namespace biped::model {

namespace {
constexpr double kDeg = M_PI / 180.0;

JointParams make(double K, double D, double lo_deg, double hi_deg) {
  JointParams j;
  j.passive = {K, D};
  j.min_rad = lo_deg * kDeg;
  j.max_rad = hi_deg * kDeg;
  return j;
}

// Integral of the C¹ ramp: R(d) = ∫ r, so that the stop energy is k_stop R(·).
double ramp_integral(double d, double delta) {
  if (d <= 0.0) return 0.0;
  if (d < delta) return d * d * d / (6.0 * delta);
  return delta * delta / 6.0 + 0.5 * (d - delta) * (d - delta) + 0.5 * delta * (d - delta);
}
}  // namespace

std::array<JointParams, kNumJoints> default_joints() {
  std::array<JointParams, kNumJoints> js{};
  for (int side = 0; side < 2; ++side) {
    js[joint_of(side, 0)] = make(5.0, 4.0, -30.0, 120.0);    // hip
    js[joint_of(side, 1)] = make(35.0, 3.0, -140.0, 0.0);    // knee
    js[joint_of(side, 2)] = make(58.0, 1.32, -35.0, 30.0);   // ankle
  }
  return js;
}

double passive_energy(const JointParams& j, double theta, bool stance, bool with_stops) {
  const SpringDamper& sd = (stance && j.has_stance_variant) ? j.stance : j.passive;
  double e = 0.5 * sd.stiffness_Nm_per_rad * (theta - j.neutral_rad) * (theta - j.neutral_rad);
  if (with_stops) {
    e += j.stop_stiffness_Nm_per_rad * (ramp_integral(j.min_rad - theta, j.stop_smoothing_rad) +
                                        ramp_integral(theta - j.max_rad, j.stop_smoothing_rad));
  }
  return e;
}

}  // namespace biped::model
