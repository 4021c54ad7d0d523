// SuccessiveQdmc's options beyond the paper's one-QP-per-sample scheme
// (control/successive_qdmc.hpp): nonlinear step responses, Gauss–Newton refinement of the
// plan (iterations), a minimum horizon changed between samples, and the linearization held
// over a phase.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "control/successive_qdmc.hpp"
#include "test_qdmc_plants.hpp"

namespace {

using biped::control::LinearizationPoint;
using biped::control::OutputKind;
using biped::control::QdmcObjectives;
using biped::control::QdmcSettings;
using biped::control::SampleResult;
using biped::control::SampleStatus;
using biped::control::StepResponseMethod;
using biped::control::SuccessiveQdmc;
using biped::control::testing::DoublePendulumPlant;
using biped::control::testing::coupled_masses;
using biped::control::testing::LinearPlant;
using biped::control::testing::spring_mass;
using Eigen::MatrixXd;
using Eigen::VectorXd;

QdmcObjectives masses_objectives(int P) {
  QdmcObjectives o(2, 2, P);
  o.outputs[0] = {OutputKind::Continuous, 5.0, 0};
  o.outputs[1] = {OutputKind::EndPoint, 20.0, 0};
  o.set_reference(0, 0.3);
  o.set_reference(1, -0.2);
  return o;
}

// The coupled masses' start used by these tests: a displaced state and nonzero inputs.
VectorXd masses_x0() {
  VectorXd x0(4);
  x0 << 0.1, -0.2, 0.3, 0.0;
  return x0;
}
VectorXd masses_u0() {
  VectorXd u(2);
  u << 0.2, -0.1;
  return u;
}

// The double pendulum's problem in the tests below: its tip at 0.6 m at the horizon's end
// (γ 100), its elbow softly held (γ 0.5), from a swinging start.
QdmcObjectives tip_objectives(int P) {
  QdmcObjectives o(2, 2, P);
  o.outputs[0] = {OutputKind::EndPoint, 100.0, 0};
  o.outputs[1] = {OutputKind::Continuous, 0.5, 0};
  o.set_reference(0, 0.6);
  return o;
}
DoublePendulumPlant::PState swinging_pendulum() {
  DoublePendulumPlant::PState x;
  x.x << 0.3, -0.2, 1.5, 0.5;
  return x;
}

TEST(QdmcRefinement, NonlinearStepResponsesOfALinearPlantAreItsStepResponses) {
  // for a linear plant (y(u + δe_j) − y(u))/δ is the unit step response exactly, whatever δ
  const int P = 10;
  QdmcSettings set;
  set.min_horizon = 2;
  const VectorXd x0 = masses_x0();
  VectorXd u = masses_u0();
  QdmcObjectives o = masses_objectives(P);
  LinearPlant p1 = coupled_masses(), p2 = coupled_masses();
  SuccessiveQdmc lin(p1, P, set), nl(p2, P, set);
  nl.set_step_response_method(StepResponseMethod::kNonlinear, 3.0);
  auto x1 = p1.make_state(x0), x2 = p2.make_state(x0);
  ASSERT_EQ(lin.step(*x1, u, o, 0.05, P).status, SampleStatus::Ok);
  ASSERT_EQ(nl.step(*x2, u, o, 0.05, P).status, SampleStatus::Ok);
  const MatrixXd S1 = lin.step_response(), S2 = nl.step_response();
  ASSERT_EQ(S1.cols(), S2.cols());
  EXPECT_LT((S1 - S2).cwiseAbs().maxCoeff(), 1e-10 * S1.cwiseAbs().maxCoeff());
  EXPECT_LT((lin.u_next() - nl.u_next()).norm(), 1e-9);
}

TEST(QdmcRefinement, IterationsChangeNothingWhenTheModelIsExact) {
  // with an exact linear model the planned run is the prediction, so y*_2 = y*_1
  const int P = 12;
  QdmcSettings set;
  set.min_horizon = 2;
  const VectorXd x0 = masses_x0();
  VectorXd u = masses_u0();
  QdmcObjectives o = masses_objectives(P);
  LinearPlant p1 = coupled_masses(), p2 = coupled_masses();
  SuccessiveQdmc one(p1, P, set), three(p2, P, set);
  three.set_iterations(3);
  auto x1 = p1.make_state(x0), x2 = p2.make_state(x0);
  ASSERT_EQ(one.step(*x1, u, o, 0.05, P).status, SampleStatus::Ok);
  ASSERT_EQ(three.step(*x2, u, o, 0.05, P).status, SampleStatus::Ok);
  EXPECT_EQ(three.last_iterations(), 3);
  EXPECT_LT((one.u_next() - three.u_next()).norm(), 1e-9);
}

// The mismatch between what the last QP predicts for the end point and what the nonlinear
// pendulum does when its whole plan is applied open loop.
double plan_mismatch(int iterations) {
  DoublePendulumPlant plant;
  QdmcSettings set;
  set.min_horizon = 1;
  const int P = 25;
  const double dt = 0.02;
  SuccessiveQdmc ctrl(plant, P, set);
  ctrl.set_iterations(iterations);
  QdmcObjectives o(2, 2, P);
  o.outputs[0] = {OutputKind::EndPoint, 100.0, 0};  // tip x (m)
  o.outputs[1] = {OutputKind::Continuous, 0.5, 0};  // elbow (rad)
  o.set_reference(0, 0.6);
  o.set_reference(1, 0.0);
  o.move_suppression.setConstant(0.05);
  DoublePendulumPlant::PState x;
  VectorXd u = VectorXd::Zero(2);
  if (ctrl.step(x, u, o, dt, P).status != SampleStatus::Ok) return INFINITY;
  const VectorXd du = ctrl.solver().moves();
  const double predicted = ctrl.predicted_outputs()(0, P - 1);
  VectorXd uk = u, y(2);
  for (int k = 0; k < P; ++k) {
    uk(0) += du(0 * P + k);
    uk(1) += du(1 * P + k);
    plant.advance(x, uk, dt);
  }
  plant.outputs(x, y);
  return std::fabs(y(0) - predicted);
}

TEST(QdmcRefinement, GaussNewtonIterationsMakeThePlanMatchTheNonlinearRun) {
  // From rest, a 0.6 m tip swing in 0.5 s is far outside the linearization's range: the
  // single QP's plan misses its own prediction by centimetres; refinement converges to a plan
  // whose nonlinear outcome is what the QP predicts.
  const double e1 = plan_mismatch(1), e8 = plan_mismatch(8);
  EXPECT_GT(e1, 1e-2);
  EXPECT_LT(e8, 0.05 * e1);
  EXPECT_LT(e8, 1e-3);
}

TEST(QdmcRefinement, AnInfeasibleQpIsSolvedAgainWithoutOutputLimitsWhenAsked) {
  // spring-mass from rest, |u| <= 1: y >= 0.5 from the first sample is unreachable
  LinearPlant p1 = spring_mass(), p2 = spring_mass(), p3 = spring_mass();
  QdmcSettings set;
  set.min_horizon = 3;
  QdmcObjectives limited(1, 1, 10), free(1, 1, 10);
  for (QdmcObjectives* o : {&limited, &free}) {
    o->outputs[0] = {OutputKind::Continuous, 1.0, 0};
    o->set_reference(0, 0.3);
    o->u_min(0) = -1.0;
    o->u_max(0) = 1.0;
  }
  limited.y_min.setConstant(0.5);
  const VectorXd u = VectorXd::Constant(1, 0.25);
  SuccessiveQdmc held(p1, 10, set), dropped(p2, 10, set), reference(p3, 10, set);
  dropped.set_drop_limits_when_infeasible(true);
  auto x1 = p1.make_state(VectorXd::Zero(2)), x2 = p2.make_state(VectorXd::Zero(2)), x3 = p3.make_state(VectorXd::Zero(2));
  const auto r1 = held.step(*x1, u, limited, 0.05, 10);
  EXPECT_EQ(r1.status, SampleStatus::QpNotSolved);
  EXPECT_FALSE(r1.limits_dropped);
  EXPECT_EQ(held.u_next()(0), 0.25);  // the paper's fallback: inputs held
  const auto r2 = dropped.step(*x2, u, limited, 0.05, 10);
  ASSERT_EQ(r2.status, SampleStatus::Ok);
  EXPECT_TRUE(r2.limits_dropped);
  ASSERT_EQ(reference.step(*x3, u, free, 0.05, 10).status, SampleStatus::Ok);
  EXPECT_NEAR(dropped.u_next()(0), reference.u_next()(0), 1e-12);  // = the QP without limits
  EXPECT_NE(dropped.u_next()(0), 0.25);
  // a feasible QP is untouched by the option
  const auto r3 = dropped.step(*x2, u, free, 0.05, 10);
  EXPECT_FALSE(r3.limits_dropped);
}

TEST(QdmcRefinement, MinimumHorizonCanChangeBetweenSamples) {
  LinearPlant p = coupled_masses();
  QdmcSettings set;
  set.min_horizon = 3;
  SuccessiveQdmc ctrl(p, 12, set);
  EXPECT_EQ(ctrl.solver().effective_horizon(1), 3);
  EXPECT_TRUE(ctrl.set_min_horizon(1));
  EXPECT_EQ(ctrl.solver().effective_horizon(1), 1);
  EXPECT_FALSE(ctrl.set_min_horizon(0));
  EXPECT_FALSE(ctrl.set_min_horizon(13));
  EXPECT_EQ(ctrl.solver().effective_horizon(1), 1);
}


// The paper's scheme (`paper`) and a variant of it (`variant`, set by the test) on two copies of
// the coupled masses from the same start, in lockstep, for the variants that are exact for a
// linear plant. step(k) runs sample k (horizon P0 − k) on both: both solve, their free responses
// agree to 1e-9 and their moves to 1e-8; then it applies the moves.
struct MassesInLockstep {
  static constexpr int kP0 = 14;
  static constexpr double kDt = 0.05;
  static QdmcSettings settings() {
    QdmcSettings set;
    set.min_horizon = 2;
    return set;
  }
  LinearPlant p1 = coupled_masses(), p2 = coupled_masses();
  SuccessiveQdmc paper{p1, kP0, settings()}, variant{p2, kP0, settings()};
  std::unique_ptr<LinearPlant::LinState> x1 = p1.make_state(masses_x0()), x2 = p2.make_state(masses_x0());
  VectorXd u1 = masses_u0(), u2 = masses_u0();

  void step(int k, SampleResult& r1, SampleResult& r2) {
    const int P = kP0 - k;
    QdmcObjectives o = masses_objectives(P);
    variant.set_outputs_unchanged(true);
    r1 = paper.step(*x1, u1, o, kDt, P);
    r2 = variant.step(*x2, u2, o, kDt, P);
    ASSERT_EQ(r1.status, SampleStatus::Ok) << k;
    ASSERT_EQ(r2.status, SampleStatus::Ok) << k;
    const MatrixXd f1 = paper.free_response(), f2 = variant.free_response();
    ASSERT_EQ(f1.cols(), f2.cols());
    EXPECT_LT((f1 - f2).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + f1.cwiseAbs().maxCoeff())) << k;
    EXPECT_LT((paper.u_next() - variant.u_next()).norm(), 1e-8) << k;
    u1 = paper.u_next();
    u2 = variant.u_next();
    ASSERT_TRUE(p1.advance(*x1, u1, kDt));
    ASSERT_TRUE(p2.advance(*x2, u2, kDt));
  }
  // The variant's next sample (horizon P) when the outputs changed (the caller says so), and
  // then with inputs that are not the move it returned.
  void fallbacks(int P, SampleResult& changed, SampleResult& moved) {
    QdmcObjectives o = masses_objectives(P);
    variant.set_outputs_unchanged(false);
    changed = variant.step(*x2, u2, o, kDt, P);
    variant.set_outputs_unchanged(true);
    u2 = variant.u_next();
    u2[0] += 1e-3;
    moved = variant.step(*x2, u2, o, kDt, P);
  }
};

TEST(QdmcRefinement, FreeResponseReuseIsExactForALinearPlant) {
  // For an exactly discretized linear plant the last prediction with its applied move, shifted
  // by a sample, is the next free response, and the output error it makes is 0: with refresh
  // 5 samples 1-4 of each five reuse it, and free responses and moves agree with integrating
  // at every sample; the fifth integrates (at most refresh - 1 reuses in a row).
  MassesInLockstep m;
  m.variant.set_free_response_refresh(5);
  int reused = 0;
  for (int k = 0; k < 11; ++k) {
    SampleResult r1, r2;
    ASSERT_NO_FATAL_FAILURE(m.step(k, r1, r2));
    EXPECT_FALSE(r1.free_response_reused);
    EXPECT_EQ(r2.free_response_reused, k % 5 != 0) << k;
    reused += r2.free_response_reused;
  }
  EXPECT_EQ(reused, 8);
  // outputs changed (the caller says so), or inputs that are not the returned move: integrate
  SampleResult changed, moved;
  m.fallbacks(MassesInLockstep::kP0 - 11, changed, moved);
  EXPECT_FALSE(changed.free_response_reused);
  EXPECT_FALSE(moved.free_response_reused);
}

TEST(QdmcRefinement, FreeResponseAlongTheLastPlanIsTheHeldOneForALinearPlant) {
  // For an exactly discretized linear plant the run along the last plan less its linear
  // response is the held-input free response: every sample after the first starts from the
  // plan, and free responses and moves agree with the paper's held inputs to rounding. When
  // the outputs change or the inputs are not the returned move, it holds the inputs again.
  MassesInLockstep m;
  m.variant.set_free_response_along_last_plan(true);
  for (int k = 0; k < 13; ++k) {  // P down to 1: past P_min the plan's end point is held 2 ahead
    SampleResult r1, r2;
    ASSERT_NO_FATAL_FAILURE(m.step(k, r1, r2));
    EXPECT_FALSE(r1.free_response_along_plan);
    EXPECT_EQ(r2.free_response_along_plan, k > 0) << k;
  }
  SampleResult changed, moved;
  m.fallbacks(1, changed, moved);
  EXPECT_FALSE(changed.free_response_along_plan);
  EXPECT_FALSE(moved.free_response_along_plan);
}

TEST(QdmcRefinement, FreeResponseAlongTheLastPlanFollowsThePlanOnANonlinearPlant) {
  // On the double pendulum the held-input free response and the one along the last plan
  // differ, and the latter's prediction at the plan's own moves is the nonlinear run along
  // them: y* + A Δu_b equals the run, which the held-input y* + A Δu_b does not. (This test,
  // not the linear one, checks that the base is the plan shifted by one sample: on a linear
  // plant any base inputs give the held-input free response.)
  DoublePendulumPlant p1, p2;
  QdmcSettings set;
  set.min_horizon = 2;
  const int P0 = 20;
  const double dt = 0.02;
  SuccessiveQdmc held(p1, P0, set), plan(p2, P0, set);
  plan.set_free_response_along_last_plan(true);
  DoublePendulumPlant::PState x = swinging_pendulum();
  VectorXd u = VectorXd::Zero(2);
  QdmcObjectives o = tip_objectives(P0);
  plan.set_outputs_unchanged(true);
  ASSERT_EQ(plan.step(x, u, o, dt, P0).status, SampleStatus::Ok);
  const VectorXd du = plan.solver().moves();  // one move per sample, input-major
  const int nb = static_cast<int>(du.size()) / 2;
  ASSERT_EQ(nb, P0);
  u = plan.u_next();
  ASSERT_TRUE(p2.advance(x, u, dt));
  // the next sample's base: the rest of that plan, its inputs u_b(m) = u + Σ_{1 ≤ b ≤ m+1} Δu_b
  MatrixXd ub(2, P0 - 1);
  VectorXd acc = u;
  for (int m = 0; m < P0 - 1; ++m) {
    acc(0) += du(0 * nb + m + 1);
    acc(1) += du(1 * nb + m + 1);
    ub.col(m) = acc;
  }
  QdmcObjectives o2 = tip_objectives(P0 - 1);
  const auto r = plan.step(x, u, o2, dt, P0 - 1);
  ASSERT_EQ(r.status, SampleStatus::Ok);
  ASSERT_TRUE(r.free_response_along_plan);
  const MatrixXd y_plan = plan.free_response();
  const MatrixXd S = plan.step_response();
  // the nonlinear run along the base inputs, independently on a copy of the state
  DoublePendulumPlant::PState xr = x;
  MatrixXd run(2, P0 - 1);
  VectorXd y(2);
  for (int m = 0; m < P0 - 1; ++m) {
    ASSERT_TRUE(p1.advance(xr, ub.col(m), dt));
    p1.outputs(xr, y);
    run.col(m) = y;
  }
  // y* + Σ_{j ≤ m} S_{m−j+1} Δu_b(j) against the run
  MatrixXd pred = y_plan;
  for (int j = 0; j < P0 - 1; ++j) {
    const VectorXd d = ub.col(j) - (j == 0 ? u : VectorXd(ub.col(j - 1)));
    for (int m = j; m < P0 - 1; ++m) pred.col(m) += S.middleCols((m - j) * 2, 2) * d;
  }
  EXPECT_LT((pred - run).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + run.cwiseAbs().maxCoeff()));
  // the paper's held-input free response from the same state is another one
  held.set_outputs_unchanged(true);
  ASSERT_EQ(held.step(x, u, o2, dt, P0 - 1).status, SampleStatus::Ok);
  EXPECT_GT((held.free_response() - y_plan).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(QdmcRefinement, FreeResponseReuseCorrectsByTheOutputError) {
  // a state disturbed between samples (not what the last prediction saw): the reused free
  // response is the shifted prediction plus the present output error, so its first sample's
  // error against the integrated one is second order in the disturbance's dynamics only
  QdmcSettings set;
  set.min_horizon = 2;
  const int P = 12;
  const VectorXd x0 = masses_x0();
  VectorXd u = masses_u0();
  LinearPlant p = coupled_masses(), q = coupled_masses();
  SuccessiveQdmc reuse(p, P, set), every(q, P, set);
  reuse.set_free_response_refresh(3);
  auto x = p.make_state(x0);
  QdmcObjectives o = masses_objectives(P);
  reuse.set_outputs_unchanged(true);
  ASSERT_EQ(reuse.step(*x, u, o, 0.05, P).status, SampleStatus::Ok);
  u = reuse.u_next();
  ASSERT_TRUE(p.advance(*x, u, 0.05));
  VectorXd y0(2), y1(2);
  p.outputs(*x, y0);
  // disturb the positions: a constant output offset that a pure shift would miss
  auto& xs = static_cast<LinearPlant::LinState&>(*x);
  xs.x[0] += 0.01;
  p.outputs(*x, y1);
  QdmcObjectives o2 = masses_objectives(P - 1);
  const auto r = reuse.step(*x, u, o2, 0.05, P - 1);
  ASSERT_TRUE(r.free_response_reused);
  auto xq = q.make_state(xs.x);
  ASSERT_EQ(every.step(*xq, u, o2, 0.05, P - 1).status, SampleStatus::Ok);
  // the first reused sample carries the measured offset y1 - y0 (to first order)
  const MatrixXd fr = reuse.free_response(), fe = every.free_response();
  EXPECT_LT((fr.col(0) - fe.col(0)).norm(), 0.5 * (y1 - y0).norm());
  EXPECT_GT((y1 - y0).norm(), 1e-3);
}


TEST(QdmcRefinement, OutputJacobiansAlongTheFreeResponse) {
  // a linear plant's C is the same everywhere: nothing changes
  {
    QdmcSettings set;
    set.min_horizon = 2;
    const int P = 10;
    const VectorXd x0 = masses_x0();
    const VectorXd u = masses_u0();
    QdmcObjectives o = masses_objectives(P);
    LinearPlant p1 = coupled_masses(), p2 = coupled_masses();
    SuccessiveQdmc at(p1, P, set), along(p2, P, set);
    along.set_output_jacobian_along_free_response(true);
    auto x1 = p1.make_state(x0), x2 = p2.make_state(x0);
    ASSERT_EQ(at.step(*x1, u, o, 0.05, P).status, SampleStatus::Ok);
    ASSERT_EQ(along.step(*x2, u, o, 0.05, P).status, SampleStatus::Ok);
    EXPECT_LT((at.step_response() - along.step_response()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((at.u_next() - along.u_next()).norm(), 1e-12);
  }
  // the pendulum's tip position turns with the arm: S_i = C(x*_i) W_i, x*_i the free
  // response's i-th state (advanced here on a copy), W_i from the ZOH at x(k)
  DoublePendulumPlant plant;
  QdmcSettings set;
  set.min_horizon = 1;
  const int P = 12;
  const double dt = 0.02;
  SuccessiveQdmc ctrl(plant, P, set), ref(plant, P, set);
  ctrl.set_output_jacobian_along_free_response(true);
  QdmcObjectives o = tip_objectives(P);
  DoublePendulumPlant::PState x = swinging_pendulum();
  const VectorXd u = VectorXd::Constant(2, 0.5);
  ASSERT_EQ(ref.step(x, u, o, dt, P).status, SampleStatus::Ok);
  ASSERT_EQ(ctrl.step(x, u, o, dt, P).status, SampleStatus::Ok);
  const MatrixXd S = ctrl.step_response(), S0 = ref.step_response();
  const MatrixXd Phi = ref.Phi(), Gamma = ref.Gamma();
  MatrixXd W = Gamma, A(4, 4), B(4, 2), C(2, 4);
  DoublePendulumPlant::PState xs = x;
  double turned = 0.0;
  for (int i = 0; i < P; ++i) {
    ASSERT_TRUE(plant.advance(xs, u, dt));
    plant.linearize(xs, u, A, B, C);
    const MatrixXd Si = C * W;
    EXPECT_LT((S.middleCols(2 * i, 2) - Si).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + Si.cwiseAbs().maxCoeff())) << i;
    turned = std::max(turned, (S.middleCols(2 * i, 2) - S0.middleCols(2 * i, 2)).cwiseAbs().maxCoeff());
    W = Phi * W + Gamma;
  }
  EXPECT_GT(turned, 1e-4);  // the along-the-response S differs from C(x(k)) W_i
}

TEST(QdmcRefinement, LinearizationAtThePhaseStartIsKeptForThePhase) {
  // the pendulum's linearization depends on its state: the phase's kept model (kPhaseStart)
  // is the fresh one at the phase's first sample, then the same S_i truncated to the shorter
  // horizon while the arm moves on, until the next phase start or a change of outputs
  DoublePendulumPlant plant;
  QdmcSettings set;
  set.min_horizon = 1;
  const int P = 12;
  const double dt = 0.02;
  SuccessiveQdmc kept(plant, P, set), fresh(plant, P, set);
  QdmcObjectives o = tip_objectives(P);
  DoublePendulumPlant::PState x = swinging_pendulum();
  VectorXd u = VectorXd::Constant(2, 0.5);
  const int nu = 2;
  kept.set_outputs_unchanged(false);  // a new phase: new outputs
  kept.set_linearization_point(LinearizationPoint::kPhaseStart, /*phase_start=*/true);
  ASSERT_EQ(kept.step(x, u, o, dt, P).status, SampleStatus::Ok);
  ASSERT_EQ(fresh.step(x, u, o, dt, P).status, SampleStatus::Ok);
  EXPECT_EQ((kept.step_response() - fresh.step_response()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((kept.u_next() - fresh.u_next()).cwiseAbs().maxCoeff(), 0.0);
  const MatrixXd S0 = kept.step_response();
  const double growth0 = kept.step(x, u, o, dt, P).linear_growth_per_s;  // the same sample again
  double moved = 0.0;
  for (int k = 1; k < 6; ++k) {
    u = kept.u_next();
    ASSERT_TRUE(plant.advance(x, u, dt));
    kept.set_outputs_unchanged(true);
    kept.set_linearization_point(LinearizationPoint::kPhaseStart, /*phase_start=*/false);
    const auto r = kept.step(x, u, o, dt, P - k);
    ASSERT_EQ(r.status, SampleStatus::Ok) << k;
    ASSERT_EQ(fresh.step(x, u, o, dt, P - k).status, SampleStatus::Ok) << k;
    EXPECT_EQ(kept.step_response().cols(), nu * (P - k));
    EXPECT_EQ((kept.step_response() - S0.leftCols(nu * (P - k))).cwiseAbs().maxCoeff(), 0.0) << k;
    EXPECT_EQ(r.linear_growth_per_s, growth0) << k;  // the kept model's
    moved = std::max(moved, (fresh.step_response() - S0.leftCols(nu * (P - k))).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(moved, 1e-3);  // the model at x(k) is another: the test can tell them apart
  // outputs changed within the phase: the model is taken again, at the phase's first state
  // and inputs (here the outputs are the same, so it is the phase's model again)
  kept.set_outputs_unchanged(false);
  kept.set_linearization_point(LinearizationPoint::kPhaseStart, false);
  ASSERT_EQ(kept.step(x, u, o, dt, 4).status, SampleStatus::Ok);
  EXPECT_LT((kept.step_response() - S0.leftCols(nu * 4)).cwiseAbs().maxCoeff(), 1e-12);
  // a new phase start takes a new one too; kEverySample is the fresh model at every sample
  ASSERT_TRUE(plant.advance(x, u, dt));
  for (const bool start : {true, false}) {
    kept.set_outputs_unchanged(true);
    kept.set_linearization_point(start ? LinearizationPoint::kPhaseStart : LinearizationPoint::kEverySample, start);
    ASSERT_EQ(kept.step(x, u, o, dt, 3).status, SampleStatus::Ok);
    ASSERT_EQ(fresh.step(x, u, o, dt, 3).status, SampleStatus::Ok);
    EXPECT_EQ((kept.step_response() - fresh.step_response()).cwiseAbs().maxCoeff(), 0.0) << start;
    ASSERT_TRUE(plant.advance(x, u, dt));
  }
}

}  // namespace
