#include "gait/initial_posture.hpp"

#include <cmath>

namespace biped::gait {

void walking_start_state(const model::Model& m, const WalkingStart& w, model::VecQd& q, model::VecQd& qd) {
  const model::BodyParams& b = m.body;
  const int st = w.stance_side, sw = 1 - w.stance_side;
  const double L = b.segment[model::thigh_of(st)].length_m + b.segment[model::shank_of(st)].length_m;
  const double foot_angle = std::atan(m.ground.slope);  // stance foot flat on the ground
  // the ankle above the ground so that the lower sole point penetrates by `penetration_m`
  const double ax = w.stance_ankle_x_m;
  const double c = std::cos(foot_angle), s = std::sin(foot_angle);
  double lowest = 1e9;
  for (const model::Vec2d& r : {b.foot.heel_local_m, b.foot.ball_local_m}) {
    const double px = c * r.x - s * r.y, py = s * r.x + c * r.y;  // relative to the ankle
    const double gap = ((px + ax) * m.ground.nx() + py * m.ground.ny());
    lowest = std::fmin(lowest, gap);
  }
  // ankle y such that the lowest point's gap = −penetration (gap is linear in y with slope n_y)
  const double ay = (-w.penetration_m - lowest) / m.ground.ny();
  const double phi = w.stance_leg_angle_rad;
  q.setZero();
  q[model::kHipX] = ax - L * std::sin(phi);
  q[model::kHipY] = ay + L * std::cos(phi);
  q[model::kPhiTrunk] = -w.trunk_angle_rad;
  q[model::angle_coord(model::thigh_of(st))] = phi;
  q[model::angle_coord(model::shank_of(st))] = phi;
  q[model::angle_coord(model::foot_of(st))] = foot_angle;
  q[model::angle_coord(model::thigh_of(sw))] = w.swing_thigh_angle_rad;
  q[model::angle_coord(model::shank_of(sw))] = w.swing_thigh_angle_rad - w.swing_knee_flexion_rad;
  q[model::angle_coord(model::foot_of(sw))] = w.swing_foot_angle_rad;

  const double phid = -w.speed_m_per_s / (L * std::cos(phi));
  qd.setZero();
  qd[model::kHipX] = w.speed_m_per_s;
  qd[model::kHipY] = -L * std::sin(phi) * phid;
  qd[model::angle_coord(model::thigh_of(st))] = phid;
  qd[model::angle_coord(model::shank_of(st))] = phid;
  qd[model::angle_coord(model::thigh_of(sw))] = w.swing_thigh_rate_rad_per_s;
  qd[model::angle_coord(model::shank_of(sw))] = w.swing_thigh_rate_rad_per_s - w.swing_knee_flexion_rate_rad_per_s;
  qd[model::angle_coord(model::foot_of(sw))] = w.swing_thigh_rate_rad_per_s - w.swing_knee_flexion_rate_rad_per_s;
}

}  // namespace biped::gait
