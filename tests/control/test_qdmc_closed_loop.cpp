// Closed-loop tests of SuccessiveQdmc (control/successive_qdmc.hpp) on linear plants (the
// model is then exact) and on a nonlinear torque-driven double pendulum (successive
// linearization).  Each loop: x(k) → step() → apply u(k) to the plant for one sample.
#include "control/successive_qdmc.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <string>

#include "test_qdmc_plants.hpp"

namespace {

using biped::control::doubling_blocks;
using biped::control::OutputKind;
using biped::control::QdmcObjectives;
using biped::control::QdmcSettings;
using biped::control::QdmcVariables;
using biped::control::QpStatus;
using biped::control::SampleResult;
using biped::control::SampleStatus;
using biped::control::SuccessiveQdmc;
using biped::control::testing::DoublePendulumPlant;
using biped::control::testing::coupled_masses;
using biped::control::testing::LinearPlant;
using biped::control::testing::spring_mass;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// double integrator (A_c singular): y = position (m), u = force on 1 kg (N)
LinearPlant double_integrator() {
  MatrixXd A(2, 2), B(2, 1), C(1, 2);
  A << 0, 1, 0, 0;
  B << 0, 1;
  C << 1, 0;
  return LinearPlant(A, B, C);
}

struct Loop {
  VectorXd u_max_seen, u_min_seen;
  int not_ok = 0;
};

// Runs `samples` samples with horizon P(k); returns the final outputs.
template <class PFn>
VectorXd run(LinearPlant& plant, SuccessiveQdmc& ctrl, QdmcObjectives& o, double dt, int samples,
             PFn P_of, Loop& loop) {
  auto x = plant.make_state(VectorXd::Zero(plant.num_states()));
  VectorXd u = VectorXd::Zero(plant.num_inputs()), y(plant.num_outputs());
  loop.u_max_seen = VectorXd::Constant(u.size(), -1e300);
  loop.u_min_seen = VectorXd::Constant(u.size(), 1e300);
  for (int k = 0; k < samples; ++k) {
    const SampleResult r = ctrl.step(*x, u, o, dt, P_of(k));
    if (r.status != SampleStatus::Ok) ++loop.not_ok;
    u = ctrl.u_next();
    loop.u_max_seen = loop.u_max_seen.cwiseMax(u);
    loop.u_min_seen = loop.u_min_seen.cwiseMin(u);
    plant.advance(*x, u, dt);
  }
  plant.outputs(*x, y);
  return y;
}

// A sample reports its linearization's fastest mode and its QP's condition: an unstable
// first-order plant y' = σ y + u (σ = 20/s) beside a stable one (−3/s) gives max Re λ = 20/s,
// and the condition estimate brackets the Hessian's own condition number. A longer horizon
// lets the unstable mode grow further in the step responses (e^{σ P Δt}): the condition rises.
TEST(QdmcLinear, SampleReportsItsFastestModeAndItsConditioning) {
  MatrixXd A(2, 2), B(2, 2), C(2, 2);
  A << 20, 0, 0, -3;
  B.setIdentity();
  C.setIdentity();
  LinearPlant plant(A, B, C);
  SuccessiveQdmc ctrl(plant, 40, QdmcSettings{});
  QdmcObjectives o(2, 2, 40);
  o.outputs[0] = {OutputKind::Continuous, 10.0, 0};
  o.outputs[1] = {OutputKind::EndPoint, 10.0, 0};
  o.set_reference(0, 0.1);
  o.set_reference(1, 0.1);
  auto x = plant.make_state(VectorXd::Zero(2));
  const VectorXd u = VectorXd::Zero(2);
  double last = 0.0;
  for (int P : {5, 20, 40}) {
    const SampleResult r = ctrl.step(*x, u, o, 0.01, P);
    ASSERT_EQ(r.status, SampleStatus::Ok) << P;
    EXPECT_NEAR(r.linear_growth_per_s, 20.0, 1e-9) << P;
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(MatrixXd(ctrl.solver().hessian()));
    const double cond = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
    const double n = static_cast<double>(ctrl.solver().hessian().rows());
    EXPECT_GE(r.qdmc.qp.condition_estimate, cond * (1 - 1e-6)) << P;
    EXPECT_LE(r.qdmc.qp.condition_estimate, n * n * cond * (1 + 1e-6)) << P;
    EXPECT_GT(r.qdmc.qp.condition_estimate, last) << P;
    last = r.qdmc.qp.condition_estimate;
  }
}

TEST(QdmcLinear, SisoContinuousTracksReference) {
  LinearPlant plant = spring_mass();
  QdmcSettings set;
  set.min_horizon = 3;
  SuccessiveQdmc ctrl(plant, 20, set);
  QdmcObjectives o(1, 1, 20);
  o.outputs[0] = {OutputKind::Continuous, 10.0, 0};
  o.set_reference(0, 1.0);
  o.move_suppression(0) = 0.1;
  Loop loop;
  const VectorXd y = run(plant, ctrl, o, 0.05, 200, [](int) { return 20; }, loop);
  EXPECT_EQ(loop.not_ok, 0);
  EXPECT_NEAR(y(0), 1.0, 1e-3);  // moves formulation: no offset (steady input is free)
}

TEST(QdmcLinear, MimoContinuousTracksReference) {
  for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
    LinearPlant plant = coupled_masses();
    QdmcSettings set;
    set.min_horizon = 3;
    set.variables = vars;
    set.block_lengths = doubling_blocks(6);
    SuccessiveQdmc ctrl(plant, 25, set);
    QdmcObjectives o(2, 2, 25);
    o.outputs[0] = {OutputKind::Continuous, 10.0, 0};
    o.outputs[1] = {OutputKind::Continuous, 10.0, 0};
    o.set_reference(0, 1.0);
    o.set_reference(1, -0.5);
    o.move_suppression.setConstant(0.1);
    Loop loop;
    const VectorXd y = run(plant, ctrl, o, 0.05, 200, [](int) { return 25; }, loop);
    EXPECT_EQ(loop.not_ok, 0);
    EXPECT_NEAR(y(0), 1.0, 1e-3);
    EXPECT_NEAR(y(1), -0.5, 1e-3);
  }
}

TEST(QdmcLinear, EndPointReachedAtEndOfShrinkingHorizon) {
  // from rest to 1 m in 1 s (25 samples of 40 ms); P = 25 − k shrinks to 1 (P_min = 1)
  for (bool blocked : {false, true}) {
    LinearPlant plant = double_integrator();
    QdmcSettings set;
    set.min_horizon = 1;
    if (blocked) set.block_lengths = doubling_blocks(8);
    SuccessiveQdmc ctrl(plant, 25, set);
    QdmcObjectives o(1, 1, 25);
    o.outputs[0] = {OutputKind::EndPoint, 100.0, 0};
    o.set_reference(0, 1.0);
    o.move_suppression(0) = 0.05;
    Loop loop;
    const VectorXd y = run(plant, ctrl, o, 0.04, 25, [](int k) { return 25 - k; }, loop);
    EXPECT_EQ(loop.not_ok, 0);
    EXPECT_NEAR(y(0), 1.0, 1e-3) << (blocked ? "blocked" : "unblocked");  // 1e-3 of the step
  }
}

TEST(QdmcLinear, EndPointHeldAtMinimumHorizonAfterOverrun) {
  // the phase outlasts its plan: P runs 20 … 1, 0, −1, … −40; with P_min = 5 the end point
  // recedes 5 samples ahead and the output settles on the target (mass–spring–damper)
  LinearPlant plant = spring_mass();
  QdmcSettings set;
  set.min_horizon = 5;
  SuccessiveQdmc ctrl(plant, 20, set);
  QdmcObjectives o(1, 1, 20);
  o.outputs[0] = {OutputKind::EndPoint, 100.0, 0};
  o.set_reference(0, 0.5);
  o.move_suppression(0) = 0.05;
  Loop loop;
  const VectorXd y = run(plant, ctrl, o, 0.05, 60, [](int k) { return 20 - k; }, loop);
  EXPECT_EQ(loop.not_ok, 0);
  EXPECT_NEAR(y(0), 0.5, 1e-3);
}

TEST(QdmcLinear, InputLimitsHoldAtEveryStep) {
  for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
    for (bool blocked : {false, true}) {
      LinearPlant plant = spring_mass();
      QdmcSettings set;
      set.min_horizon = 3;
      set.variables = vars;
      if (blocked) set.block_lengths = doubling_blocks(6);
      SuccessiveQdmc ctrl(plant, 20, set);
      QdmcObjectives o(1, 1, 20);
      o.outputs[0] = {OutputKind::Continuous, 10.0, 0};
      o.set_reference(0, 0.4);  // steady force 1.6 N, transient wants more
      o.move_suppression(0) = 0.02;
      o.u_min(0) = -2.0;
      o.u_max(0) = 2.0;
      o.du_min(0) = -0.5;
      o.du_max(0) = 0.5;
      auto x = plant.make_state(VectorXd::Zero(2));
      VectorXd u = VectorXd::Zero(1), y(1);
      double u_hi = -1e300, u_lo = 1e300;
      for (int k = 0; k < 150; ++k) {
        const SampleResult r = ctrl.step(*x, u, o, 0.05, 20);
        ASSERT_EQ(r.status, SampleStatus::Ok) << r.qdmc.message;
        const VectorXd u_new = ctrl.u_next();
        EXPECT_LE(u_new(0), 2.0 + 1e-9);
        EXPECT_GE(u_new(0), -2.0 - 1e-9);
        EXPECT_LE(std::abs(u_new(0) - u(0)), 0.5 + 1e-9);
        u_hi = std::max(u_hi, u_new(0));
        u_lo = std::min(u_lo, u_new(0));
        u = u_new;
        plant.advance(*x, u, 0.05);
      }
      EXPECT_GT(u_hi, 2.0 - 1e-6);  // the limit was active
      plant.outputs(*x, y);
      EXPECT_NEAR(y(0), 0.4, 1e-3);
    }
  }
}

TEST(QdmcLinear, InfeasibleOutputLimitIsAStatus) {
  LinearPlant plant = spring_mass();
  QdmcSettings set;
  set.min_horizon = 3;
  SuccessiveQdmc ctrl(plant, 10, set);
  QdmcObjectives o(1, 1, 10);
  o.outputs[0] = {OutputKind::Continuous, 1.0, 0};
  o.u_min(0) = -1.0;
  o.u_max(0) = 1.0;
  o.y_min.setConstant(0.5);  // unreachable within one sample from rest with |u| ≤ 1
  auto x = plant.make_state(VectorXd::Zero(2));
  const VectorXd u = VectorXd::Constant(1, 0.25);
  const SampleResult r = ctrl.step(*x, u, o, 0.05, 10);
  EXPECT_EQ(r.status, SampleStatus::QpNotSolved);
  EXPECT_EQ(r.qdmc.status, QpStatus::Infeasible);
  EXPECT_EQ(ctrl.u_next()(0), 0.25);  // inputs held
  EXPECT_NE(std::string(r.qdmc.message).find("infeasible"), std::string::npos) << r.qdmc.message;
}

TEST(QdmcLinear, AdvanceFailureIsAStatus) {
  LinearPlant plant = spring_mass();
  SuccessiveQdmc ctrl(plant, 10, {});
  QdmcObjectives o(1, 1, 10);
  o.outputs[0] = {OutputKind::Continuous, 1.0, 0};
  auto x = plant.make_state(VectorXd::Zero(2));
  plant.fail_after = 3;
  const SampleResult r = ctrl.step(*x, VectorXd::Constant(1, 0.5), o, 0.05, 10);
  EXPECT_EQ(r.status, SampleStatus::AdvanceFailed);
  EXPECT_EQ(r.free_response_samples, 3);
  EXPECT_NE(std::string(r.qdmc.message).find("injected failure"), std::string::npos);
  EXPECT_EQ(ctrl.u_next()(0), 0.5);
}

TEST(QdmcLinear, FreeResponseAndPredictionAreConsistent) {
  // with an exact linear model the predicted outputs of the applied plan equal the plant's
  // outputs when the whole plan is applied open loop
  LinearPlant plant = coupled_masses();
  QdmcSettings set;
  set.min_horizon = 2;
  SuccessiveQdmc ctrl(plant, 12, set);
  QdmcObjectives o(2, 2, 12);
  o.outputs[0] = {OutputKind::Continuous, 5.0, 0};
  o.outputs[1] = {OutputKind::EndPoint, 20.0, 0};
  o.set_reference(0, 0.3);
  o.set_reference(1, -0.2);
  VectorXd x0(4);
  x0 << 0.1, -0.2, 0.3, 0.0;
  auto x = plant.make_state(x0);
  VectorXd u(2);
  u << 0.2, -0.1;
  ASSERT_EQ(ctrl.step(*x, u, o, 0.05, 12).status, SampleStatus::Ok);
  const VectorXd du = ctrl.solver().moves();
  const MatrixXd Yp = ctrl.predicted_outputs();
  VectorXd y(2), uk = u;
  for (int k = 0; k < 12; ++k) {
    uk(0) += du(0 * 12 + k);
    uk(1) += du(1 * 12 + k);
    plant.advance(*x, uk, 0.05);
    plant.outputs(*x, y);
    EXPECT_LT((y - Yp.col(k)).norm(), 1e-12) << "sample " << k + 1;
  }
}

// ---- nonlinear: double pendulum ----------------------------------------------------------

TEST(QdmcPendulum, FiniteDifferenceJacobianMatchesDynamics) {
  // Taylor test of the test plant's FD Jacobians at a generic state: the remainder
  // ‖f(x+εδ, τ+εδτ) − f − ε(A δ + B δτ)‖ must shrink like ε² (like ε if A or B were wrong)
  DoublePendulumPlant p;
  DoublePendulumPlant::PState s;
  s.x << 0.3, -0.7, 0.5, -1.2;
  const Eigen::Vector2d tau(0.8, -0.4);
  MatrixXd A(4, 4), B(4, 2), C(2, 4);
  p.linearize(s, tau, A, B, C);
  const Eigen::Vector4d dx(1.0, -2.0, 3.0, 1.0);
  const Eigen::Vector2d dtau(1.0, 2.0);
  auto remainder = [&](double eps) {
    const Eigen::Vector4d lin = p.f(s.x, tau) + eps * (A * dx + B * dtau);
    return (p.f(s.x + eps * dx, tau + eps * dtau) - lin).norm();
  };
  const double r1 = remainder(1e-3), r2 = remainder(1e-4);
  EXPECT_GT(r1 / r2, 80.0);  // ≈ 100 for a correct Jacobian
  EXPECT_GT(remainder(1e-2) / r1, 80.0);
  auto y_remainder = [&](double eps) {
    return (p.y_of(s.x + eps * dx) - p.y_of(s.x) - eps * C * dx).norm();
  };
  EXPECT_GT(y_remainder(1e-3) / y_remainder(1e-4), 80.0);
}

TEST(QdmcPendulum, EndPointTipPositionFromRestInOneSecond) {
  // from rest hanging down, the tip's x position to 0.6 m at t = 1 s (50 samples of 20 ms,
  // shrinking horizon, P_min = 1) while a continuous objective keeps the elbow straight-ish.
  // Successive linearization: re-linearized every sample.  Tolerance 0.1 mm (observed
  // 1e-6 m): what is left is the end-point residual λ² / (γ²‖a‖² + λ²) of the last solves
  // and the linearization error of the last sample.  (With P_min = 3 or 5 the end point
  // recedes past t = 1 s over the last samples and the tip is 5 or 9 mm short at 1 s: that
  // is the minimum horizon's trade, see qdmc.hpp.)
  DoublePendulumPlant plant;
  QdmcSettings set;
  set.min_horizon = 1;
  const int P0 = 50;
  const double dt = 0.02;
  SuccessiveQdmc ctrl(plant, P0, set);
  QdmcObjectives o(2, 2, P0);
  o.outputs[0] = {OutputKind::EndPoint, 100.0, 0};   // tip x, 1/m
  o.outputs[1] = {OutputKind::Continuous, 0.5, 0};   // elbow angle, 1/rad
  o.set_reference(0, 0.6);
  o.set_reference(1, 0.0);
  o.move_suppression.setConstant(0.05);  // 1/(N m)
  o.u_min.setConstant(-40.0);
  o.u_max.setConstant(40.0);
  DoublePendulumPlant::PState x;
  VectorXd u = VectorXd::Zero(2), y(2);
  for (int k = 0; k < P0; ++k) {
    const SampleResult r = ctrl.step(x, u, o, dt, P0 - k);
    ASSERT_EQ(r.status, SampleStatus::Ok) << "sample " << k << ": " << r.qdmc.message;
    u = ctrl.u_next();
    ASSERT_TRUE(plant.advance(x, u, dt));
  }
  plant.outputs(x, y);
  EXPECT_NEAR(y(0), 0.6, 1e-4);
}

}  // namespace
