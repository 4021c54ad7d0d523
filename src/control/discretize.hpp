#pragma once
// Zero-order-hold discretization and unit step responses for the QDMC controller (Sect. 2.3,
// step 1 of the loop in DESIGN.md "The controller").
//
// Continuous linearization  ẋ = A_c x + B_c u,  y = C x  (nx states, nu inputs, ny outputs).
// With u held over a sample of length Δt (zero-order hold) the exact discrete system is
//
//     x(k+1) = Φ x(k) + Γ u(k),   Φ = e^{A_c Δt},   Γ = ∫₀^Δt e^{A_c s} ds · B_c,
//
// and both blocks come out of ONE exponential of the augmented (nx+nu)×(nx+nu) matrix
//
//     exp( [A_c  B_c; 0  0] · Δt ) = [Φ  Γ; 0  I],
//
// which needs no inverse of A_c (Van Loan 1978) — the biped's A_c is singular (floating base:
// a rigid horizontal translation of the whole body is a zero eigenvalue).
//
// Unit step responses (the coefficients a_i of Eqs. 2, 3b, for every input/output pair): the
// state after i samples of a unit step in input s from x = 0 is column s of W_i, with
//
//     W₁ = Γ,   W_{i+1} = Φ W_i + Γ,   S_i = C W_i   (ny×nu),   i = 1..P.
//
// Matrix exponential: scaling and squaring with a diagonal Padé approximant, N. J. Higham,
// "The scaling and squaring method for the matrix exponential revisited", SIAM J. Matrix Anal.
// Appl. 26 (2005) 1179–1193, Algorithm 2.3: degree m ∈ {3, 5, 7, 9, 13}, the smallest whose
// θ_m bounds ‖A‖₁; otherwise m = 13 after scaling A by 2^{−s}, s = ⌈log₂(‖A‖₁/θ₁₃)⌉. With
// these θ_m the backward error of r_m(2^{−s}A)^{2^s} is ≤ u = 2^{−53} in exact arithmetic
// (Higham's Table 2.3). It is the algorithm of Eigen's unsupported MatrixFunctions, which
// the tests use as the reference. Every buffer lives in the object: compute() never allocates
// (the Padé denominator is factored by an in-place LU with partial pivoting).
//
// Deviations from the paper: none (the paper does not say how it discretizes).
#include <Eigen/Core>

namespace biped::control {

// e^A for square A (n ≤ n_max) on preallocated buffers.  Not thread-safe: one per thread.
class MatrixExponential {
 public:
  explicit MatrixExponential(int n_max);

  // out = e^A.  A is n×n, n ≤ n_max; out must be n×n and may alias A.  Returns false (out
  // untouched) when n > n_max, A is not square, or A holds a NaN/Inf.  No allocation.
  bool compute(const Eigen::Ref<const Eigen::MatrixXd>& A, Eigen::Ref<Eigen::MatrixXd> out);

  int n_max() const { return n_max_; }
  int last_degree() const { return last_degree_; }        // Padé degree m of the last call
  int last_squarings() const { return last_squarings_; }  // s of the last call

 private:
  void pade(int m, int n);                 // U_, V_ from A_ (already scaled) for degree m
  bool solve_pade(int n);                  // X_ = (V − U)⁻¹ (V + U)
  int n_max_;
  int last_degree_ = 0, last_squarings_ = 0;
  Eigen::MatrixXd A_, A2_, A4_, A6_, U_, V_, T_, X_;  // n_max×n_max each
  Eigen::VectorXi piv_;                               // n_max
};

// Zero-order-hold discretization (Φ, Γ) of (A_c, B_c) over Δt, by one exponential of the
// augmented matrix (see the file comment).  Preallocated for nx ≤ nx_max, nu ≤ nu_max.
class ZohDiscretizer {
 public:
  ZohDiscretizer(int nx_max, int nu_max);

  // Phi (nx×nx) = e^{A_c Δt}, Gamma (nx×nu) = ∫₀^Δt e^{A_c s} ds B_c.  False when the
  // dimensions do not fit, dt_s ≤ 0 or not finite, or the data hold NaN/Inf.  No allocation.
  bool discretize(const Eigen::Ref<const Eigen::MatrixXd>& A_c,
                  const Eigen::Ref<const Eigen::MatrixXd>& B_c, double dt_s,
                  Eigen::Ref<Eigen::MatrixXd> Phi, Eigen::Ref<Eigen::MatrixXd> Gamma);

 private:
  int nx_max_, nu_max_;
  MatrixExponential expm_;
  Eigen::MatrixXd M_;  // (nx_max+nu_max)², augmented matrix, then its exponential
};

// Unit step responses S_i = C W_i, i = 1..P, by the recursion W₁ = Γ, W_{i+1} = Φ W_i + Γ.
// S is ny × (nu·P) with S_i in columns (i−1)·nu … i·nu − 1 (each S_i a contiguous ny×nu
// column-major block: the layout QdmcSolver reads).  W and W_next are nx×nu scratch.
// No allocation for nx + nu + ny below Eigen's small-product threshold or with noalias GEMMs
// whose blocking fits Eigen's stack limit (true for the biped's 18/6/4).
void step_responses(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                    const Eigen::Ref<const Eigen::MatrixXd>& Gamma,
                    const Eigen::Ref<const Eigen::MatrixXd>& C, int P,
                    Eigen::Ref<Eigen::MatrixXd> S, Eigen::Ref<Eigen::MatrixXd> W,
                    Eigen::Ref<Eigen::MatrixXd> W_next);

// The same with an output Jacobian per sample: S_i = C_i W_i, C_i the nx columns
// (i−1)·nx … i·nx − 1 of C_all (ny × nx·P; SuccessiveQdmc's output Jacobians along the free
// response).
void step_responses_varying_c(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                              const Eigen::Ref<const Eigen::MatrixXd>& Gamma,
                              const Eigen::Ref<const Eigen::MatrixXd>& C_all, int P,
                              Eigen::Ref<Eigen::MatrixXd> S, Eigen::Ref<Eigen::MatrixXd> W,
                              Eigen::Ref<Eigen::MatrixXd> W_next);

}  // namespace biped::control
