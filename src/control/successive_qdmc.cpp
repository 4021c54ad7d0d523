// One QDMC sample by successive linearization; see successive_qdmc.hpp.
#include "control/successive_qdmc.hpp"

#include <chrono>
#include <limits>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace biped::control {

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

}  // namespace

const char* to_string(SampleStatus status) {
  switch (status) {
    case SampleStatus::Ok: return "ok";
    case SampleStatus::QpNotSolved: return "qp_not_solved";
    case SampleStatus::AdvanceFailed: return "advance_failed";
    case SampleStatus::DiscretizeFailed: return "discretize_failed";
    case SampleStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

SuccessiveQdmc::SuccessiveQdmc(ControlledPlant& plant, int P_max, QdmcSettings settings)
    : plant_(plant), P_max_(P_max),
      solver_(plant.num_inputs(), plant.num_outputs(), P_max, std::move(settings)),
      zoh_(plant.num_states(), plant.num_inputs()),
      eig_(plant.num_states() > 0 ? plant.num_states() : 1) {
  const int nx = plant.num_states(), nu = plant.num_inputs(), ny = plant.num_outputs();
  if (nx < 1)
    throw std::invalid_argument("SuccessiveQdmc: plant has nx = " + std::to_string(nx) +
                                " states; must be ≥ 1");
  A_c_.setZero(nx, nx);
  B_c_.setZero(nx, nu);
  C_.setZero(ny, nx);
  Phi_.setZero(nx, nx);
  Gamma_.setZero(nx, nu);
  W_.setZero(nx, nu);
  W_next_.setZero(nx, nu);
  S_.setZero(ny, nu * P_max);
  y_free_.setZero(ny, P_max);
  u_next_.setZero(nu);
  u_step_.setZero(nu);
  kept_u_.setZero(nu);
  u_plan_.setZero(nu);
  y_plan_.setZero(ny, P_max);
  y_used_.setZero(ny, P_max);
  y_hat_.setZero(ny, P_max);
  u_applied_.setZero(nu);
  du_applied_.setZero(nu);
  y_now_.setZero(ny);
  A_tmp_.setZero(nx, nx);
  B_tmp_.setZero(nx, nu);
  C_all_.setZero(ny, nx * P_max);
  plan_u_.setZero(nu, P_max);
  u_base_.setZero(nu, P_max);
  du_base_.setZero(nu);
}

SampleResult SuccessiveQdmc::step(const ControlledPlant::State& state,
                                  const Eigen::Ref<const Eigen::VectorXd>& u_prev,
                                  const QdmcObjectives& objectives, double dt_s, int P) {
  const auto t0 = Clock::now();
  SampleResult res;
  const int nu = plant_.num_inputs();
  res.qdmc.horizon = P;
  const int Pe = solver_.effective_horizon(P);
  res.qdmc.effective_horizon = Pe;
  P_eff_ = 0;
  if (u_prev.size() != nu || Pe > P_max_ || !(dt_s > 0.0)) {
    std::snprintf(res.qdmc.message, sizeof(res.qdmc.message),
                  "SuccessiveQdmc::step: u_prev has %d entries (need %d), effective horizon %d "
                  "(P_max %d), dt = %g s (must be > 0)",
                  static_cast<int>(u_prev.size()), nu, Pe, P_max_, dt_s);
    res.status = SampleStatus::InvalidInput;
    if (u_prev.size() == nu) u_next_ = u_prev;
    return res;
  }
  u_next_ = u_prev;  // until a solved QP says otherwise

  // Which free response (step 3): integrated (the paper's), the last prediction reused
  // (set_free_response_refresh), or integrated with the output Jacobian at each of its states
  // (set_output_jacobian_along_free_response, which then also makes the step responses).
  const bool linearized = method_ == StepResponseMethod::kLinearized;
  const bool reuse = refresh_ > 1 && linearized && iterations_ == 1 && outputs_unchanged_ && y_hat_cols_ > 0 &&
                     reused_in_a_row_ < refresh_ - 1 && Pe <= y_hat_cols_ - 1 &&
                     (u_prev.array() == u_applied_.array()).all();
  const bool along = c_along_ && linearized && !reuse;
  const bool from_plan = along_plan_ && linearized && !reuse && !along && outputs_unchanged_ && plan_cols_ > 1 &&
                         (u_prev.array() == plan_u_.col(0).array()).all();
  const int plan_cols = plan_cols_;
  plan_cols_ = 0;
  y_hat_cols_ = 0;
  // kPhaseStart: the phase's model, kept (held) or taken now for P_max samples (keep)
  // (outputs changed within the phase: the same point, x and u of the phase's first sample)
  const bool per_phase = point_ == LinearizationPoint::kPhaseStart && linearized && !along;
  const bool new_phase = !per_phase || phase_start_ || !kept_state_;
  if (new_phase || !outputs_unchanged_) kept_cols_ = 0;
  const bool held = per_phase && kept_cols_ >= Pe;
  const int P_s = per_phase && !held ? P_max_ : Pe;  // step responses to compute
  if (per_phase && new_phase) {
    if (!kept_state_) kept_state_ = plant_.clone_state(state);  // first use: allocates once
    else plant_.copy_state(state, *kept_state_);
    kept_u_ = u_prev;
  }

  // 1.–2. linearize at the current state and inputs, zero-order hold and unit step responses
  // S_i = C W_i, i = 1..P_eff (kNonlinear: S comes from the runs of step 2' instead)
  if (linearized && !held) {
    if (per_phase) plant_.linearize(*kept_state_, kept_u_, A_c_, B_c_, C_);
    else plant_.linearize(state, u_prev, A_c_, B_c_, C_);
  }
  const auto t1 = Clock::now();
  res.times.linearize_s = seconds(t0, t1);
  if (held) {
    res.linear_growth_per_s = kept_growth_per_s_;
  } else if (linearized) {
    if (!zoh_.discretize(A_c_, B_c_, dt_s, Phi_, Gamma_) || !C_.allFinite()) {
      std::snprintf(res.qdmc.message, sizeof(res.qdmc.message),
                    "SuccessiveQdmc::step: discretization failed (NaN or Inf in A_c, B_c or C; "
                    "dt = %g s)",
                    dt_s);
      res.status = SampleStatus::DiscretizeFailed;
      res.times.total_s = seconds(t0, Clock::now());
      return res;
    }
    if (!along) step_responses(Phi_, Gamma_, C_, P_s, S_.leftCols(nu * P_s), W_, W_next_);
    eig_.compute(A_c_, /*computeEigenvectors=*/false);
    if (eig_.info() == Eigen::Success) res.linear_growth_per_s = eig_.eigenvalues().real().maxCoeff();
    if (per_phase) {
      kept_cols_ = P_s;
      kept_growth_per_s_ = res.linear_growth_per_s;
    }
  }
  const auto t2 = Clock::now();
  res.times.step_response_s = seconds(t1, t2);

  // 3. free response y*: the nonlinear plant on a copy of the state, inputs held at u(k−1);
  // or the last prediction shifted and corrected by the present output error
  int done = Pe;
  if (reuse) {
    plant_.outputs(state, y_now_);
    y_now_ -= y_hat_.col(0);  // the output error of the last prediction, now
    for (int j = 0; j < Pe; ++j) y_free_.col(j) = y_hat_.col(j + 1) + y_now_;
    ++reused_in_a_row_;
    res.free_response_reused = true;
  } else {
    reused_in_a_row_ = 0;
    auto hold = [&](int) { return u_prev; };
    if (from_plan) {
      // the last plan shifted by the sample it applied: u_b(m) = u_{k−1}(k+m), held past its end
      for (int m = 0; m < Pe; ++m) u_base_.col(m) = plan_u_.col(m + 1 < plan_cols ? m + 1 : plan_cols - 1);
      auto base = [&](int m) { return Eigen::Ref<const Eigen::VectorXd>(u_base_.col(m)); };
      done = run_open_loop(state, Pe, dt_s, y_free_, base);
      if (done == Pe) {
        // y* = y_b − Σ_{j ≤ m} S_{m−j+1} Δu_b(j) (S_.middleCols(i·nu, nu) is S_{i+1})
        for (int j = 0; j < Pe; ++j) {
          du_base_ = u_base_.col(j) - (j == 0 ? u_prev : u_base_.col(j - 1));
          if ((du_base_.array() == 0.0).all()) continue;
          for (int m = j; m < Pe; ++m) y_free_.col(m).noalias() -= S_.middleCols((m - j) * nu, nu) * du_base_;
        }
        res.free_response_along_plan = true;
      }
    } else if (!along) {
      done = run_open_loop(state, Pe, dt_s, y_free_, hold);
    } else {
      const int nx = plant_.num_states();
      done = run_open_loop(state, Pe, dt_s, y_free_, hold, [&](int m) {
        plant_.linearize(*scratch_, u_prev, A_tmp_, B_tmp_, C_all_.middleCols(m * nx, nx));
      });
      if (done == Pe) step_responses_varying_c(Phi_, Gamma_, C_all_.leftCols(nx * Pe), Pe, S_.leftCols(nu * Pe), W_, W_next_);
    }
  }
  if (done < Pe) {
    std::snprintf(res.qdmc.message, sizeof(res.qdmc.message),
                  "SuccessiveQdmc::step: free response failed at sample %d of %d: %.100s", done + 1, Pe,
                  plant_.last_error().c_str());
    res.status = SampleStatus::AdvanceFailed;
    res.free_response_samples = done;
    res.times.free_response_s = seconds(t2, Clock::now());
    res.times.total_s = seconds(t0, Clock::now());
    return res;
  }
  res.free_response_samples = Pe;

  // 2'. nonlinear step responses (StepResponseMethod::kNonlinear): one run per input,
  // S_i,j = (y(k+i; u(k−1) + δ e_j) − y*(k+i)) / δ
  if (!linearized) {
    for (int j = 0; j < nu; ++j) {
      u_step_ = u_prev;
      u_step_[j] += delta_;
      const int ok = run_open_loop(state, Pe, dt_s, y_plan_, [&](int) { return Eigen::Ref<const Eigen::VectorXd>(u_step_); });
      if (ok < Pe) {
        std::snprintf(res.qdmc.message, sizeof(res.qdmc.message),
                      "SuccessiveQdmc::step: step response %d failed at sample %d of %d: %.80s", j, ok + 1, Pe,
                      plant_.last_error().c_str());
        res.status = SampleStatus::AdvanceFailed;
        res.times.free_response_s = seconds(t2, Clock::now());
        res.times.total_s = seconds(t0, Clock::now());
        return res;
      }
      for (int k = 0; k < Pe; ++k) S_.col(k * nu + j) = (y_plan_.col(k) - y_free_.col(k)) / delta_;
    }
  }
  const auto t3 = Clock::now();
  res.times.free_response_s = seconds(t2, t3);

  // 4. QP (Eqs. 15–21) and 5. the first move. Later solves of this sample (without limits,
  // refinements) add their matrix and QP times to the first's.
  auto solve = [&](const QdmcObjectives& o, const Eigen::MatrixXd& y) {
    const double t_qp = res.qdmc.qp_s, t_mat = res.qdmc.matrices_s;
    QdmcResult r = solver_.solve(o, S_.leftCols(nu * Pe), y.leftCols(Pe), u_prev, P);
    r.qp_s += t_qp;
    r.matrices_s += t_mat;
    return r;
  };
  res.qdmc = solve(objectives, y_free_);
  const QdmcObjectives* obj = &objectives;
  if (drop_limits_ && res.qdmc.status == QpStatus::Infeasible) {
    if (!unlimited_) unlimited_ = std::make_unique<QdmcObjectives>(objectives);  // first use: allocates
    else *unlimited_ = objectives;  // same sizes: no allocation
    unlimited_->y_min.setConstant(-std::numeric_limits<double>::infinity());
    unlimited_->y_max.setConstant(std::numeric_limits<double>::infinity());
    obj = unlimited_.get();
    res.qdmc = solve(*obj, y_free_);
    res.limits_dropped = true;
  }
  last_iterations_ = 1;
  if (res.qdmc.status == QpStatus::Solved) u_next_ = solver_.u_next();
  if (iterations_ > 1) y_used_.leftCols(Pe) = y_free_.leftCols(Pe);
  for (int it = 1; it < iterations_ && res.qdmc.status == QpStatus::Solved; ++it) {
    // the nonlinear run of the planned inputs u(k+m) = u(k−1) + Σ_{b: j_b ≤ m} Δu_b
    auto planned = [&](int m) {
      planned_input(u_prev, m, u_plan_);
      return Eigen::Ref<const Eigen::VectorXd>(u_plan_);
    };
    if (run_open_loop(state, Pe, dt_s, y_plan_, planned) < Pe) break;  // keep the last solved plan
    // y*_i = y_plan − A Δu_{i−1}, A Δu_{i−1} = (its prediction) − (its free response)
    y_used_.leftCols(Pe) = y_plan_.leftCols(Pe) - (solver_.predicted_outputs() - y_used_.leftCols(Pe));
    const QdmcResult again = solve(*obj, y_used_);
    if (again.status != QpStatus::Solved) break;  // u_next_ keeps the last solved plan's move
    res.qdmc = again;
    u_next_ = solver_.u_next();
    last_iterations_ = it + 1;
  }
  res.times.matrices_s = res.qdmc.matrices_s;
  res.times.qp_s = res.qdmc.qp_s;
  P_eff_ = Pe;
  if (along_plan_ && res.qdmc.status == QpStatus::Solved) {
    // this plan's inputs, for the next sample to start from
    for (int m = 0; m < Pe; ++m) planned_input(u_prev, m, plan_u_.col(m));
    plan_cols_ = Pe;
  }
  if (refresh_ > 1 && linearized && res.qdmc.status == QpStatus::Solved) {
    // ŷ(k+j | k) = y*(k+j) + S_j Δu(k): what the next sample's reuse starts from
    du_applied_ = u_next_ - u_prev;
    for (int j = 0; j < Pe; ++j) {
      y_hat_.col(j) = y_free_.col(j);
      y_hat_.col(j).noalias() += S_.middleCols(j * nu, nu) * du_applied_;
    }
    y_hat_cols_ = Pe;
    u_applied_ = u_next_;
  }
  if (res.qdmc.status == QpStatus::Solved) {
    res.status = SampleStatus::Ok;
  } else {
    res.status = res.qdmc.status == QpStatus::InvalidInput && res.qdmc.num_variables == 0
                     ? SampleStatus::InvalidInput
                     : SampleStatus::QpNotSolved;
  }
  res.times.total_s = seconds(t0, Clock::now());
  return res;
}

}  // namespace biped::control
