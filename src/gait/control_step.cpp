#include "gait/control_step.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "control/successive_qdmc.hpp"
#include "gait/walker.hpp"

namespace biped::gait {

namespace {
constexpr int kMaxOutputs = 14;   // output slots: objectives + limits, padded (fixed QP shape)
constexpr int kMaxHorizon = 160;  // samples: a 1.6 s phase at 10 ms
}  // namespace

struct ControlStep::Impl {
  BipedPlant& plant;
  const ControllerSpec& spec;
  std::vector<ResolvedOutput> padded;
  control::SuccessiveQdmc qdmc;
  control::QdmcObjectives obj;
  // the last sample's outputs and contact flags (free-response reuse needs them unchanged)
  std::vector<ResolvedOutput> last_padded;
  std::array<bool, 2> last_stance{};
  std::array<bool, model::kNumContacts> last_as_air{}, last_in_air{}, last_pinned{};

  static control::QdmcSettings settings_of(const ControllerSpec& s) {
    control::QdmcSettings q;
    q.min_horizon = s.min_horizon;
    if (s.qp_square_root_condition) q.square_root_condition = *s.qp_square_root_condition;
    if (s.move_blocks > 0) q.block_lengths = control::doubling_blocks(s.move_blocks);
    q.variables = (s.torque_limit_Nm < ControllerSpec::kNoLimit_Nm) ? control::QdmcVariables::AbsoluteInputs
                                                   : control::QdmcVariables::Moves;
    return q;
  }

  Impl(BipedPlant& p, const ControllerSpec& s)
      : plant(p),
        spec(s),
        padded(kMaxOutputs),
        qdmc((p.set_outputs(std::vector<ResolvedOutput>(kMaxOutputs), {}), p), kMaxHorizon, settings_of(s)),
        obj(p.num_inputs(), kMaxOutputs, kMaxHorizon) {
    qdmc.set_iterations(s.iterations);
    qdmc.set_free_response_refresh(s.free_response_refresh);
    qdmc.set_output_jacobian_along_free_response(s.output_jacobian_along_free_response);
    qdmc.set_drop_limits_when_infeasible(s.drop_limits_when_infeasible);
    last_padded.reserve(kMaxOutputs);
    const auto& act = p.actuated_joints();
    for (std::size_t i = 0; i < act.size(); ++i) {
      const int type = act[i] % 3;
      obj.move_suppression[static_cast<int>(i)] = s.move_suppression[type];
      const double ul = (s.torque_limit_Nm < ControllerSpec::kNoLimit_Nm) ? s.torque_limit_Nm : INFINITY;
      const double dl = (s.move_limit_Nm < ControllerSpec::kNoLimit_Nm) ? s.move_limit_Nm : INFINITY;
      obj.u_min[static_cast<int>(i)] = -ul;
      obj.u_max[static_cast<int>(i)] = ul;
      obj.du_min[static_cast<int>(i)] = -dl;
      obj.du_max[static_cast<int>(i)] = dl;
    }
  }
};

double ramp_reference(const SampleObjective& so, int m, double dt) {
  if (so.ramp_time_s <= 0.0) return so.reference;
  const double left = std::max(0.0, 1.0 - m * dt / so.ramp_time_s);
  return so.reference + (so.ramp_from - so.reference) * left;
}

ControlStep::ControlStep(BipedPlant& plant, const ControllerSpec& spec)
    : impl_(std::make_unique<Impl>(plant, spec)) {}
ControlStep::~ControlStep() = default;

bool ControlStep::step(const BipedState& state, Eigen::VectorXd& u, const SampleProblem& p, SampleRecord& rec,
                       StageTiming& timing) {
  Impl& I = *impl_;
  const int n = static_cast<int>(p.outputs.size());
  if (n > kMaxOutputs) {
    error_ = "more than " + std::to_string(kMaxOutputs) + " controlled and constrained outputs";
    return false;
  }
  // pad the output slots: unused ones repeat output 0 with zero weight and no limits
  for (int r = 0; r < kMaxOutputs; ++r) {
    I.padded[r] = (r < n) ? p.outputs[r] : (n > 0 ? p.outputs[0] : ResolvedOutput{});
    control::OutputObjective& o = I.obj.outputs[r];
    if (r < n) {
      const SampleObjective& so = p.objectives[r];
      o.kind = so.end_point ? control::OutputKind::EndPoint : control::OutputKind::Continuous;
      o.weight = so.weight;
      o.end_sample = 0;
      I.obj.set_reference(r, so.reference);
      if (so.ramp_time_s > 0.0)
        for (int k = 0; k < kMaxHorizon; ++k)
          I.obj.y_ref(r, k) = ramp_reference(so, k + 1, I.spec.sample_time_s);
      I.obj.set_output_limits(r, so.y_min, so.y_max);
      if (so.limit_samples > 0)
        for (int k = so.limit_samples; k < kMaxHorizon; ++k) {
          I.obj.y_min(r, k) = -INFINITY;
          I.obj.y_max(r, k) = INFINITY;
        }
      for (int k = 0; k < so.limit_from - 1 && k < kMaxHorizon; ++k) {
        I.obj.y_min(r, k) = -INFINITY;
        I.obj.y_max(r, k) = INFINITY;
      }
    } else {
      o.kind = control::OutputKind::Continuous;
      o.weight = 0.0;
      I.obj.set_reference(r, 0.0);
      I.obj.set_output_limits(r, -INFINITY, INFINITY);
    }
  }
  const auto& act = I.plant.actuated_joints();
  for (std::size_t i = 0; i < act.size(); ++i) {
    I.obj.move_suppression[static_cast<int>(i)] = p.move_suppression[act[i]];
    I.obj.input_weight[static_cast<int>(i)] = p.torque_weight[act[i]];
  }
  I.qdmc.set_outputs_unchanged(I.last_padded == I.padded && I.last_stance == p.stance &&
                               I.last_as_air == p.linearize_as_air && I.last_in_air == p.predict_in_air &&
                               I.last_pinned == p.linearize_pinned);
  I.last_padded = I.padded;  // same size after the first sample: no allocation
  I.last_stance = p.stance;
  I.last_as_air = p.linearize_as_air;
  I.last_pinned = p.linearize_pinned;
  I.last_in_air = p.predict_in_air;
  I.plant.set_outputs(I.padded, p.stance);
  I.plant.set_linearize_as_air(p.linearize_as_air);
  I.plant.set_linearize_pinned(p.linearize_pinned);
  I.plant.set_predict_in_air(p.predict_in_air);
  I.plant.set_predict_until_touch_down(p.predict_until_touch_down);
  I.qdmc.set_min_horizon(p.min_horizon);
  I.qdmc.set_step_response_method(p.step_response, I.spec.step_response_delta_Nm);
  I.qdmc.set_linearization_point(p.linearization, p.phase_start);
  I.qdmc.set_free_response_along_last_plan(p.free_response_along_plan);
  const control::SampleResult sr = I.qdmc.step(state, u, I.obj, I.spec.sample_time_s, p.horizon);
  timing.linearize_s += sr.times.linearize_s;
  timing.step_response_s += sr.times.step_response_s;
  timing.free_response_s += sr.times.free_response_s;
  timing.matrices_s += sr.times.matrices_s;
  timing.qp_s += sr.times.qp_s;
  rec.qp_status = static_cast<int>(sr.limits_dropped ? control::QpStatus::Infeasible : sr.qdmc.status);
  rec.qp_iterations = sr.qdmc.qp.iterations;
  rec.qp_active = sr.qdmc.qp.active_count;
  rec.qp_condition = sr.qdmc.qp.condition_estimate;
  rec.linear_growth_per_s = sr.linear_growth_per_s;
  rec.qp_square_root = sr.qdmc.square_root;
  rec.sample_status = static_cast<int>(sr.status);
  if (const char* debug = std::getenv("BIPED_DEBUG")) {
    const std::string level = debug;
    Eigen::VectorXd y(kMaxOutputs);
    I.plant.outputs(state, y);
    const auto pred = I.qdmc.predicted_outputs();
    const auto yfree = I.qdmc.free_response();
    std::fprintf(stderr, "t=%.3f P=%d st=%d qp=%d |", state.s.t_s, p.horizon, (int)sr.status, (int)sr.qdmc.status);
    for (int r = 0; r < n; ++r)
      std::fprintf(stderr, " y%d=%.4f ref=%.2f free1=%.4f pred1=%.4f free_end=%.2f pred_end=%.2f;", r, y[r], p.objectives[r].reference,
                   yfree(r, 0), pred(r, 0), yfree(r, yfree.cols() - 1), pred(r, pred.cols() - 1));
    if (level == "2") {
      // the whole plan: each output's predicted trajectory y* + AΔu over the horizon
      for (int r = 0; r < n; ++r) {
        std::fprintf(stderr, " PRED%d:", r);
        for (int k = 0; k < pred.cols(); ++k) std::fprintf(stderr, "%s%.4f", k ? "," : "", pred(r, k));
        std::fprintf(stderr, "; FREE%d:", r);
        for (int k = 0; k < yfree.cols(); ++k) std::fprintf(stderr, "%s%.4f", k ? "," : "", yfree(r, k));
        std::fprintf(stderr, ";");
      }
    }
    if (level == "3" && sr.status == control::SampleStatus::Ok) {
      // each objective's share of this sample's move (Eq. 14 split, QdmcSolver::first_move_shares):
      // per actuated joint, the n objectives' shares, the input weight's, their sum, the QP's move
      const Eigen::MatrixXd sh = I.qdmc.solver().first_move_shares(I.obj, I.qdmc.step_response(),
                                                                   I.qdmc.free_response(), u, p.horizon);
      std::fprintf(stderr, " CONTRIB");
      for (int s = 0; s < sh.rows(); ++s) {
        std::fprintf(stderr, " j%d:", I.plant.actuated_joints()[s]);
        for (int r = 0; r < n; ++r) std::fprintf(stderr, "%.3f,", sh(s, r));
        std::fprintf(stderr, "%.3f,sum=%.3f,qp=%.3f", sh(s, sh.cols() - 1), sh.row(s).sum(), I.qdmc.u_next()[s] - u[s]);
      }
      std::fprintf(stderr, " STANCE%d%d NAMES", (int)p.stance[0], (int)p.stance[1]);
      for (int r = 0; r < n; ++r)
        std::fprintf(stderr, "%s%s", r ? "," : "", p.objectives[r].name ? p.objectives[r].name->c_str() : "limit");
      std::fprintf(stderr, ";");
    }
    std::fprintf(stderr, " u=");
    for (int i = 0; i < u.size(); ++i) std::fprintf(stderr, "%.0f ", I.qdmc.u_next()[i]);
    if (sr.status != control::SampleStatus::Ok) {
      const auto H = I.qdmc.solver().hessian();
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(H);
      std::fprintf(stderr, " MSG: %s Hdiag [%.3g, %.3g] eig [%.3g, %.3g] finite %d", sr.qdmc.message,
                   H.diagonal().minCoeff(), H.diagonal().maxCoeff(), es.eigenvalues().minCoeff(),
                   es.eigenvalues().maxCoeff(), (int)H.allFinite());
      Eigen::EigenSolver<Eigen::MatrixXd> ea(I.qdmc.A_c());
      double mr = -1e300;
      for (int k = 0; k < ea.eigenvalues().size(); ++k) mr = std::max(mr, ea.eigenvalues()[k].real());
      std::fprintf(stderr, " max Re eig(A_c) %.3g modes %d%d%d%d", mr, (int)state.s.contact.mode[0], (int)state.s.contact.mode[1],
                   (int)state.s.contact.mode[2], (int)state.s.contact.mode[3]);
      const auto S = I.qdmc.step_response();
      for (int r = 0; r < n; ++r) std::fprintf(stderr, " |S_%d|=%.3g w=%.3g", r, S.row(r).cwiseAbs().maxCoeff(), p.objectives[r].weight);
    }
    std::fprintf(stderr, "\n");
  }
  switch (sr.status) {
    case control::SampleStatus::Ok:
      u = I.qdmc.u_next();
      return true;
    case control::SampleStatus::QpNotSolved:
    case control::SampleStatus::AdvanceFailed:
      return true;  // inputs held; recorded in the sample's status
    case control::SampleStatus::DiscretizeFailed:
    case control::SampleStatus::InvalidInput:
      error_ = std::string(control::to_string(sr.status)) + ": " + sr.qdmc.message;
      return false;
  }
  return true;
}

}  // namespace biped::gait
