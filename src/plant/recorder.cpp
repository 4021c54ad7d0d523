#include "plant/recorder.hpp"

#include "plant/plant.hpp"

namespace biped::plant {

void Trajectory::reserve(std::size_t n) {
  time_s.reserve(n); q.reserve(n); qd.reserve(n); u_Nm.reserve(n); passive_moment_Nm.reserve(n);
  joint_moment_Nm.reserve(n); joint_angle_rad.reserve(n); grf_N.reserve(n); contact_mode.reserve(n);
  com_m.reserve(n); com_vel_m_per_s.reserve(n);
}

void Trajectory::record(const model::Model& m, const PlantState& s, const model::PlantInput& in) {
  const auto terms = evaluate_terms(m, s, in);
  const model::VecQd qv = s.x.head<model::kNq>();
  const model::VecQd qdv = s.x.tail<model::kNq>();
  time_s.push_back(s.t_s);
  std::array<double, model::kNq> a{}, b{};
  for (int i = 0; i < model::kNq; ++i) { a[i] = qv[i]; b[i] = qdv[i]; }
  q.push_back(a);
  qd.push_back(b);
  std::array<double, model::kNumJoints> u{}, p{}, net{}, th{};
  for (int j = 0; j < model::kNumJoints; ++j) {
    u[j] = m.joints[j].actuated ? in.torque_Nm[j] : 0.0;
    p[j] = terms.passive_moment_Nm[j];
    net[j] = u[j] + p[j];
    th[j] = model::joint_angle(qv, j);
  }
  u_Nm.push_back(u);
  passive_moment_Nm.push_back(p);
  joint_moment_Nm.push_back(net);
  joint_angle_rad.push_back(th);
  std::array<double, 2 * model::kNumContacts> f{};
  std::array<std::uint8_t, model::kNumContacts> md{};
  for (int c = 0; c < model::kNumContacts; ++c) {
    const bool on = s.contact.mode[c] != model::ContactMode::kAir;
    f[2 * c] = on ? terms.contact[c].fx : 0.0;
    f[2 * c + 1] = on ? terms.contact[c].fy : 0.0;
    md[c] = static_cast<std::uint8_t>(s.contact.mode[c]);
  }
  grf_N.push_back(f);
  contact_mode.push_back(md);
  const Eigen::Vector2d c = model::com_position(m, qv);
  const Eigen::Vector2d cv = model::com_velocity(m, qv, qdv);
  com_m.push_back({c.x(), c.y()});
  com_vel_m_per_s.push_back({cv.x(), cv.y()});
}

void Trajectory::add_events(const EventBuffer& b) {
  for (int i = 0; i < b.count; ++i) events.push_back(b.events[i]);
}

}  // namespace biped::plant
