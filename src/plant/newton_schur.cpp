// NewtonSchur: see newton_schur.hpp for the equations.
#include "plant/newton_schur.hpp"

namespace biped::plant {

namespace {
// Is the upper half of m exactly [I cI]? Sets c.
bool has_newton_structure(const Eigen::Ref<const NewtonSchur::Mat18>& m, double& c) {
  constexpr int n = model::kNq;
  c = m(0, n);
  for (int col = 0; col < model::kNx; ++col) {
    for (int row = 0; row < n; ++row) {
      const double want = col < n ? (row == col ? 1.0 : 0.0) : (row == col - n ? c : 0.0);
      if (m(row, col) != want) return false;
    }
  }
  return true;
}
}  // namespace

int NewtonSchur::setup(const Eigen::Ref<const Mat18>& m) {
  structured_ = has_newton_structure(m, c_);
  if (!structured_) return full_.compute(m);
  C_ = m.bottomLeftCorner<kN, kN>();
  return schur_.compute(m.bottomRightCorner<kN, kN>() - c_ * C_);
}

void NewtonSchur::solve(const double* b, double* x) const {
  const Eigen::Map<const Vec18> bv(b);
  if (!structured_) {
    Vec18 y = bv;
    full_.solve_in_place(y);
    Eigen::Map<Vec18> xv(x);
    xv = y;
    return;
  }
  const Eigen::Matrix<double, kN, 1> b1 = bv.head<kN>();
  Eigen::Matrix<double, kN, 1> x2 = bv.tail<kN>() - C_ * b1;
  schur_.solve_in_place(x2);
  Eigen::Map<Vec18> xv(x);
  xv.head<kN>() = b1 - c_ * x2;
  xv.tail<kN>() = x2;
}

}  // namespace biped::plant
