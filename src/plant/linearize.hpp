#pragma once
// Linearization of the biped's continuous dynamics for the controller (Sect. 2.3, step 1 of
// the QDMC loop in DESIGN.md): at a state x = (q, q̇), with the contact modes and stick
// anchors frozen (model::ContactState) and the joint torques u held,
//
//   ẋ = F(x, u) = ( q̇ , q̈(q, q̇, u) ),   q̈ = M(q)⁻¹ f(q, q̇, u)            (dynamics.hpp, Eq. 1)
//   A_c = ∂F/∂x  (18 × 18) = [ 0  I ; ∂q̈/∂q  ∂q̈/∂q̇ ],   B_c = ∂F/∂u  (18 × 6) = [ 0 ; M⁻¹ S ]
//
// S (9 × 6) maps joint torques to generalized forces: column j is +1 on φ_distal(j) and −1 on
// φ_proximal(j) (types.hpp), and is zero for a passive joint (JointParams::actuated = false),
// so a passive joint's column of B_c is exactly zero.
//
// `linearize` is exact to rounding: forward-mode automatic differentiation of the templated
// model::mass_and_forces<T> over the 18 state directions (Eigen::AutoDiffScalar with a
// fixed-size derivative vector: no heap), then the derivative of the solve in closed form,
//   ∂q̈/∂x_k = M⁻¹ ( ∂f/∂x_k − (∂M/∂x_k) q̈ ),
// with the one Cholesky factor of M(q) reused for q̈, all 18 directions and B_c. (AD through
// the templated Cholesky of forward_dynamics<T> gives the same numbers to rounding — the
// tests check that — but costs more.) B_c needs no AD: f is affine in u with slope S.
// No heap allocation: everything is fixed-size.
//
// `linearize_fd` is the reference: central finite differences of model::forward_dynamics,
// with the step of each variable chosen and justified in linearize.cpp.
//
// Where F is not differentiable the Jacobians are one-sided limits of whichever branch the
// state is on: the normal-force clamp F_n = max(0, ·) (contact.hpp) and the C¹ corners of the
// joint stops (joints.hpp, second derivative jumps there). Frozen modes mean that a point in
// stick is linearized as a two-sided spring even where its normal force would clamp.
#include <Eigen/Core>

#include "model/model.hpp"
#include "model/types.hpp"

namespace biped::plant {

struct Linearization {
  Eigen::Matrix<double, model::kNx, model::kNx> A;         // A_c = ∂F/∂x, x = (q, q̇)
  Eigen::Matrix<double, model::kNx, model::kNumJoints> B;  // B_c = ∂F/∂u, u = joint torques (N m)
  Eigen::Matrix<double, model::kNx, 1> f;                  // F(x, u) = (q̇, q̈) at the point
};

// Exact Jacobians by forward-mode AD (see above). No heap allocation.
void linearize(const model::Model& model, const Eigen::Matrix<double, model::kNx, 1>& x,
               const model::ContactState& contact, const model::PlantInput& input,
               Linearization& out);

// A_c = ∂F/∂x alone, as `linearize` computes it (no B_c, no F): the Jacobian the plant hands
// CVODE (IntegratorSettings::jacobian = kAnalytic, plant.hpp). No heap allocation.
void state_jacobian(const model::Model& model, const Eigen::Matrix<double, model::kNx, 1>& x,
                    const model::ContactState& contact, const model::PlantInput& input,
                    Eigen::Matrix<double, model::kNx, model::kNx>& A);

// Central finite differences of model::forward_dynamics (reference; 2·(18 + 6) evaluations).
void linearize_fd(const model::Model& model, const Eigen::Matrix<double, model::kNx, 1>& x,
                  const model::ContactState& contact, const model::PlantInput& input,
                  Linearization& out);

}  // namespace biped::plant
