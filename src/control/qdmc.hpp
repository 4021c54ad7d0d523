#pragma once
// Quadratic dynamic matrix control, one sample (van der Kooij et al. 2003, Sect. 2.3,
// Eqs. 2–21; Garcia & Morshedi 1986).  Given unit step responses S_i (discretize.hpp), the
// free response y* and the objectives of this sample, build and solve the QP
//
//     min ½ Δuᵀ H Δu − gᵀ Δu   s.t.  C Δu ≥ c,  Δu_min ≤ Δu ≤ Δu_max           (Eq. 20)
//     H = AᵀΓᵀΓA + ΛᵀΛ,   g = AᵀΓᵀΓ e,   e = y_ref − y*                     (Eqs. 21, 4)
//
// and, not in the paper (QdmcObjectives::input_weight, 0 by default), a weight ρ_s on the
// inputs themselves over the horizon, ½ Σ_s ρ_s² Σ_{i=0}^{P_eff−1} u_s(k+i)² with
// u_s(k+i) = u_s(k−1) + Σ_{j_b ≤ i} Δu_{s,b}: H += ρ_s² LᵀL, g −= ρ_s² u_s(k−1) Lᵀ1, L the
// P_eff × n_b matrix L(i, b) = [j_b ≤ i], so (LᵀL)(b, b') = P_eff − max(j_b, j_b') and
// (Lᵀ1)(b) = P_eff − j_b.  Unconstrained the answer is then
// Δu = (AᵀΓᵀΓA + ΛᵀΛ + ρ²LᵀL)⁻¹ (AᵀΓᵀΓe − ρ² Lᵀ1 u(k−1)), Eq. 14 with the extra terms.
//
// with the dynamic matrix A (Eqs. 3b, 8): output r at sample k+m responds to the move of
// input s made at sample k+j by S_{m−j}[r, s] (m > j), so A is block lower-triangular
// Toeplitz.  Variables are ordered input-major (Eq. 9): index s·n_b + b for input s, block b.
// Γ (Eq. 12) weights output r at every sample m = 1..P (continuous) or at its end sample only
// (end point, Eq. 12b); Λ = diag(λ_s) per move (Eq. 11b).  Unconstrained the answer is
// Eq. 14.  Output limits (Eq. 16) are rows ±A_row ≥ …; input limits (Eq. 15) hold at every
// sample of the horizon; move limits are Eq. 18.  Only the first move is applied.
//
// Formulation choices (and deviations from the paper)
// ---------------------------------------------------
// * Variables.  QdmcVariables::Moves (default) is the paper's: x = Δu, move limits are simple
//   bounds and Eq. 15's cumulative sums are 2 general rows per input and block (only for the
//   finite limits).  QdmcVariables::AbsoluteInputs uses x = v, the input held over each
//   block (Δu = D v − d₀, D the per-input first difference, d₀ = u(k−1) at block 0): input
//   limits become simple bounds (cheap in the dual active-set solver), move limits become
//   2-sparse general rows (the first block's move limit folds into its bound), H_v = DᵀHD,
//   g_v = Dᵀ(g + H d₀), output rows r ↦ rD with c ↦ c + r·d₀.  The optimum is the same
//   (an invertible change of variables); torque limits that are often active favour it
//   (bench_qdmc, torque limits active, cold: 2.3 vs 3.3 ms at P = 40, 0.11 vs 0.15 ms
//   blocked).  Moves stays the default because it is the paper's formulation.
// * Move blocking (QdmcSettings::block_lengths, empty = the paper's one move per sample):
//   the horizon's moves are grouped into blocks of the given lengths, counted from the present
//   sample; the input is held within a block, so there is one move (one variable) per input
//   and block, made at the block's first sample j_b.  Blocks that start at or after the
//   horizon end are dropped; if the lengths sum to less than the horizon, the input is held
//   after the last block.  The blocked dynamic matrix is A's columns at the block starts.
//   doubling_blocks(n) gives lengths 1,1,2,2,4,4,….
// * Minimum horizon P_min (QdmcSettings::min_horizon, ≥ 1).  The caller passes P, the samples
//   left in the phase (P ≤ 0 once the phase outlasts its plan).  The controller predicts
//   P_eff = max(P, P_min) samples; continuous objectives weight samples 1..P_eff; an
//   end-point objective planned for sample k (k = P, or OutputObjective::end_sample) is placed
//   at k_eff = max(k, P_min).  So while P ≥ P_min nothing changes, and in the last P_min
//   samples (and after an overrun) the end point is held P_min samples ahead, receding, until
//   the event that ends the phase — the system is never asked to reach a target in fewer than
//   P_min moves.  References and limits must be given for samples 1..P_eff.
// * Structured H (QdmcSettings::structured_hessian, default).  The continuous part is
//   block-Toeplitz:  H(j, j') = Σ_{i=1}^{P_eff−j'} G_{i+j'−j}ᵀ G_i  (j ≤ j', move samples,
//   G_i = Γ_c S_i over the continuous outputs), i.e. a prefix sum over i along each block
//   diagonal d = j'−j, computed once per diagonal for the (d, L = P_eff − j') pairs that the
//   block starts need: O(P² nu² ny) instead of the dense product's O(P³ nu² ny).  Each
//   end-point output adds the rank-1 term w wᵀ, w = γ_r × (its single row of A).  The dense
//   path (structured_hessian = false) forms ΓA and (ΓA)ᵀ(ΓA) explicitly (reference and
//   benchmark; Eigen's GEMM may then allocate, and goes OpenMP-parallel above ~1e5 flops).
//   Measured (bench_qdmc, nu = 6, ny = 4, P = 40, one move per sample): 0.18 ms structured
//   vs 1.3 ms dense for the whole assembly.
// * Warm start from the previous QP's active set whenever n and m equal the previous solve's.
//   Unblocked, n = nu·P_eff shrinks every sample until P ≤ P_min; with blocking n changes
//   only when the horizon end passes a block start, so most samples of a phase warm-start.
// * A QP status other than Solved is a result, never an exception: u_next() is then u(k−1)
//   (inputs held) and the raw last iterate stays available in moves().
//
// Memory: every buffer is allocated in the constructor for P_max; solve() does not allocate
// (structured path).  Not thread-safe: one solver per thread.
#include <Eigen/Core>
#include <limits>
#include <vector>

#include "control/qp.hpp"

namespace biped::control {

enum class OutputKind {
  Continuous,  // weighted at every sample 1..P_eff (Eq. 12a)
  EndPoint,    // weighted at one sample only (Eq. 12b): the end of the horizon or end_sample
};

struct OutputObjective {
  OutputKind kind = OutputKind::Continuous;
  double weight = 0.0;  // γ_r ≥ 0 (Eq. 12), in 1/(output unit); 0 = not controlled
  int end_sample = 0;   // EndPoint: target sample k ≥ 1 counted from now; 0 = the horizon end P
};

enum class QdmcVariables { Moves, AbsoluteInputs };

struct QdmcSettings {
  int min_horizon = 5;             // P_min (samples), ≥ 1; see the file comment
  std::vector<int> block_lengths;  // move blocking, in samples; empty = one move per sample
  QdmcVariables variables = QdmcVariables::Moves;
  bool structured_hessian = true;  // false: dense AᵀΓᵀΓA (reference; may allocate)
  bool warm_start = true;          // warm-start the QP when its dimensions are unchanged
  QpSettings qp;                   // passed to QpWorkspace::solve
  // A QP whose Hessian's condition estimate (QpResult::condition_estimate) exceeds this, or
  // whose Cholesky fails, is solved again with the factor R of a Householder QR of the stacked
  // least-squares matrix M = [ΓA; Λ] of Eq. 11a (H = MᵀM, Eq. 13, never formed), accurate to
  // √cond₂(H)·ε instead of cond₂(H)·ε. +∞: never (the paper's normal equations only). Its M is
  // (rows of ΓA + n) × n and is allocated on first use, and grown when a larger one is needed.
  double square_root_condition = std::numeric_limits<double>::infinity();
};

// Block lengths 1, 1, 2, 2, 4, 4, … (count entries): fine moves near the present, coarse
// later; count = 8 covers 30 samples, 10 covers 62.
std::vector<int> doubling_blocks(int count);

// The objectives of one sample (Sect. 2.4, step 2), sized once for (nu, ny, P_max).  Column
// m−1 of a per-sample matrix refers to sample k+m.  Limits default to ±∞ (absent).
struct QdmcObjectives {
  QdmcObjectives(int nu, int ny, int P_max);

  std::vector<OutputObjective> outputs;  // ny: kind and weight γ_r per output
  Eigen::MatrixXd y_ref;                 // ny × P_max: reference y_ref (Eq. 4)
  Eigen::MatrixXd y_min, y_max;          // ny × P_max: output limits (Eq. 16)
  Eigen::VectorXd move_suppression;      // nu: λ_s ≥ 0 (Eq. 11b), in 1/(input unit); default 1
  Eigen::VectorXd input_weight;          // nu: ρ_s ≥ 0 on u itself over the horizon (not in the paper); default 0
  Eigen::VectorXd u_min, u_max;          // nu: input limits over the horizon (Eq. 15)
  Eigen::VectorXd du_min, du_max;        // nu: limits on each move (Eq. 18)

  void set_reference(int r, double value);               // all samples of output r
  void set_output_limits(int r, double lo, double hi);   // all samples of output r
  int num_inputs() const { return static_cast<int>(u_min.size()); }
  int num_outputs() const { return static_cast<int>(outputs.size()); }
  int max_horizon() const { return static_cast<int>(y_ref.cols()); }
};

struct QdmcResult {
  QpStatus status = QpStatus::InvalidInput;  // Solved, or why u_next() holds the inputs
  QpResult qp;                   // the QP solver's own report (iterations, KKT residuals…)
  int horizon = 0;               // P as passed
  int effective_horizon = 0;     // P_eff = max(P, P_min): samples predicted
  int num_blocks = 0;            // n_b: moves per input
  int num_variables = 0;         // nu·n_b
  int num_constraints = 0;       // general rows m of C
  bool warm_start = false;       // the QP was asked to warm-start (same n, m as before)
  bool square_root = false;      // solved again from the QR factor (QdmcSettings::square_root_condition)
  double matrices_s = 0.0;       // wall time: H, g, C, c, bounds (steady_clock)
  double qp_s = 0.0;             // wall time: QpWorkspace::solve
  char message[192] = {};        // empty when Solved; otherwise function, value, requirement
};

class QdmcSolver {
 public:
  // nu inputs, ny outputs, P_max ≥ min_horizon the longest effective horizon.  Throws
  // std::invalid_argument on bad dimensions or settings (construction only).
  QdmcSolver(int nu, int ny, int P_max, QdmcSettings settings = {});

  // One sample.  S: ny × (nu·P_eff) or wider, step responses in the layout of
  // step_responses(); y_free: ny × P_eff or wider, column m−1 = y*(k+m); u_prev = u(k−1).
  // No allocation and no exception (structured path): problems are reported in the result.
  QdmcResult solve(const QdmcObjectives& objectives, const Eigen::Ref<const Eigen::MatrixXd>& S,
                   const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                   const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P);

  // Builds this sample's QP (H, g, C, c, bounds: the accessors below) without solving it;
  // false on invalid input (res.status = InvalidInput, res.message).  solve() = assemble() +
  // QpWorkspace::solve + first move.  Fills res's horizon, sizes and matrices_s.
  bool assemble(const QdmcObjectives& objectives, const Eigen::Ref<const Eigen::MatrixXd>& S,
                const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P, QdmcResult& res);

  int effective_horizon(int P) const { return P > settings_.min_horizon ? P : settings_.min_horizon; }
  int num_blocks(int P_eff) const;  // n_b for an effective horizon
  const QdmcSettings& settings() const { return settings_; }
  // Changes P_min between samples (1 ≤ p ≤ P_max; false and unchanged otherwise).
  bool set_min_horizon(int p) {
    if (p < 1 || p > P_max_) return false;
    settings_.min_horizon = p;
    return true;
  }
  int num_inputs() const { return nu_; }
  int num_outputs() const { return ny_; }
  int max_horizon() const { return P_max_; }

  // ---- results of the last solve ----
  // u(k) = u(k−1) + Δu(k) when Solved, else u(k−1).
  Eigen::Ref<const Eigen::VectorXd> u_next() const { return u_next_; }
  // Δu per input and block, input-major (Eq. 9), nu·n_b (the raw QP iterate if not Solved).
  Eigen::Ref<const Eigen::VectorXd> moves() const { return moves_.head(n_); }
  // y* + A Δu, ny × P_eff: the outputs the QP predicts.
  Eigen::Ref<const Eigen::MatrixXd> predicted_outputs() const {
    return y_pred_.leftCols(P_eff_);
  }
  int block_start(int b) const { return block_start_[b]; }  // j_b (samples from now)
  // The QP as passed to QpWorkspace, in the chosen variables (tests, diagnostics).
  Eigen::Ref<const Eigen::MatrixXd> hessian() const { return H_.topLeftCorner(n_, n_); }
  Eigen::Ref<const Eigen::VectorXd> gradient() const { return g_.head(n_); }
  Eigen::Ref<const Eigen::MatrixXd> constraint_matrix() const { return C_.topLeftCorner(m_, n_); }
  Eigen::Ref<const Eigen::VectorXd> constraint_rhs() const { return c_.head(m_); }
  Eigen::Ref<const Eigen::VectorXd> lower_bounds() const { return lb_.head(n_); }
  Eigen::Ref<const Eigen::VectorXd> upper_bounds() const { return ub_.head(n_); }
  const QpWorkspace& qp() const { return qp_; }

  // The dense dynamic matrix A of Eqs. 3b, 8 (unweighted), restricted to the columns at the
  // block starts: (ny·P_eff) × (nu·n_b), rows output-major (Eq. 10), columns input-major
  // (Eq. 9).  Allocates: a reference for tests and benchmarks, not the per-sample path.
  Eigen::MatrixXd dense_dynamic_matrix(const Eigen::Ref<const Eigen::MatrixXd>& S,
                                       int P_eff) const;

  // Eq. 14 split by objective (a diagnostic: dense, allocates; BIPED_DEBUG=3 prints it, README
  // "Which objective asks for a torque").  Unconstrained, the first move is linear in the
  // errors e_r = y_ref,r − y*_r and in u(k−1):
  //     Δu(k) = [H⁻¹ (Σ_r A_rᵀ Γ_r² e_r − Σ_s ρ_s² u_s(k−1) L_sᵀ1)]_first,   H as in solve(),
  // so each term is one objective's share of this sample's move.  Returns nu × (ny + 1):
  // column r < ny is output r's share of each input's first move, column ny the input
  // weight's; the row sums are Eq. 14's first move, the QP's when no limit is active (with
  // active limits the QP's move differs, and the shares still say what each objective asks).
  // The same in either QdmcVariables (the optimum does not depend on them).
  Eigen::MatrixXd first_move_shares(const QdmcObjectives& objectives, const Eigen::Ref<const Eigen::MatrixXd>& S,
                                    const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                                    const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P) const;

 private:
  struct Pair {
    int d, L, b, b2;  // block diagonal d = j_b2 − j_b, prefix length L = P_eff − j_b2
  };
  bool validate(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P, QdmcResult& res);
  int layout_blocks(int P_eff, int* starts) const;  // fills starts[0..n_b], returns n_b
  int end_sample(const OutputObjective& o, int P) const;
  void build_objective_structured(const QdmcObjectives& o,
                                  const Eigen::Ref<const Eigen::MatrixXd>& S,
                                  const Eigen::Ref<const Eigen::MatrixXd>& y_free, int P);
  void build_objective_dense(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                             const Eigen::Ref<const Eigen::MatrixXd>& y_free, int P);
  void build_constraints(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                         const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                         const Eigen::Ref<const Eigen::VectorXd>& u_prev);
  void to_absolute(const QdmcObjectives& o, const Eigen::Ref<const Eigen::VectorXd>& u_prev);
  void add_input_weight(const QdmcObjectives& o, const Eigen::Ref<const Eigen::VectorXd>& u_prev);
  static void input_weight_terms(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                 const Eigen::Ref<const Eigen::VectorXd>& u_prev, const int* j, int nb, int Pe,
                                 Eigen::Ref<Eigen::MatrixXd> H, Eigen::Ref<Eigen::VectorXd> g);
  void weighted_rows(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                     const Eigen::Ref<const Eigen::MatrixXd>& y_free, int P, Eigen::Ref<Eigen::MatrixXd> A,
                     Eigen::Ref<Eigen::VectorXd> e) const;
  void square_root_factor(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                          const Eigen::Ref<const Eigen::MatrixXd>& y_free, const Eigen::Ref<const Eigen::VectorXd>& u_prev,
                          int P);
  void finish(const Eigen::Ref<const Eigen::MatrixXd>& S,
              const Eigen::Ref<const Eigen::MatrixXd>& y_free,
              const Eigen::Ref<const Eigen::VectorXd>& u_prev, bool solved);

  int nu_, ny_, P_max_;
  QdmcSettings settings_;
  int nb_max_, n_max_, m_max_;
  // last solve
  int P_eff_ = 0, nb_ = 0, n_ = 0, m_ = 0;
  int m_output_rows_ = 0;  // output-limit rows come first in C
  int prev_n_ = -1, prev_m_ = -1;

  QpWorkspace qp_;
  Eigen::MatrixXd H_;      // n_max × n_max
  Eigen::VectorXd g_;      // n_max
  Eigen::MatrixXd C_;      // m_max × n_max
  Eigen::VectorXd c_;      // m_max
  Eigen::VectorXd lb_, ub_;  // n_max
  Eigen::VectorXd moves_;  // n_max: Δu
  Eigen::VectorXd u_next_; // nu
  Eigen::MatrixXd y_pred_; // ny × P_max
  Eigen::MatrixXd Gc_;     // ny × (nu·P_max): Γ_c S_i, continuous outputs in the first rows
  Eigen::MatrixXd eps_;    // ny × P_max: Γ_c e(m), same rows
  Eigen::VectorXi cont_rows_;  // ny: output index of each row of Gc_
  Eigen::VectorXd w_;      // n_max: an end-point row of ΓA
  Eigen::VectorXd h0_;     // n_max: scratch (H d₀ in the absolute transform)
  Eigen::MatrixXd Q_;      // nu × nu: prefix sum along one block diagonal
  Eigen::MatrixXd A_dense_;  // dense path only: (ny·P_max) × n_max, ΓA
  Eigen::VectorXd e_dense_;  // dense path only: ny·P_max, Γe
  Eigen::MatrixXd M_;        // square-root path only: [ΓA; Λ; ρL | Γe; 0; −ρu(k−1)] (in the QP's variables), QR'd in place
  Eigen::VectorXd x0_;       // square-root path only: R⁻¹ Qᵀe, the unconstrained minimizer
  std::vector<int> block_start_;  // nb_max + 1 (sentinel = P_eff)
  std::vector<Pair> pairs_;       // nb_max(nb_max+1)/2
};

}  // namespace biped::control
