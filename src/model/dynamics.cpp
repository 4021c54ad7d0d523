#include "model/dynamics.hpp"

namespace biped::model {

MatQd mass_matrix(const Model& model, const VecQd& q) {
  MatQd M;
  VecQd f;
  ContactState cs;  // all air: contact forces do not enter M anyway
  PlantInput in;
  mass_and_forces(model, q, VecQd::Zero().eval(), cs, in, M, f);
  return M;
}

double kinetic_energy_segments(const Model& model, const VecQd& q, const VecQd& qd) {
  const auto k = kinematics(model.body, q);
  double e = 0.0;
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    const auto pj = point_jacobian(model.body, k, qd, i, sp.com_local_m);
    const double w = qd[angle_coord(i)];
    e += 0.5 * sp.mass_kg * pj.v.squaredNorm() + 0.5 * sp.inertia_kgm2 * w * w;
  }
  return e;
}

double potential_energy(const Model& model, const VecQd& q, const PlantInput& in) {
  const auto k = kinematics(model.body, q);
  const VecQd zero = VecQd::Zero();
  double e = 0.0;
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    const auto pj = point_jacobian(model.body, k, zero, i, sp.com_local_m);
    e += sp.mass_kg * model.gravity_m_per_s2 * pj.p.y();
  }
  for (int j = 0; j < kNumJoints; ++j) {
    e += passive_energy(model.joints[j], joint_angle(q, j), in.stance[j / 3], model.joint_stops);
  }
  return e;
}

Eigen::Vector2d com_position(const Model& model, const VecQd& q) {
  const auto k = kinematics(model.body, q);
  const VecQd zero = VecQd::Zero();
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double m = 0.0;
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    p += sp.mass_kg * point_jacobian(model.body, k, zero, i, sp.com_local_m).p;
    m += sp.mass_kg;
  }
  return p / m;
}

Eigen::Vector2d linear_momentum(const Model& model, const VecQd& q, const VecQd& qd) {
  const auto k = kinematics(model.body, q);
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    p += sp.mass_kg * point_jacobian(model.body, k, qd, i, sp.com_local_m).v;
  }
  return p;
}

Eigen::Vector2d com_velocity(const Model& model, const VecQd& q, const VecQd& qd) {
  return linear_momentum(model, q, qd) / model.body.total_mass_kg();
}

double angular_momentum_about_com(const Model& model, const VecQd& q, const VecQd& qd) {
  const auto k = kinematics(model.body, q);
  std::array<PointJacobian<double>, kNumSegments> seg;
  Eigen::Vector2d c = Eigen::Vector2d::Zero(), vc = Eigen::Vector2d::Zero();
  double m = 0.0;
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    seg[i] = point_jacobian(model.body, k, qd, i, sp.com_local_m);
    c += sp.mass_kg * seg[i].p;
    vc += sp.mass_kg * seg[i].v;
    m += sp.mass_kg;
  }
  c /= m;
  vc /= m;
  double L = 0.0;
  for (int i = 0; i < kNumSegments; ++i) {
    const auto& sp = model.body.segment[i];
    const Eigen::Vector2d d = seg[i].p - c, dv = seg[i].v - vc;
    L += sp.inertia_kgm2 * qd[angle_coord(i)] + sp.mass_kg * (d.x() * dv.y() - d.y() * dv.x());
  }
  return L;
}

Eigen::Vector2d contact_point_position(const Model& model, const VecQd& q, int c) {
  const auto k = kinematics(model.body, q);
  return point_jacobian(model.body, k, VecQd::Zero().eval(), kContactSegment[c], model.body.foot.contact_local_m(c)).p;
}

Eigen::Vector2d contact_point_velocity(const Model& model, const VecQd& q, const VecQd& qd, int c) {
  const auto k = kinematics(model.body, q);
  return point_jacobian(model.body, k, qd, kContactSegment[c], model.body.foot.contact_local_m(c)).v;
}

VecQd standing_posture(const Model& model, double clearance_m) {
  const BodyParams& b = model.body;
  VecQd q = VecQd::Zero();
  const double sole = std::fmax(-b.foot.heel_local_m.y, -b.foot.ball_local_m.y);
  q[kHipY] = sole + b.segment[kShankR].length_m + b.segment[kThighR].length_m + clearance_m;
  return q;
}

}  // namespace biped::model
