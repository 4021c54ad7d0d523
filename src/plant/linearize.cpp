// Linearization of ẋ = F(x, u) (see linearize.hpp for the equations).
#include "plant/linearize.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <unsupported/Eigen/AutoDiff>

#include "model/dynamics.hpp"

namespace biped::plant {

namespace {

using model::kNq;
using model::kNx;
using model::kNumJoints;
using XVec = Eigen::Matrix<double, kNx, 1>;
// Forward-mode AD scalar over the 18 state directions; the derivative vector is fixed-size,
// so every AD value lives on the stack.
using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx, 1>>;

// S: generalized force of unit joint torques, exactly as mass_and_forces applies them
// (+u_j on φ_distal, −u_j on φ_proximal, nothing for a passive joint).
Eigen::Matrix<double, kNq, kNumJoints> torque_map(const model::Model& m) {
  Eigen::Matrix<double, kNq, kNumJoints> S = Eigen::Matrix<double, kNq, kNumJoints>::Zero();
  for (int j = 0; j < kNumJoints; ++j) {
    if (!m.joints[j].actuated) continue;
    S(model::angle_coord(model::kJointDistal[j]), j) = 1.0;
    S(model::angle_coord(model::kJointProximal[j]), j) = -1.0;
  }
  return S;
}

// F(x, u) = (q̇, q̈) in double.
XVec rhs(const model::Model& m, const XVec& x, const model::ContactState& cs,
         const model::PlantInput& in) {
  const model::VecQd q = x.head<kNq>();
  const model::VecQd qd = x.tail<kNq>();
  XVec F;
  F.head<kNq>() = qd;
  F.tail<kNq>() = model::forward_dynamics(m, q, qd, cs, in);
  return F;
}

}  // namespace

namespace {

// The state Jacobian A = ∂F/∂x by AD of mass_and_forces (linearize.hpp); returns the Cholesky
// factor of M(q) and writes q̈ for the callers that need them.
model::FixedCholesky<kNq> state_jacobian_ad(const model::Model& m, const XVec& x, const model::ContactState& cs,
                                            const model::PlantInput& in,
                                            Eigen::Matrix<double, kNx, kNx>& A, model::VecQd& qdd) {
  // seed: q_i and q̇_i carry unit derivatives in directions i and 9 + i
  model::VecQ<AD> q, qd;
  for (int i = 0; i < kNq; ++i) {
    q[i] = AD(x[i], kNx, i);
    qd[i] = AD(x[kNq + i], kNx, kNq + i);
  }
  // M(q), f(q, q̇, u) and their derivatives along all 18 directions
  model::MatQ<AD> M;
  model::VecQ<AD> f;
  model::mass_and_forces(m, q, qd, cs, in, M, f);

  // values: one Cholesky factor, q̈ = M⁻¹ f
  model::MatQd Mv;
  model::VecQd fv;
  for (int r = 0; r < kNq; ++r) {
    fv[r] = f[r].value();
    for (int c = 0; c < kNq; ++c) Mv(r, c) = M(r, c).value();
  }
  const model::FixedCholesky<kNq> llt(Mv);
  qdd = llt.solve(fv);

  // ∂q̈/∂x = M⁻¹ (∂f/∂x − (∂M/∂x) q̈): G(r, k) = ∂f_r/∂x_k − Σ_c ∂M_rc/∂x_k q̈_c
  Eigen::Matrix<double, kNq, kNx> G;
  for (int r = 0; r < kNq; ++r) {
    XVec g = f[r].derivatives();
    for (int c = 0; c < kNq; ++c) g.noalias() -= qdd[c] * M(r, c).derivatives();
    G.row(r) = g.transpose();
  }

  A.topLeftCorner<kNq, kNq>().setZero();
  A.topRightCorner<kNq, kNq>().setIdentity();
  A.bottomRows<kNq>() = llt.solve(G);
  return llt;
}

}  // namespace

void linearize(const model::Model& m, const XVec& x, const model::ContactState& cs,
               const model::PlantInput& in, Linearization& out) {
  model::VecQd qdd;
  const model::FixedCholesky<kNq> llt = state_jacobian_ad(m, x, cs, in, out.A, qdd);
  out.B.setZero();
  out.B.bottomRows<kNq>() = llt.solve(torque_map(m));
  out.f.head<kNq>() = x.tail<kNq>();
  out.f.tail<kNq>() = qdd;
}

void state_jacobian(const model::Model& m, const XVec& x, const model::ContactState& cs,
                    const model::PlantInput& in, Eigen::Matrix<double, kNx, kNx>& A) {
  model::VecQd qdd;
  state_jacobian_ad(m, x, cs, in, A, qdd);
}

void linearize_fd(const model::Model& m, const XVec& x, const model::ContactState& cs,
                  const model::PlantInput& in, Linearization& out) {
  // Steps. A central difference has truncation error h²|F'''|/6 and rounding error
  // ≈ ε|F|/h (ε = 2.2e-16).
  //  * q (m, rad; the body's lengths and angles are of order 1): h = ε^(1/3)·max(1, |x_i|)
  //    ≈ 6e-6 balances the two, leaving an error of order ε^(2/3) ≈ 4e-11 relative to F's
  //    scale.
  //  * q̇: F is at most quadratic in q̇ (centripetal terms; damping is linear), so the
  //    central difference has no truncation error and only rounding limits it; h = 1e-4
  //    (m/s, rad/s) keeps rounding ~2e-12·|F| and the normal-force change D_gy·h ≈ 1 N
  //    small, so a perturbation does not cross the F_n = 0 clamp unless F_n is within 1 N.
  //  * u: F is affine in u (slope M⁻¹S), so any step is exact to rounding: h = 1 N m.
  const double h_q = std::cbrt(std::numeric_limits<double>::epsilon());
  const double h_qd = 1e-4;
  const double h_u = 1.0;

  const XVec F0 = rhs(m, x, cs, in);
  for (int k = 0; k < kNx; ++k) {
    const double h = (k < kNq ? h_q : h_qd) * std::fmax(1.0, std::fabs(x[k]));
    XVec xp = x, xm = x;
    xp[k] += h;
    xm[k] -= h;
    out.A.col(k) = (rhs(m, xp, cs, in) - rhs(m, xm, cs, in)) / (xp[k] - xm[k]);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    model::PlantInput ip = in, im = in;
    ip.torque_Nm[j] += h_u;
    im.torque_Nm[j] -= h_u;
    out.B.col(j) = (rhs(m, x, cs, ip) - rhs(m, x, cs, im)) / (ip.torque_Nm[j] - im.torque_Nm[j]);
  }
  out.f = F0;
}

}  // namespace biped::plant
