#include "gait/biped_plant.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "plant/linearize.hpp"

namespace biped::gait {

using model::kNq;
using model::kNx;

BipedPlant::BipedPlant(const model::Model& m, const plant::IntegratorSettings& prediction_settings)
    : model_(m), plant_(m, prediction_settings) {
  for (int j = 0; j < model::kNumJoints; ++j)
    if (m.joints[j].actuated) actuated_.push_back(j);
}

void BipedPlant::set_outputs(const std::vector<ResolvedOutput>& outputs, const std::array<bool, 2>& stance) {
  outputs_ = outputs;
  stance_ = stance;
}

model::PlantInput BipedPlant::plant_input(const Eigen::Ref<const Eigen::VectorXd>& u) const {
  model::PlantInput in;
  for (std::size_t i = 0; i < actuated_.size(); ++i) in.torque_Nm[actuated_[i]] = u[static_cast<int>(i)];
  in.stance = stance_;
  return in;
}

double BipedPlant::output_value(const model::Model& m, const ResolvedOutput& o, const plant::PlantState& s) {
  const model::VecQd q = s.x.head<kNq>();
  switch (o.quantity) {
    case Quantity::kJointFlexion: return o.sign * o.scale * model::joint_angle(q, o.index);
    case Quantity::kSegmentAngle: return o.sign * o.scale * q[model::angle_coord(o.index)];
    case Quantity::kSegmentRate: return o.sign * o.scale * s.x[kNq + model::angle_coord(o.index)];
    case Quantity::kJointRate: {
      const model::VecQd qd = s.x.tail<kNq>();
      return o.sign * o.scale * model::joint_angle(qd, o.index);  // θ̇_j: joint_angle is linear in q
    }
    case Quantity::kPointVelocityX: {
      const model::VecQd qd = s.x.tail<kNq>();
      const Eigen::Vector2d v = model::contact_point_velocity(m, q, qd, o.index);
      const model::Ground& g = m.ground;
      return v.x() * g.tx() + v.y() * g.ty();  // along the ground, forward +
    }
    case Quantity::kComVelocityX: {
      const model::VecQd qd = s.x.tail<kNq>();
      return model::com_velocity(m, q, qd).x();
    }
    case Quantity::kAngularMomentum: {
      const model::VecQd qd = s.x.tail<kNq>();
      return model::angular_momentum_about_com(m, q, qd);
    }
    case Quantity::kComRadialVelocity: {
      // r = CoM − ankle (the foot segment's origin); ṙ·r/|r|, the ankle's velocity that of the
      // foot's origin (model::point_jacobian, offset 0)
      const model::VecQd qd = s.x.tail<kNq>();
      const auto k = model::kinematics<double>(m.body, q);
      const Eigen::Vector2d r = model::com_position(m, q) - k.origin[o.index];
      const Eigen::Vector2d ankle_v = model::point_jacobian(m.body, k, qd, o.index, model::Vec2d{}).v;
      const Eigen::Vector2d v = model::com_velocity(m, q, qd) - ankle_v;
      const double n = r.norm();
      return n > 0.0 ? v.dot(r) / n : 0.0;
    }
    case Quantity::kPointHeight: {
      const Eigen::Vector2d p = model::contact_point_position(m, q, o.index);
      return p.x() * m.ground.nx() + p.y() * m.ground.ny();
    }
    case Quantity::kNormalForce: {
      const model::VecQd qd = s.x.tail<kNq>();
      const Eigen::Vector2d p = model::contact_point_position(m, q, o.index);
      const Eigen::Vector2d v = model::contact_point_velocity(m, q, qd, o.index);
      const model::Ground& g = m.ground;
      const double gap = p.x() * g.nx() + p.y() * g.ny();
      const double vn = v.x() * g.nx() + v.y() * g.ny();
      // the linear spring-damper law of the frozen contact mode (not clamped): a constraint
      // F ≥ 0 on it keeps the controller from relying on the ground pulling
      if (s.contact.mode[o.index] == model::ContactMode::kAir) return 0.0;
      return -m.contact.stiffness_y_N_per_m * gap - m.contact.damping_y_Ns_per_m * vn;
    }
    case Quantity::kCenterOfPressure: {
      // the normal forces of the foot's heel and ball (as kNormalForce), their moment about
      // the ankle along the ground's tangent, divided by their sum
      const int side = model::side_of_foot(o.index);
      const Eigen::Vector2d ankle = model::kinematics<double>(m.body, q).origin[o.index];
      const Eigen::Vector2d tangent(m.ground.tx(), m.ground.ty());
      double f_sum = 0.0, moment = 0.0;
      for (int point : {model::heel_of(side), model::ball_of(side)}) {
        ResolvedOutput f;
        f.quantity = Quantity::kNormalForce;
        f.index = point;
        const double fn = output_value(m, f, s);
        f_sum += fn;
        moment += fn * (model::contact_point_position(m, q, point) - ankle).dot(tangent);
      }
      return f_sum > 1e-9 ? moment / f_sum : 0.0;
    }
  }
  return 0.0;
}

void BipedPlant::outputs(const State& st, Eigen::Ref<Eigen::VectorXd> y) {
  const auto& s = static_cast<const BipedState&>(st).s;
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    y[static_cast<int>(i)] = output_value(model_, outputs_[i], s);
}

// The pinned points' springs and dampers in A (see set_linearize_pinned). Fixed-size: no
// allocation.
void BipedPlant::add_pinned_points(const plant::PlantState& s, Eigen::Ref<Eigen::MatrixXd> A_c) const {
  if (std::find(pinned_.begin(), pinned_.end(), true) == pinned_.end()) return;
  const model::VecQd q = s.x.head<kNq>();
  const model::MatQd M = model::mass_matrix(model_, q);
  const Eigen::LLT<model::MatQd> llt(M);
  const model::Ground& g = model_.ground;
  const Eigen::Vector2d t(g.tx(), g.ty()), n(g.nx(), g.ny());
  const model::ContactParams& k = model_.contact;
  const Eigen::Matrix2d K = k.stiffness_x_N_per_m * t * t.transpose() + k.stiffness_y_N_per_m * n * n.transpose();
  const Eigen::Matrix2d D = k.damping_x_Ns_per_m * t * t.transpose() + k.damping_y_Ns_per_m * n * n.transpose();
  for (int c = 0; c < model::kNumContacts; ++c) {
    if (!pinned_[c] || s.contact.mode[c] != model::ContactMode::kAir) continue;
    Eigen::Matrix<double, 2, kNq> J;
    for (int i = 0; i < kNq; ++i) J.col(i) = model::contact_point_velocity(model_, q, model::VecQd::Unit(i), c);
    A_c.block(kNq, 0, kNq, kNq) -= llt.solve(J.transpose() * K * J);
    A_c.block(kNq, kNq, kNq, kNq) -= llt.solve(J.transpose() * D * J);
  }
}

void BipedPlant::linearize(const State& st, const Eigen::Ref<const Eigen::VectorXd>& u,
                           Eigen::Ref<Eigen::MatrixXd> A_c, Eigen::Ref<Eigen::MatrixXd> B_c,
                           Eigen::Ref<Eigen::MatrixXd> C) {
  const auto& s = static_cast<const BipedState&>(st).s;
  const model::PlantInput in = plant_input(u);
  plant::Linearization lin;
  model::ContactState cs = s.contact;
  for (int c = 0; c < model::kNumContacts; ++c) {
    if (as_air_[c]) {
      cs.mode[c] = model::ContactMode::kAir;
    } else if (cs.mode[c] == model::ContactMode::kSlideForward || cs.mode[c] == model::ContactMode::kSlideBackward) {
      // a sliding point is linearized as sticking where it is: Coulomb friction tied to the
      // normal spring makes the frozen-slide linearization unstable (eigenvalues up to
      // ~200 /s measured), which the step responses over a horizon amplify by e^{λ P Δt}
      const Eigen::Vector2d p = model::contact_point_position(model_, s.x.head<kNq>(), c);
      cs.mode[c] = model::ContactMode::kStick;
      cs.anchor_x[c] = p.x();
      cs.anchor_y[c] = p.y();
    }
  }
  plant::linearize(model_, s.x, cs, in, lin);
  A_c = lin.A;
  add_pinned_points(s, A_c);
  for (std::size_t i = 0; i < actuated_.size(); ++i) B_c.col(static_cast<int>(i)) = lin.B.col(actuated_[i]);
  // output Jacobian
  plant::PlantState p = s;
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const ResolvedOutput& o = outputs_[i];
    auto row = C.row(static_cast<int>(i));
    row.setZero();
    // angles are linear in q, their rates the same rows in q̇ (x = (q, q̇))
    const bool rate = o.quantity == Quantity::kJointRate || o.quantity == Quantity::kSegmentRate;
    const int at = rate ? kNq : 0;
    if (o.quantity == Quantity::kJointFlexion || o.quantity == Quantity::kJointRate) {
      row[at + model::angle_coord(model::kJointDistal[o.index])] = o.sign * o.scale;
      row[at + model::angle_coord(model::kJointProximal[o.index])] = -o.sign * o.scale;
    } else if (o.quantity == Quantity::kSegmentAngle || o.quantity == Quantity::kSegmentRate) {
      row[at + model::angle_coord(o.index)] = o.sign * o.scale;
    } else {
      for (int k = 0; k < kNx; ++k) {
        const double h = 1e-6 * (1.0 + std::fabs(s.x[k]));
        p.x[k] = s.x[k] + h;
        const double yp = output_value(model_, o, p);
        p.x[k] = s.x[k] - h;
        const double ym = output_value(model_, o, p);
        p.x[k] = s.x[k];
        row[k] = (yp - ym) / (2.0 * h);
      }
    }
  }
}

bool BipedPlant::advance(State& st, const Eigen::Ref<const Eigen::VectorXd>& u, double dt_s) {
  auto& bs = static_cast<BipedState&>(st);
  if (bs.held) return true;  // stopped at a touch-down: the state, and so the outputs, stay
  auto& s = bs.s;
  const model::PlantInput in = plant_input(u);
  if (!any_until_touch_down_) return plant_.advance(s, in, dt_s).status == plant::AdvanceStatus::kOk;
  // Stop at the first touch-down of a masked point: advance event by event to the sample's end.
  const double t_end_s = s.t_s + dt_s;
  while (s.t_s < t_end_s) {
    events_.clear();
    if (plant_.advance(s, in, t_end_s - s.t_s, &events_, /*stop_at_event=*/true).status != plant::AdvanceStatus::kOk)
      return false;
    for (int i = 0; i < events_.count; ++i) {
      const plant::ContactEvent& e = events_.events[static_cast<std::size_t>(i)];
      if (until_touch_down_[static_cast<std::size_t>(e.point)] && e.from == model::ContactMode::kAir &&
          e.to != model::ContactMode::kAir) {
        bs.held = true;
        return true;
      }
    }
    if (events_.count == 0) break;  // reached the end without an event
  }
  return true;
}

void BipedPlant::copy_state(const State& src, State& dst) const {
  static_cast<BipedState&>(dst) = static_cast<const BipedState&>(src);
}

std::unique_ptr<control::ControlledPlant::State> BipedPlant::clone_state(const State& s) const {
  auto p = std::make_unique<BipedState>();
  *p = static_cast<const BipedState&>(s);
  return p;
}

}  // namespace biped::gait
