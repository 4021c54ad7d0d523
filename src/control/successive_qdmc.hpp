#pragma once
// One controller sample of QDMC by successive linearization (van der Kooij et al. 2003,
// Sect. 2.3 and the steps 1–6 of Sect. 2.4 / Fig. 3; Lee 1994; Garcia & Morshedi 1986):
//
//   1. linearize the nonlinear plant at the current state x(k) and inputs u(k−1):
//      ẋ ≈ A_c x + B_c u, y ≈ C x (+ const), C the output Jacobian (ControlledPlant)
//   2. discretize with a zero-order hold over Δt and form the unit step responses
//      S_i = C W_i, i = 1..P_eff (discretize.hpp)
//   3. free response y*: copy the state and advance the NONLINEAR plant P_eff samples with
//      the inputs held at u(k−1), recording the outputs after each sample (Sect. 2.4 step 3)
//   4. build and solve the QP (qdmc.hpp: H, g, constraints, Eqs. 15–21)
//   5. u(k) = u(k−1) + Δu(k): only the first move is applied
//
// The prediction is y(k+m) ≈ y*(k+m) + Σ_i S_i Δu(k+m−i) (Eq. 2): nonlinear free response,
// linear response to the moves about the current state.  P_eff = max(P, P_min) (qdmc.hpp).
//
// Failures are statuses, never exceptions, in the per-sample path: a failed plant advance
// (its message is the plant's last_error()), a failed discretization (NaN/Inf in A_c or B_c),
// invalid objectives, or a QP status other than Solved.  In every case but Ok, u_next() is
// u(k−1): the caller decides what to do (e.g. hold the inputs).
//
// Memory: the scratch state is cloned on the first call (the warm-up), the kept phase-start
// state on the first kPhaseStart sample; afterwards a sample allocates nothing in this layer
// or in QdmcSolver (the plant's advance/linearize may).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <limits>
#include <memory>

#include "control/controlled_plant.hpp"
#include "control/discretize.hpp"
#include "control/qdmc.hpp"

namespace biped::control {

enum class SampleStatus {
  Ok,                // QP solved; u_next() = u(k−1) + Δu(k)
  QpNotSolved,       // QdmcResult::status says why (infeasible, iteration limit, …)
  AdvanceFailed,     // the free-response integration failed (plant.last_error())
  DiscretizeFailed,  // NaN/Inf in the linearization, or bad dt
  InvalidInput,      // dimensions, horizon or objectives (message says which)
};

// Stable lower-case name ("ok", "qp_not_solved", "advance_failed", "discretize_failed",
// "invalid_input").
const char* to_string(SampleStatus status);

// Wall time of each stage of one sample (std::chrono::steady_clock), in seconds.
struct SampleTimes {
  double linearize_s = 0.0;       // ControlledPlant::linearize
  double step_response_s = 0.0;   // augmented exponential + step-response recursion
  double free_response_s = 0.0;   // P_eff nonlinear advances on the scratch state
  double matrices_s = 0.0;        // H, g, constraints (QdmcResult::matrices_s)
  double qp_s = 0.0;              // QpWorkspace::solve (QdmcResult::qp_s)
  double total_s = 0.0;           // the whole sample
};

struct SampleResult {
  SampleStatus status = SampleStatus::InvalidInput;
  QdmcResult qdmc;                // QP report, horizon, sizes; qdmc.message on failure
  SampleTimes times;
  int free_response_samples = 0;  // samples of y* computed (< P_eff when advance failed)
  bool limits_dropped = false;    // the QP was infeasible and was solved again without output limits
  bool free_response_reused = false;  // y* from the previous prediction (set_free_response_refresh)
  bool free_response_along_plan = false;  // y* from the run along the last plan (set_free_response_along_last_plan)
  // The fastest mode of the linearization at x(k) (kPhaseStart: of the phase's kept one):
  // max Re λ(A_c), 1/s (NaN for kNonlinear
  // step responses or when the eigenvalues do not converge). A mode at σ > 0 grows e^{σ P Δt}
  // over the horizon, and with it the step responses S_i and the QP's condition.
  double linear_growth_per_s = std::numeric_limits<double>::quiet_NaN();
};

// How the step responses S_i are obtained (step 2).
//   kLinearized: S_i = C W_i from the ZOH of the linearization at x(k) (the paper's successive
//                linearization; modes, joint stops and contacts frozen at x(k)).
//   kNonlinear:  S_i,j = (y(k+i; u(k−1) + δ e_j) − y*(k+i)) / δ, the nonlinear plant advanced
//                from x(k) with input j stepped by δ (one extra run per input, like the free
//                response): the step-response model of DMC obtained by "plant tests" on the
//                model itself. It sees what the frozen linearization cannot — a foot that lands
//                or lifts inside the horizon, a joint reaching its stop — at nu times the
//                free-response cost. δ is a finite step (a secant), of the size of a typical move.
enum class StepResponseMethod { kLinearized, kNonlinear };

// Where the linearization of steps 1–2 is taken (only for kLinearized step responses).
//   kEverySample: at x(k), every sample (Sect. 2.3: "at the new working point, this procedure
//                 is repeated"; the default).
//   kPhaseStart:  at the phase's first sample only, and its step responses S_i, i = 1..P_max,
//                 are kept for the rest of the phase, truncated to each sample's horizon
//                 (Fig. 3 / Sect. 2.4 read literally: step 1, "after linearizing ... a
//                 unit-step response model is obtained", stands outside "the calculation
//                 sequence (steps 2–7) is then repeated"; classic DMC's fixed model). The free
//                 response y* stays nonlinear at every sample (step 3).
enum class LinearizationPoint { kEverySample, kPhaseStart };

class SuccessiveQdmc {
 public:
  // The plant is referenced, not owned; it must outlive this object.  P_max bounds the
  // effective horizon.  Throws std::invalid_argument on bad dimensions (construction only).
  SuccessiveQdmc(ControlledPlant& plant, int P_max, QdmcSettings settings = {});

  // One sample at `state` with the last inputs u_prev = u(k−1), horizon P (samples left in
  // the phase; ≤ 0 after an overrun) and sample time dt_s.  See the file comment.
  SampleResult step(const ControlledPlant::State& state,
                    const Eigen::Ref<const Eigen::VectorXd>& u_prev,
                    const QdmcObjectives& objectives, double dt_s, int P);

  // Gauss–Newton refinement of the plan (not in the paper; 1 = the paper's one QP per sample):
  // iteration i > 1 advances the nonlinear plant from x(k) with the input sequence that the
  // previous QP planned, and corrects the free response by the difference between that run
  // and its linear prediction, y*_i = y_plan − A Δu_{i−1}, so that the next QP's prediction
  // y*_i + A Δu equals the nonlinear run at the previous plan and its linearization (same A)
  // about it. A fixed point is a plan whose nonlinear outcome the QP's prediction matches.
  void set_iterations(int n) { iterations_ = n < 1 ? 1 : n; }
  // A QP made infeasible by the output limits (Eq. 16; input bounds alone always admit a
  // solution) is solved once more without them instead of holding the inputs
  // (SampleResult::limits_dropped). Off: the paper's scheme, inputs held.
  void set_drop_limits_when_infeasible(bool on) { drop_limits_ = on; }
  int last_iterations() const { return last_iterations_; }
  // Free-response reuse (not in the paper; issue 7's first approximation; refresh 1, the
  // default, integrates at every sample). With refresh N > 1 a sample may take its free
  // response from the previous sample's prediction instead of integrating the plant:
  //   y*(k+j) = ŷ(k+j | k−1) + [y(k) − ŷ(k | k−1)],   j = 1..P_eff,
  //   ŷ(k+j | k−1) = y*_{k−1}(k+j) + S^{(k−1)}_{j+1} Δu(k−1),
  // the previous sample's prediction with the move it applied (linear response about x(k−1)),
  // shifted by one sample and corrected by the output error it makes now — the classic DMC
  // update (Garcia & Morshedi 1986) in place of step 3. It is used only when the caller says
  // the outputs are those of the previous sample (set_outputs_unchanged, before each step),
  // u(k−1) is the u(k) that sample returned, the new horizon fits in the old one shifted,
  // the step responses are linearized and there is one QP per sample; and at most N − 1
  // samples in a row. Exact for a linear plant; for the biped it drops what the nonlinear
  // plant would do differently from x(k) than the linear model from x(k−1) predicted.
  void set_free_response_refresh(int n) { refresh_ = n < 1 ? 1 : n; }
  void set_outputs_unchanged(bool same) { outputs_unchanged_ = same; }
  // Output Jacobians along the free response (not in the paper): S_i = C(x*_i) W_i, with
  // C(x*_i) the plant's output Jacobian at the free response's state after i samples instead
  // of C(x(k)) for every i — for outputs whose gradient turns over the horizon (a swing heel's
  // height near the bottom of its arc). W_i stays the linearization at x(k). One more
  // linearize() per horizon sample (their time, and the step responses', count as the free
  // response's in SampleTimes); only with linearized step responses.
  void set_output_jacobian_along_free_response(bool on) { c_along_ = on; }
  // The free response from the last sample's plan (not in the paper; session 15). Step 3
  // integrates the nonlinear plant from x(k) with the inputs that the previous sample planned
  // for k, k+1, … (shifted by the sample it applied; held at the plan's last input past its
  // end), u_b(m), and takes away the linear model's response to those moves:
  //   y*(k+m) = y_b(k+m) − Σ_{j ≤ m} S_{m−j+1} Δu_b(j),   Δu_b(j) = u_b(j) − u_b(j−1), u_b(−1) = u(k−1),
  // so that the QP's prediction y* + AΔu is the nonlinear run at Δu = Δu_b and its
  // linearization (same A) about it — the first Gauss–Newton step of set_iterations, started
  // from the last plan instead of from held inputs. Where held inputs carry the plant far from
  // where the plan goes (the swing foot landing early in the horizon), the prediction then
  // follows the plan. Used when the caller says the outputs are those of the previous sample
  // (set_outputs_unchanged), u(k−1) is the u(k) that sample returned, it solved its QP, and the
  // step responses are linearized; else the held inputs, as the paper. Exact for a linear
  // plant: y* is then the held-input free response.
  void set_free_response_along_last_plan(bool on) { along_plan_ = on; }

  // Where the model is linearized (LinearizationPoint); `phase_start` says that this sample
  // begins a phase (kPhaseStart then linearizes here and keeps the model and the point). When
  // the outputs change within the phase (set_outputs_unchanged false: an output limit's window
  // opens), the model is taken again at the phase's first state and inputs, for the new
  // outputs. kPhaseStart does nothing with kNonlinear step responses or with
  // set_output_jacobian_along_free_response.
  void set_linearization_point(LinearizationPoint p, bool phase_start) {
    point_ = p;
    phase_start_ = phase_start;
  }

  void set_step_response_method(StepResponseMethod m, double delta) {
    method_ = m;
    delta_ = delta;
  }

  // ---- results of the last step ----
  Eigen::Ref<const Eigen::VectorXd> u_next() const { return u_next_; }  // u(k)
  Eigen::Ref<const Eigen::MatrixXd> free_response() const {  // ny × P_eff, y*
    return y_free_.leftCols(P_eff_);
  }
  Eigen::Ref<const Eigen::MatrixXd> step_response() const {  // ny × (nu·P_eff), S_i
    return S_.leftCols(plant_.num_inputs() * P_eff_);
  }
  Eigen::Ref<const Eigen::MatrixXd> predicted_outputs() const {  // ny × P_eff, y* + AΔu
    return solver_.predicted_outputs();
  }
  const Eigen::MatrixXd& A_c() const { return A_c_; }
  const Eigen::MatrixXd& B_c() const { return B_c_; }
  const Eigen::MatrixXd& C() const { return C_; }      // output Jacobian
  const Eigen::MatrixXd& Phi() const { return Phi_; }
  const Eigen::MatrixXd& Gamma() const { return Gamma_; }
  const QdmcSolver& solver() const { return solver_; }
  bool set_min_horizon(int p) { return solver_.set_min_horizon(p); }

 private:
  // The last solve's planned input at sample m from now: u(k+m) = u(k−1) + Σ_{b: j_b ≤ m} Δu_b.
  void planned_input(const Eigen::Ref<const Eigen::VectorXd>& u_prev, int m, Eigen::Ref<Eigen::VectorXd> out) const {
    const auto mv = solver_.moves();
    const int nu = static_cast<int>(u_prev.size()), nb = static_cast<int>(mv.size()) / nu;
    out = u_prev;
    for (int b = 0; b < nb && solver_.block_start(b) <= m; ++b)
      for (int s = 0; s < nu; ++s) out[s] += mv[s * nb + b];
  }
  // Advances the nonlinear plant from `state` (on the scratch copy) for P samples with the
  // inputs input_at(m), m = 0..P−1, writing the outputs after each sample into Y's columns
  // and then calling after_sample(m) (the scratch state is that sample's).
  // Returns the samples done: P, or the sample whose advance failed (plant.last_error()).
  template <class Inputs, class After>
  int run_open_loop(const ControlledPlant::State& state, int P, double dt_s, Eigen::MatrixXd& Y, Inputs&& input_at,
                    After&& after_sample) {
    if (!scratch_) scratch_ = plant_.clone_state(state);  // the warm-up: allocates once
    else plant_.copy_state(state, *scratch_);
    for (int m = 0; m < P; ++m) {
      if (!plant_.advance(*scratch_, input_at(m), dt_s)) return m;
      plant_.outputs(*scratch_, Y.col(m));
      after_sample(m);
    }
    return P;
  }
  template <class Inputs>
  int run_open_loop(const ControlledPlant::State& state, int P, double dt_s, Eigen::MatrixXd& Y, Inputs&& input_at) {
    return run_open_loop(state, P, dt_s, Y, input_at, [](int) {});
  }

  ControlledPlant& plant_;
  int P_max_;
  QdmcSolver solver_;
  ZohDiscretizer zoh_;
  Eigen::EigenSolver<Eigen::MatrixXd> eig_;  // sized in the constructor: compute() does not allocate
  int P_eff_ = 0;
  Eigen::MatrixXd A_c_, B_c_, C_, Phi_, Gamma_, W_, W_next_;
  Eigen::MatrixXd S_;       // ny × (nu·P_max)
  Eigen::MatrixXd y_free_;  // ny × P_max
  Eigen::VectorXd u_next_;  // nu
  std::unique_ptr<ControlledPlant::State> scratch_;  // free-response state (cloned once)
  int iterations_ = 1, last_iterations_ = 0;
  bool drop_limits_ = false;
  std::unique_ptr<QdmcObjectives> unlimited_;  // the objectives without output limits (made once)
  Eigen::MatrixXd y_plan_, y_used_;  // ny × P_max: a nonlinear run (stepped input, planned inputs); the last QP's free response
  Eigen::VectorXd u_plan_;           // nu
  StepResponseMethod method_ = StepResponseMethod::kLinearized;
  double delta_ = 10.0;       // step size of kNonlinear (input units)
  Eigen::VectorXd u_step_;    // nu, u(k−1) + δ e_j
  int refresh_ = 1, reused_in_a_row_ = 0;
  int y_hat_cols_ = 0;        // samples in y_hat_; 0: none (the last sample made no prediction to reuse)
  bool outputs_unchanged_ = false;
  Eigen::MatrixXd y_hat_;     // ny × P_max: the last sample's prediction with its applied move
  Eigen::VectorXd u_applied_, du_applied_, y_now_;  // nu, nu, ny
  bool c_along_ = false;
  LinearizationPoint point_ = LinearizationPoint::kEverySample;
  bool phase_start_ = false;
  int kept_cols_ = 0;             // samples of S_ kept from the phase's linearization (kPhaseStart); 0: none
  std::unique_ptr<ControlledPlant::State> kept_state_;  // x at the phase's first sample (cloned once)
  Eigen::VectorXd kept_u_;        // nu, u(k−1) there
  double kept_growth_per_s_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::MatrixXd A_tmp_, B_tmp_, C_all_;  // nx × nx, nx × nu, ny × (nx·P_max): C(x*_i)
  bool along_plan_ = false;
  int plan_cols_ = 0;         // samples in plan_u_; 0: no plan to start from
  Eigen::MatrixXd plan_u_;    // nu × P_max: the last plan's inputs u(k+m), m = 0..plan_cols_−1
  Eigen::MatrixXd u_base_;    // nu × P_max: this sample's base inputs u_b(m)
  Eigen::VectorXd du_base_;   // nu
};

}  // namespace biped::control
