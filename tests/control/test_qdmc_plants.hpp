#pragma once
// Plants for the QDMC tests (ControlledPlant implementations):
//
//  LinearPlant          ẋ = A x + B u, y = C x.  advance() is exact (zero-order hold through
//                       Eigen's MatrixFunctions exp, independent of control/discretize), so
//                       the controller's model is exact.  Allocation-free after the first
//                       advance with a given dt.
//  DoublePendulumPlant  two point masses on massless rods hanging from a fixed pivot, joint
//                       torques τ₁ (pivot → link 1) and τ₂ (link 1 → link 2), viscous joint
//                       damping, gravity.  Absolute angles θ₁, θ₂ from the downward vertical:
//                          M(θ) θ̈ = Q(τ) − c(θ, θ̇) − g(θ) − damping
//                          M = [(m₁+m₂) l₁²,  m₂ l₁ l₂ cos(θ₁−θ₂);  ·,  m₂ l₂²]
//                          c = m₂ l₁ l₂ sin(θ₁−θ₂) [θ̇₂²; −θ̇₁²],  g = g₀ [(m₁+m₂) l₁ sin θ₁; m₂ l₂ sin θ₂]
//                          Q = [τ₁ − τ₂; τ₂]  (virtual work τ₁ δθ₁ + τ₂ (δθ₂ − δθ₁))
//                       RK4 with a fixed internal step; outputs: the tip's x position (m),
//                       the elbow angle θ₂ − θ₁ (rad).  Jacobians by central differences.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <string>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/controlled_plant.hpp"

namespace biped::control::testing {

class LinearPlant : public ControlledPlant {
 public:
  struct LinState : State {
    Eigen::VectorXd x;
  };

  LinearPlant(Eigen::MatrixXd A, Eigen::MatrixXd B, Eigen::MatrixXd C)
      : A_(std::move(A)), B_(std::move(B)), C_(std::move(C)),
        Phi_(A_.rows(), A_.rows()), Gamma_(A_.rows(), B_.cols()), tmp_(A_.rows()) {}

  int num_states() const override { return static_cast<int>(A_.rows()); }
  int num_inputs() const override { return static_cast<int>(B_.cols()); }
  int num_outputs() const override { return static_cast<int>(C_.rows()); }

  std::unique_ptr<LinState> make_state(const Eigen::VectorXd& x0) const {
    auto s = std::make_unique<LinState>();
    s->x = x0;
    return s;
  }

  void linearize(const State&, const Eigen::Ref<const Eigen::VectorXd>&,
                 Eigen::Ref<Eigen::MatrixXd> A_c, Eigen::Ref<Eigen::MatrixXd> B_c,
                 Eigen::Ref<Eigen::MatrixXd> C) override {
    A_c = A_;
    B_c = B_;
    C = C_;
  }
  void outputs(const State& s, Eigen::Ref<Eigen::VectorXd> y) override {
    y.noalias() = C_ * static_cast<const LinState&>(s).x;
  }
  bool advance(State& s, const Eigen::Ref<const Eigen::VectorXd>& u, double dt_s) override {
    if (dt_s != dt_) set_dt(dt_s);  // allocates (once per dt)
    auto& x = static_cast<LinState&>(s).x;
    tmp_.noalias() = Phi_ * x;
    tmp_.noalias() += Gamma_ * u;
    x = tmp_;
    ++advances;
    return fail_after < 0 || advances <= fail_after;
  }
  void copy_state(const State& src, State& dst) const override {
    static_cast<LinState&>(dst).x = static_cast<const LinState&>(src).x;
  }
  std::unique_ptr<State> clone_state(const State& s) const override {
    auto c = std::make_unique<LinState>();
    c->x = static_cast<const LinState&>(s).x;
    return c;
  }
  const std::string& last_error() const override { return error_; }

  long advances = 0;    // count of advance() calls
  long fail_after = -1; // advance() returns false after this many calls (< 0: never)

 private:
  void set_dt(double dt) {
    const int nx = num_states(), nu = num_inputs();
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(nx + nu, nx + nu);
    M.topLeftCorner(nx, nx) = A_ * dt;
    M.topRightCorner(nx, nu) = B_ * dt;
    const Eigen::MatrixXd E = M.exp();
    Phi_ = E.topLeftCorner(nx, nx);
    Gamma_ = E.topRightCorner(nx, nu);
    dt_ = dt;
  }
  Eigen::MatrixXd A_, B_, C_, Phi_, Gamma_;
  Eigen::VectorXd tmp_;
  double dt_ = -1.0;
  std::string error_ = "LinearPlant: injected failure";
};

class DoublePendulumPlant : public ControlledPlant {
 public:
  using Vec4 = Eigen::Matrix<double, 4, 1>;
  using Vec2 = Eigen::Matrix<double, 2, 1>;
  struct PState : State {
    Vec4 x = Vec4::Zero();  // θ₁, θ₂, θ̇₁, θ̇₂
  };

  double m1 = 1.0, m2 = 1.0;   // kg
  double l1 = 0.5, l2 = 0.5;   // m
  double g0 = 9.81;            // m/s²
  double damping = 0.1;        // N m s/rad at each joint
  double max_step_s = 2e-3;    // RK4 step

  int num_states() const override { return 4; }
  int num_inputs() const override { return 2; }
  int num_outputs() const override { return 2; }

  Vec4 f(const Vec4& x, const Vec2& tau) const {
    const double t1 = x(0), t2 = x(1), w1 = x(2), w2 = x(3);
    const double s12 = std::sin(t1 - t2), c12 = std::cos(t1 - t2);
    Eigen::Matrix2d M;
    M << (m1 + m2) * l1 * l1, m2 * l1 * l2 * c12, m2 * l1 * l2 * c12, m2 * l2 * l2;
    const double we = w2 - w1;  // elbow rate
    Vec2 rhs;
    rhs(0) = tau(0) - tau(1) - m2 * l1 * l2 * s12 * w2 * w2 - g0 * (m1 + m2) * l1 * std::sin(t1) -
             damping * w1 + damping * we;
    rhs(1) = tau(1) + m2 * l1 * l2 * s12 * w1 * w1 - g0 * m2 * l2 * std::sin(t2) - damping * we;
    const Vec2 acc = M.inverse() * rhs;
    Vec4 dx;
    dx << w1, w2, acc(0), acc(1);
    return dx;
  }
  Vec2 y_of(const Vec4& x) const {
    return Vec2(l1 * std::sin(x(0)) + l2 * std::sin(x(1)), x(1) - x(0));
  }

  void linearize(const State& s, const Eigen::Ref<const Eigen::VectorXd>& u,
                 Eigen::Ref<Eigen::MatrixXd> A_c, Eigen::Ref<Eigen::MatrixXd> B_c,
                 Eigen::Ref<Eigen::MatrixXd> C) override {
    // central differences; h = 1e-6 balances truncation O(h²·f''') and rounding O(ε/h)
    const Vec4 x = static_cast<const PState&>(s).x;
    const Vec2 tau = u;
    const double h = 1e-6;
    for (int k = 0; k < 4; ++k) {
      Vec4 xp = x, xm = x;
      xp(k) += h;
      xm(k) -= h;
      A_c.col(k) = (f(xp, tau) - f(xm, tau)) / (2 * h);
      C.col(k) = (y_of(xp) - y_of(xm)) / (2 * h);
    }
    for (int k = 0; k < 2; ++k) {
      Vec2 tp = tau, tm = tau;
      tp(k) += h;
      tm(k) -= h;
      B_c.col(k) = (f(x, tp) - f(x, tm)) / (2 * h);
    }
  }
  void outputs(const State& s, Eigen::Ref<Eigen::VectorXd> y) override {
    y = y_of(static_cast<const PState&>(s).x);
  }
  bool advance(State& s, const Eigen::Ref<const Eigen::VectorXd>& u, double dt_s) override {
    Vec4& x = static_cast<PState&>(s).x;
    const Vec2 tau = u;
    const int n = static_cast<int>(std::ceil(dt_s / max_step_s - 1e-9));
    const double h = dt_s / n;
    for (int i = 0; i < n; ++i) {
      const Vec4 k1 = f(x, tau);
      const Vec4 k2 = f(x + 0.5 * h * k1, tau);
      const Vec4 k3 = f(x + 0.5 * h * k2, tau);
      const Vec4 k4 = f(x + h * k3, tau);
      x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x.allFinite();
  }
  void copy_state(const State& src, State& dst) const override {
    static_cast<PState&>(dst).x = static_cast<const PState&>(src).x;
  }
  std::unique_ptr<State> clone_state(const State& s) const override {
    auto c = std::make_unique<PState>();
    c->x = static_cast<const PState&>(s).x;
    return c;
  }
  const std::string& last_error() const override { return error_; }

 private:
  std::string error_ = "DoublePendulumPlant: non-finite state";
};

// mass–spring–damper: m = 1 kg, k = 4 N/m, c = 1 N s/m; y = position (m), u = force (N)
inline LinearPlant spring_mass() {
  Eigen::MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, -4, -1;
  B << 0, 1;
  C << 1, 0;
  return LinearPlant(A, B, C);
}

// two coupled masses, two forces (u₁ also pushes mass 2), y = both positions
inline LinearPlant coupled_masses() {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(4, 4), B = Eigen::MatrixXd::Zero(4, 2), C = Eigen::MatrixXd::Zero(2, 4);
  A(0, 2) = A(1, 3) = 1;
  A(2, 0) = -2;
  A(2, 1) = 1;
  A(3, 0) = 1;
  A(3, 1) = -2;
  A(2, 2) = A(3, 3) = -0.5;
  B(2, 0) = 1;
  B(3, 1) = 1;
  B(3, 0) = 0.5;
  C(0, 0) = C(1, 1) = 1;
  return LinearPlant(A, B, C);
}

}  // namespace biped::control::testing
