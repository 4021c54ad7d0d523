// Dense, strictly convex quadratic programming: a dual active-set solver of the
// Goldfarb–Idnani family, written for the QDMC controller's per-step QP.
//
// Problem
// -------
//     minimize    ½ xᵀ H x − gᵀ x
//     subject to  C x ≥ c          (m general inequalities, one per row of C)
//                 lb ≤ x ≤ ub      (simple bounds; entries may be ±infinity)
//
// H (n×n) must be symmetric positive definite; only its upper triangle is read by the
// factorization (the KKT check uses H as given).  A row with c_i = −∞ is ignored;
// lb_i = −∞ / ub_i = +∞ means that bound is absent.  C may have 0 rows (any number of
// columns is then accepted).  Multipliers follow the Lagrangian
//     L = ½xᵀHx − gᵀx − λᵀ(Cx − c) − μ_lᵀ(x − lb) − μ_uᵀ(ub − x),
// so at the solution  H x − g − Cᵀλ − μ_l + μ_u = 0  with λ, μ_l, μ_u ≥ 0.
//
// Method
// ------
// D. Goldfarb and A. Idnani, "A numerically stable dual method for solving strictly
// convex quadratic programs", Mathematical Programming 27 (1983) 1–33.  The method
// starts at the unconstrained minimum x = H⁻¹g and keeps a dual-feasible pair (x, active
// set A with multipliers ≥ 0, x optimal for A held as equalities).  Each iteration picks
// the most violated constraint p (slack scaled by ‖row‖), steps along the primal
// direction z = J₂J₂ᵀn_p and the dual direction r = R⁻¹J₁ᵀn_p; a full step adds p to A, a
// partial step drops the active constraint whose multiplier reaches 0 first.  If n_p is
// linearly dependent on A (z = 0) and no multiplier can be decreased, the problem is
// infeasible.  The dual objective increases monotonically, so no active set repeats.
//
// Factorization kept: H = UᵀU (U = Lᵀ upper triangular), J = U⁻¹Q = L⁻ᵀQ with Q
// orthogonal, and R (q×q upper triangular) such that JᵀN_A = [R; 0], where N_A holds the
// q active normals.  Adding/dropping a constraint updates J and R with Givens rotations in
// O(n²).  Simple bounds are constraints with unit normals ±e_i: their J-projection is a
// row of J (O(n) instead of O(n²)), their slacks cost O(1), and no bound row is ever
// materialized.  Every buffer lives in the workspace: solve() never allocates.
//
// Factorization reuse: when QpSettings::reuse_factorization is set and H is bit-for-bit
// equal to the H of the previous solve on this workspace (same n), U⁻¹ is reused and the
// O(n³) part is skipped (MPC re-solves with a constant Hessian).
//
// Warm start: solve(..., warm_start = true) on a problem with the same n and m takes the
// previous active set, re-adds its constraints in order to the factorization (skipping
// absent or linearly dependent ones), computes the equality-constrained minimizer and
// its multipliers, drops the most negative multiplier until all are ≥ 0, and then runs
// the dual method from that dual-feasible start.  The answer is the same as a cold solve.
//
// Statuses (a result, never an exception; the library never prints or exits)
//   Solved            no constraint violated by more than feasibility_tol (see below)
//   Infeasible        a violated constraint is dependent on the active set and no
//                     multiplier can be reduced (Goldfarb–Idnani's infeasibility test), or
//                     lb_i > ub_i, lb_i = +∞, ub_i = −∞, c_i = +∞
//   IterationLimit    max_iterations dual steps taken (x is then dual feasible but may
//                     violate constraints)
//   NumericalFailure  NaN in the data, or H not (numerically) positive definite: a
//                     Cholesky pivot ≤ n·ε·max_i H_ii
//   InvalidInput      inconsistent dimensions, or n > n_max / m > m_max of the workspace
//
// Tolerances
//   Termination: general row i is violated when (Cx − c)_i < −feasibility_tol·(‖C_i‖₂ + |c_i|);
//   a bound when (x − lb)_i < −feasibility_tol·(1 + |lb_i|) (likewise for ub).
//   Linear dependence: n_p is dependent on A when ‖J₂ᵀn_p‖ ≤ dependence_tol·‖Jᵀn_p‖ (the
//   sine of the angle between n_p and span(N_A) in the H⁻¹ metric), or when q = n.
//   KKT check (check_kkt, on every answer), all in the ∞-norm, with
//       S = 1 + max(‖Hx‖, ‖g‖, ‖Cᵀλ‖, ‖μ_l‖, ‖μ_u‖)
//       P = 1 + max(‖x‖, ‖Cx‖, max finite |c_i|, |lb_i|, |ub_i|)
//       D = 1 + max(‖λ‖, ‖μ_l‖, ‖μ_u‖)
//     stationarity          = ‖Hx − g − Cᵀλ − μ_l + μ_u‖ / S
//     primal_infeasibility  = max(c − Cx, lb − x, x − ub, 0) / P
//     dual_infeasibility    = max(−λ, −μ_l, −μ_u, 0) / D
//     complementarity       = max_i(mult_i · |slack_i|) / (P·D)
//   kkt_ok = (status == Solved) and all four ≤ kkt_tol.
//
// Complexity
//   Cholesky and U⁻¹: n³/3 + n³/6 flops per solve (skipped when reused).  Per dual step:
//   slack scan O(mn) (one gemv with C) + O(n); step directions O(n²) for a general row,
//   O(n(n−q)) + O(n) for a bound; Givens update O(n(n−q)) to add, O(n(q−k)) to drop the
//   k-th of q.  Typically #steps ≈ #active constraints (+ a few drops); a warm start with
//   an unchanged active set costs q factor updates and O(1) dual steps.  KKT check: O(n² + mn).
//   Memory: four n_max×n_max matrices and O(m_max + n_max) vectors.
#pragma once

#include <Eigen/Dense>
#include <limits>

namespace biped::control {

enum class QpStatus { Solved, Infeasible, IterationLimit, NumericalFailure, InvalidInput };

// Stable lower-case name ("solved", "infeasible", "iteration_limit", "numerical_failure",
// "invalid_input").
const char* to_string(QpStatus status);

struct QpSettings {
  int max_iterations = 1000;     // cap on dual steps (adds + drops) per solve
  double feasibility_tol = 1e-9; // relative violation accepted at termination (see header)
  double kkt_tol = 1e-6;         // bound on each scaled KKT residual for kkt_ok
  bool check_kkt = true;         // compute the KKT residuals of the answer
  double dependence_tol = 1e-10; // linear-dependence threshold (see header)
  bool reuse_factorization = true;  // reuse U⁻¹ when H is identical to the previous solve's
};

struct QpResult {
  QpStatus status = QpStatus::InvalidInput;
  int iterations = 0;         // dual steps taken by the method (full + partial steps)
  int active_count = 0;       // size of the final active set
  int warm_start_active = 0;  // constraints taken over from the previous active set
  bool factorization_reused = false;
  // Condition of H as (‖U‖_F ‖U⁻¹‖_F)² from its Cholesky factor H = UᵀU: between cond₂(H) and
  // n² cond₂(H); +∞ when the factorization finds H numerically singular (a pivot ≤ n·ε·max H_ii:
  // NumericalFailure), NaN when H was not factorized. The solution's relative error from rounding
  // grows with cond₂(H)·ε, ε = 2.2e-16: near 1e12 and above, digits of x are rounding.
  double condition_estimate = std::numeric_limits<double>::quiet_NaN();
  double objective = std::numeric_limits<double>::quiet_NaN();  // ½xᵀHx − gᵀx
  // Scaled KKT residuals of the returned point (NaN when not computed).
  double stationarity = std::numeric_limits<double>::quiet_NaN();
  double primal_infeasibility = std::numeric_limits<double>::quiet_NaN();
  double dual_infeasibility = std::numeric_limits<double>::quiet_NaN();
  double complementarity = std::numeric_limits<double>::quiet_NaN();
  bool kkt_ok = false;
};

enum class QpConstraintKind { General, LowerBound, UpperBound };
struct QpConstraintId {
  QpConstraintKind kind;
  int index;  // row of C, or variable index for a bound
};

// All memory is allocated in the constructor for the largest problem (n ≤ n_max,
// m ≤ m_max); solve() never allocates.  Not thread-safe: one workspace per thread.
class QpWorkspace {
 public:
  QpWorkspace(int n_max, int m_max);

  QpResult solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                 const Eigen::Ref<const Eigen::VectorXd>& g,
                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                 const Eigen::Ref<const Eigen::VectorXd>& c,
                 const Eigen::Ref<const Eigen::VectorXd>& lb,
                 const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& settings = {},
                 bool warm_start = false);
  // The same QP with the factor of H given: U upper triangular (n×n, only its upper triangle is
  // read) with UᵀU = H, e.g. the R of a QR of a stacked least-squares matrix M (H = MᵀM), which
  // is accurate to cond₂(M)·ε = √cond₂(H)·ε where a Cholesky of the formed H is accurate to
  // cond₂(H)·ε. x0 is the unconstrained minimizer H⁻¹g from the same data (R⁻¹ Qᵀe for
  // H = MᵀM, g = Mᵀe: forming g and solving Hx = g would cost the accuracy again); the dual
  // method starts from it. H and g are still used for a warm start, the KKT check and the objective.
  QpResult solve_with_factor(const Eigen::Ref<const Eigen::MatrixXd>& U,
                             const Eigen::Ref<const Eigen::VectorXd>& x0,
                             const Eigen::Ref<const Eigen::MatrixXd>& H,
                             const Eigen::Ref<const Eigen::VectorXd>& g,
                             const Eigen::Ref<const Eigen::MatrixXd>& C,
                             const Eigen::Ref<const Eigen::VectorXd>& c,
                             const Eigen::Ref<const Eigen::VectorXd>& lb,
                             const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& settings = {},
                             bool warm_start = false);

  int n_max() const { return n_max_; }
  int m_max() const { return m_max_; }
  int n() const { return n_; }  // dimensions of the last solve
  int m() const { return m_; }

  // Solution of the last solve (the last iterate when it did not end Solved).
  Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> lambda() const { return lambda_.head(m_); }    // m, ≥ 0
  Eigen::Ref<const Eigen::VectorXd> mu_lower() const { return mu_lower_.head(n_); }  // n, ≥ 0
  Eigen::Ref<const Eigen::VectorXd> mu_upper() const { return mu_upper_.head(n_); }  // n, ≥ 0

  // Active set of the last solve, in the order the constraints entered, as codes:
  // i < m: row i of C;  m ≤ code < m+n: x_{code−m} ≥ lb;  m+n ≤ code: x_{code−m−n} ≤ ub.
  // It is what solve(..., warm_start = true) starts from.
  Eigen::Ref<const Eigen::VectorXi> active_set() const { return active_.head(q_); }
  QpConstraintId decode(int code) const;

 private:
  struct Problem;
  bool factorize(const Eigen::Ref<const Eigen::MatrixXd>& H, int n);
  void invert_factor(int n);  // J0 = U⁻¹ from U in J_'s upper triangle, and the condition
  QpResult solve_impl(const Eigen::Ref<const Eigen::MatrixXd>* U, const Eigen::Ref<const Eigen::VectorXd>* x0,
                      const Eigen::Ref<const Eigen::MatrixXd>& H,
                      const Eigen::Ref<const Eigen::VectorXd>& g, const Eigen::Ref<const Eigen::MatrixXd>& C,
                      const Eigen::Ref<const Eigen::VectorXd>& c, const Eigen::Ref<const Eigen::VectorXd>& lb,
                      const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& s, bool warm_start);
  void direction(const Problem& pr, int code);  // d = Jᵀ n_code
  double slack(const Problem& pr, int code) const;
  double rhs(const Problem& pr, int code) const;
  bool exists(const Problem& pr, int code) const;
  void add_to_factor(int n);  // uses d_, appends column q_ to R
  void drop_from_factor(int k, int n);
  void equality_start(const Problem& pr);  // x, u for the active set held as equalities
  void finish(const Problem& pr, double u_candidate, int candidate, const QpSettings& s,
              QpResult& res);

  int n_max_, m_max_;
  int n_ = 0, m_ = 0, q_ = 0;
  bool have_factor_ = false;
  int factor_n_ = 0;
  double condition_ = std::numeric_limits<double>::quiet_NaN();  // of the factorized H
  bool warm_valid_ = false;

  Eigen::MatrixXd H_prev_;  // copy of the factorized H (reuse detection)
  Eigen::MatrixXd J0_;      // U⁻¹ (upper triangular, zeros below)
  Eigen::MatrixXd J_;       // working J = U⁻¹Q (also scratch for U during factorization)
  Eigen::MatrixXd R_;       // upper triangular, q×q in the top-left corner

  Eigen::VectorXd x_, d_, z_, r_, u_, np_, tmp_, hx_, ctl_;
  Eigen::VectorXd slack_g_, row_norm_, cx_;
  Eigen::VectorXd lambda_, mu_lower_, mu_upper_;
  Eigen::VectorXi active_, prev_active_;
  Eigen::Matrix<unsigned char, Eigen::Dynamic, 1> is_active_;  // by constraint code
};

}  // namespace biped::control
