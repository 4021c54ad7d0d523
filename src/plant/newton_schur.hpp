#pragma once
// CVODE's Newton systems solved through their block structure (IntegratorSettings::
// linear_solver = kSchur). The state is x = (q, q̇) and ẋ = (q̇, q̈(q, q̇)), so the Jacobian
// is J = [0 I; A B] and CVODE's Newton matrix is
//
//   M = I − γJ = [ I     −γI    ]
//                [ −γA   I − γB ].
//
// With c = −γ (read from M itself: M(0, 9)), C = −γA and D = I − γB, the system
// M (x₁, x₂) = (b₁, b₂) is  x₁ + c x₂ = b₁,  C x₁ + D x₂ = b₂, hence
//
//   (D − c C) x₂ = b₂ − C b₁,    x₁ = b₁ − c x₂,
//
// one 9 × 9 partial-pivoting LU of the Schur complement S = D − cC = I − γB − γ²A instead of
// the 18 × 18 one: an eighth of the factorization's flops and a quarter of the solve's. It is
// the same linear algebra (exact in exact arithmetic); the solutions differ from an 18 × 18
// LU's by rounding. S is well conditioned where M is: for small γ it is close to I.
//
// The structure is checked bit for bit at every setup: the upper half of M must be exactly
// [I cI], as the analytic Jacobian (linearize.hpp) and CVODE's M = I − γJ make it. A matrix
// without it (CVODE's difference-quotient Jacobian) is factored whole (18 × 18 LU).
#include <Eigen/Core>

#include "model/small_dense.hpp"
#include "model/types.hpp"

namespace biped::plant {

class NewtonSchur {
 public:
  using Mat18 = Eigen::Matrix<double, model::kNx, model::kNx>;
  using Vec18 = Eigen::Matrix<double, model::kNx, 1>;

  // Factors M (column-major 18 × 18; a Map of CVODE's matrix is not copied). 0 on success,
  // else k + 1 for a zero pivot k (singular).
  int setup(const Eigen::Ref<const Mat18>& m);
  // x = M⁻¹ b; x and b may be the same vector.
  void solve(const double* b, double* x) const;
  // Whether the last setup used the block structure.
  bool structured() const { return structured_; }

 private:
  static constexpr int kN = model::kNq;
  bool structured_ = false;
  double c_ = 0.0;                          // −γ
  Eigen::Matrix<double, kN, kN> C_;         // the lower-left block −γA
  model::FixedPivotedLu<kN> schur_;         // of S = D − cC
  model::FixedPivotedLu<model::kNx> full_;  // of M, when it lacks the structure
};

}  // namespace biped::plant
