#pragma once
// The plant's state: continuous (q, q̇) and discrete (contact modes and stick anchors).
// A plain value: copying it is how the controller predicts on a copy.
#include <Eigen/Core>
#include <array>

#include "model/model.hpp"

namespace biped::plant {

using StateVector = Eigen::Matrix<double, model::kNx, 1>;  // x = (q, q̇)

struct PlantState {
  double t_s = 0.0;                 // simulated time
  StateVector x = StateVector::Zero();  // (q, q̇): q as in model/types.hpp, q̇ its rate
  model::ContactState contact;      // mode and stick anchor of heel_r, ball_r, heel_l, ball_l

  auto q() const { return x.head<model::kNq>(); }
  auto qd() const { return x.tail<model::kNq>(); }
};

// Builds a state from q and q̇ and sets each contact point's mode from the geometry:
// penetrating points stick where they are (anchor = current position), the others are in air.
PlantState make_state(const model::Model& m, const model::VecQd& q, const model::VecQd& qd, double t_s = 0.0);

// One mode switch of one contact point.
struct ContactEvent {
  double t_s = 0.0;
  int point = 0;  // model::ContactPoint
  model::ContactMode from = model::ContactMode::kAir;
  model::ContactMode to = model::ContactMode::kAir;
};

// Fixed-capacity event list (no allocation on the hot path). Events past the capacity are
// counted in `dropped`.
struct EventBuffer {
  static constexpr int kCapacity = 64;
  std::array<ContactEvent, kCapacity> events{};
  int count = 0;
  int dropped = 0;
  void clear() { count = 0; dropped = 0; }
  void push(const ContactEvent& e) {
    if (count < kCapacity) events[count++] = e; else ++dropped;
  }
};

}  // namespace biped::plant
