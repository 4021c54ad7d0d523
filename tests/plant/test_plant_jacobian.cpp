// The plant's CVODE options of README "Speed": the analytic Jacobian it hands CVODE
// (IntegratorSettings::jacobian = kAnalytic) against central differences of the very
// right-hand side CVODE integrates (Plant::rhs), in flight, at heel contact, sliding and on
// both feet, with the joints' springs, dampers and a range-of-motion stop active and a
// passive joint with a stance variant; and that the analytic Jacobian and the continuation
// across advance() calls change the integration only within its tolerances.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "model/dynamics.hpp"
#include "plant/linearize.hpp"
#include "plant/newton_schur.hpp"
#include "plant/plant.hpp"

using namespace biped;
using model::ContactMode;
using model::kNq;
using model::kNx;
using XVec = Eigen::Matrix<double, kNx, 1>;
using XMat = Eigen::Matrix<double, kNx, kNx>;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct Case {
  std::string name;
  XVec x;
  model::ContactState cs;
};

// The default model with the right knee passive and locked in stance (a stance variant),
// so that every kind of passive term enters the Jacobian.
model::Model test_model() {
  model::Model m = model::default_model();
  auto& knee = m.joints[model::kKneeR];
  knee.actuated = false;
  knee.has_stance_variant = true;
  knee.stance = {400.0, 20.0};
  return m;
}

// A walking-like posture at rest-ish rates; `drop` lowers the hip so that the lowest contact
// point is `drop` below the ground (negative: above it).
XVec posture(const model::Model& m, double foot_r_deg, double drop, double hip_vx) {
  model::VecQd q = model::standing_posture(m, 0.0);
  q[model::kPhiTrunk] = 3.0 * kDeg;
  q[model::kPhiThighL] = -20.0 * kDeg;  // left leg swung back, its foot off the ground
  q[model::kPhiShankL] = -45.0 * kDeg;
  q[model::kPhiFootL] = -30.0 * kDeg;
  q[model::kPhiFootR] = foot_r_deg * kDeg;
  q[model::kPhiThighR] = 4.0 * kDeg;
  // right knee hyperextended by 5°: the stop (range −140°…0°) acts, 3° past its smoothed corner
  q[model::kPhiShankR] = q[model::kPhiThighR] + 5.0 * kDeg;
  double lowest = 1e9;
  for (int c = 0; c < model::kNumContacts; ++c) lowest = std::fmin(lowest, model::contact_point_position(m, q, c).y());
  q[model::kHipY] -= lowest + drop;
  model::VecQd qd;
  qd << hip_vx, -0.02, 0.3, -0.4, 0.5, 0.2, 1.5, -2.0, 0.8;
  XVec x;
  x << q, qd;
  return x;
}

// Points below the ground touch in `mode` (stick anchors 2 mm behind them), the others fly.
model::ContactState contacts(const model::Model& m, const XVec& x, ContactMode mode) {
  model::ContactState cs;
  const model::VecQd q = x.head<kNq>();
  for (int c = 0; c < model::kNumContacts; ++c) {
    const Eigen::Vector2d p = model::contact_point_position(m, q, c);
    cs.mode[c] = p.y() < 0.0 ? mode : ContactMode::kAir;
    cs.anchor_x[c] = p.x() - 0.002;
    cs.anchor_y[c] = p.y();
  }
  return cs;
}

std::vector<Case> cases(const model::Model& m) {
  std::vector<Case> v;
  {
    const XVec x = posture(m, 0.0, -0.05, 0.8);
    v.push_back({"flight", x, contacts(m, x, ContactMode::kStick)});
  }
  {
    const XVec x = posture(m, 15.0, 0.004, 0.05);  // toes up: the right heel alone
    v.push_back({"heel contact", x, contacts(m, x, ContactMode::kStick)});
  }
  {
    const XVec x = posture(m, 0.0, 0.004, 0.3);  // flat right foot, both points
    v.push_back({"sliding", x, contacts(m, x, ContactMode::kSlideForward)});
  }
  {
    XVec x = posture(m, 0.0, 0.0, 0.05);
    // both feet flat under the hip: the left leg as the right (its knee in the stop too)
    x[model::kPhiThighL] = x[model::kPhiThighR];
    x[model::kPhiShankL] = x[model::kPhiShankR];
    x[model::kPhiFootL] = x[model::kPhiFootR];
    double lowest = 1e9;
    for (int c = 0; c < model::kNumContacts; ++c)
      lowest = std::fmin(lowest, model::contact_point_position(m, x.head<kNq>().eval(), c).y());
    x[model::kHipY] -= lowest + 0.004;
    v.push_back({"both feet", x, contacts(m, x, ContactMode::kStick)});
  }
  return v;
}

int touching(const model::ContactState& cs) {
  int n = 0;
  for (auto mode : cs.mode) n += mode != ContactMode::kAir;
  return n;
}

XVec rhs(plant::Plant& p, const XVec& x) {
  XVec f;
  EXPECT_EQ(p.rhs(0.0, x.data(), f.data()), 0);
  return f;
}

}  // namespace

// The scenarios are what they say: the expected points touch, each with F_n well above 0
// (no difference step crosses the clamp), and the knee stop acts.
TEST(PlantJacobian, ScenariosTouchAsNamed) {
  const model::Model m = test_model();
  const auto cs = cases(m);
  ASSERT_EQ(cs.size(), 4u);
  EXPECT_EQ(touching(cs[0].cs), 0);
  EXPECT_EQ(touching(cs[1].cs), 1);
  EXPECT_EQ(cs[1].cs.mode[model::kHeelR], ContactMode::kStick);
  EXPECT_EQ(touching(cs[2].cs), 2);
  EXPECT_EQ(cs[2].cs.mode[model::kBallR], ContactMode::kSlideForward);
  EXPECT_EQ(touching(cs[3].cs), 4);
  model::PlantInput in;
  in.stance = {true, false};
  for (const Case& c : cs) {
    const plant::PlantState s{0.0, c.x, c.cs};
    const auto terms = plant::evaluate_terms(m, s, in);
    for (int k = 0; k < model::kNumContacts; ++k)
      if (c.cs.mode[k] != ContactMode::kAir) EXPECT_GT(terms.contact[k].normal, 500.0) << c.name << " point " << k;
    const double th = model::joint_angle(c.x.head<kNq>().eval(), model::kKneeR);
    EXPECT_LT(model::stop_moment(m.joints[model::kKneeR], th), -100.0) << c.name;  // extending: pushes back
  }
}

// Plant::jacobian (what CVODE gets) against central differences of Plant::rhs (what CVODE
// integrates), column by column. Steps as linearize_fd (linearize.cpp): ε^(1/3) on q, 1e-4
// on q̇. The difference error is of order 1e-10 of a column's scale in q (truncation h²/6
// |F‴|, rounding ε|F|/h) and rounding only in q̇; the bound 1e-7 of the column's largest
// entry plus 1e-5 s⁻² leaves a wide margin while a missing term (a contact spring's
// 1e5…1e7 s⁻², a joint spring's or stop's 10…1e4) would exceed it by orders of magnitude.
TEST(PlantJacobian, AnalyticMatchesDifferencesOfTheRhs) {
  const model::Model m = test_model();
  plant::IntegratorSettings st;
  st.jacobian = plant::JacobianMethod::kAnalytic;
  plant::Plant p(m, st);
  model::PlantInput in;
  in.torque_Nm = {20.0, 0.0, -15.0, 8.0, 12.0, -5.0};
  in.stance = {true, false};
  const double h_q = std::cbrt(std::numeric_limits<double>::epsilon()), h_qd = 1e-4;
  for (const Case& c : cases(m)) {
    p.bind(c.cs, in);
    XMat J;
    ASSERT_EQ(p.jacobian(0.0, c.x.data(), J.data()), 0) << c.name;
    // the linearization's A, exactly: one implementation
    plant::Linearization lin;
    plant::linearize(m, c.x, c.cs, in, lin);
    EXPECT_EQ((J - lin.A).cwiseAbs().maxCoeff(), 0.0) << c.name;
    for (int k = 0; k < kNx; ++k) {
      const double h = (k < kNq ? h_q : h_qd) * std::fmax(1.0, std::fabs(c.x[k]));
      XVec xp = c.x, xm = c.x;
      xp[k] += h;
      xm[k] -= h;
      const XVec fd = (rhs(p, xp) - rhs(p, xm)) / (xp[k] - xm[k]);
      const double err = (J.col(k) - fd).cwiseAbs().maxCoeff();
      const double tol = 1e-7 * J.col(k).cwiseAbs().maxCoeff() + 1e-5;
      EXPECT_LE(err, tol) << c.name << " column " << k << " (" << (k < kNq ? "q " : "q̇ ")
                          << model::kCoordNames[k % kNq] << ")\nanalytic " << J.col(k).transpose()
                          << "\ndifferences " << fd.transpose();
    }
  }
}

namespace {

// A drop onto the ground from 1 cm: flight, touch-down of both feet, sliding and sticking.
struct DropRun {
  plant::PlantState s;
  plant::PlantStats stats;
};

DropRun drop(const plant::IntegratorSettings& st, double call_s, double duration_s) {
  const model::Model m = test_model();
  plant::Plant p(m, st);
  XVec x = posture(m, 0.0, -0.01, 0.3);
  x[model::kPhiShankR] = x[model::kPhiThighR];  // no stop
  plant::PlantState s = plant::make_state(m, x.head<kNq>(), x.tail<kNq>());
  model::PlantInput in;
  in.stance = {true, false};
  const int n = static_cast<int>(std::lround(duration_s / call_s));
  for (int i = 0; i < n; ++i) {
    const auto r = p.advance(s, in, call_s);
    EXPECT_EQ(r.status, plant::AdvanceStatus::kOk) << p.last_error();
    if (r.status != plant::AdvanceStatus::kOk) break;
  }
  return {s, p.stats()};
}

// |Δq| in m / rad and |Δq̇| in m/s / rad/s between two runs
double max_diff(const plant::PlantState& a, const plant::PlantState& b) {
  return (a.x - b.x).cwiseAbs().maxCoeff();
}

}  // namespace

// The analytic Jacobian changes only the Newton iteration: the drop ends where CVODE's own
// difference-quotient Jacobian takes it, to within what the tolerances (rtol 1e-6, atol 1e-8)
// allow over 0.3 s of impacts (1e-4: the global error is some 10–100 local tolerances).
TEST(PlantJacobian, AnalyticIntegratesLikeDifferenceQuotients) {
  plant::IntegratorSettings dq, an;
  dq.jacobian = plant::JacobianMethod::kDifferenceQuotient;
  an.jacobian = plant::JacobianMethod::kAnalytic;
  const DropRun a = drop(dq, 0.01, 0.3), b = drop(an, 0.01, 0.3);
  EXPECT_GT(a.stats.events, 0);
  for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(a.s.contact.mode[c], b.s.contact.mode[c]);
  EXPECT_LT(max_diff(a.s, b.s), 1e-4);
  EXPECT_GT(b.stats.jac_evals, 0);
}

// Continuation: calls that start where the last ended continue CVODE instead of restarting
// it — all but the first, and those after a mode switch; the result agrees with restarting
// at every call within the tolerances, with fewer steps.
TEST(PlantJacobian, ContinuationAcrossCalls) {
  plant::IntegratorSettings restart, cont;
  restart.continuation = false;
  cont.continuation = true;
  const DropRun a = drop(restart, 0.002, 0.3), b = drop(cont, 0.002, 0.3);
  EXPECT_EQ(a.stats.continued_calls, 0);
  EXPECT_GT(b.stats.continued_calls, b.stats.advance_calls / 2);
  EXPECT_LE(b.stats.continued_calls, b.stats.advance_calls - 1);
  EXPECT_LT(b.stats.steps, a.stats.steps);
  for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(a.s.contact.mode[c], b.s.contact.mode[c]);
  EXPECT_LT(max_diff(a.s, b.s), 1e-4);
}

// A call that does not start where the last ended (another state, another input) restarts.
TEST(PlantJacobian, ContinuationRestartsOnAnotherStateOrInput) {
  const model::Model m = test_model();
  plant::IntegratorSettings st;
  st.continuation = true;
  plant::Plant p(m, st);
  const XVec x = posture(m, 0.0, -0.05, 0.3);
  plant::PlantState s = plant::make_state(m, x.head<kNq>(), x.tail<kNq>());
  const plant::PlantState s0 = s;
  model::PlantInput in;
  ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
  ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
  EXPECT_EQ(p.stats().continued_calls, 1);
  in.torque_Nm[0] = 1.0;  // another input
  ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
  EXPECT_EQ(p.stats().continued_calls, 1);
  plant::PlantState other = s0;  // another state
  ASSERT_EQ(p.advance(other, in, 0.01).status, plant::AdvanceStatus::kOk);
  EXPECT_EQ(p.stats().continued_calls, 1);
  // the same sequence from s0 again gives bit for bit what a fresh plant gives
  plant::Plant fresh(m, st);
  plant::PlantState f = s0;
  ASSERT_EQ(fresh.advance(f, in, 0.01).status, plant::AdvanceStatus::kOk);
  EXPECT_EQ((f.x - other.x).cwiseAbs().maxCoeff(), 0.0);
}

// Eigen's fixed-size LU solves CVODE's Newton systems as SUNLinSol_Dense does (the same
// partial pivoting): the drop ends at the same state within the tolerances, with every
// combination of the Jacobian and the continuation.
TEST(PlantJacobian, EigenLuIntegratesLikeSundialsDense) {
  for (const bool analytic : {false, true}) {
    for (const bool cont : {false, true}) {
      plant::IntegratorSettings a, b;
      a.jacobian = b.jacobian = analytic ? plant::JacobianMethod::kAnalytic : plant::JacobianMethod::kDifferenceQuotient;
      a.continuation = b.continuation = cont;
      a.linear_solver = plant::LinearSolverKind::kSundialsDense;
      b.linear_solver = plant::LinearSolverKind::kEigenLu;
      const DropRun ra = drop(a, 0.002, 0.3), rb = drop(b, 0.002, 0.3);
      for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(ra.s.contact.mode[c], rb.s.contact.mode[c]);
      EXPECT_LT(max_diff(ra.s, rb.s), 1e-4) << analytic << cont;
      EXPECT_EQ(ra.stats.events, rb.stats.events);
      RecordProperty(std::string("steps_") + (analytic ? "an" : "dq") + (cont ? "_cont" : ""),
                     std::to_string(ra.stats.steps) + " vs " + std::to_string(rb.stats.steps) + ", max diff " +
                         std::to_string(max_diff(ra.s, rb.s)));
    }
  }
}

// NewtonSchur (linear_solver = schur) solves the Newton systems M = I − γJ of the analytic
// Jacobian in every scenario through their block structure, as an 18 × 18 LU does to
// rounding, with a backward-stable residual; a matrix without the structure is factored whole.
TEST(PlantJacobian, SchurSolvesTheNewtonSystemsLikeAFullLu) {
  const model::Model m = test_model();
  model::PlantInput in;
  in.stance = {true, false};
  for (const Case& c : cases(m)) {
    XMat J;
    plant::state_jacobian(m, c.x, c.cs, in, J);
    for (const double gamma : {1e-7, 1e-4, 1e-3, 1e-2}) {
      const XMat M = XMat::Identity() - gamma * J;
      plant::NewtonSchur schur;
      ASSERT_EQ(schur.setup(M), 0);
      EXPECT_TRUE(schur.structured());
      XVec b;
      for (int i = 0; i < kNx; ++i) b[i] = std::sin(1.0 + i) * (i < kNq ? 1e-3 : 1.0);
      XVec x;
      schur.solve(b.data(), x.data());
      const XVec xe = M.fullPivLu().solve(b);
      EXPECT_LT((M * x - b).norm() / (M.norm() * x.norm() + b.norm()), 1e-15) << c.name << gamma;
      EXPECT_LT((x - xe).norm(), 1e-10 * xe.norm()) << c.name << gamma;
      XVec y = b;  // in place, as CVODE may call it
      schur.solve(y.data(), y.data());
      EXPECT_EQ((y - x).cwiseAbs().maxCoeff(), 0.0);
    }
  }
  // the structure broken in one bit (as a difference-quotient Jacobian breaks it): solved whole
  XMat J;
  plant::state_jacobian(m, cases(m)[1].x, cases(m)[1].cs, in, J);
  XMat M = XMat::Identity() - 1e-3 * J;
  M(2, 11) = std::nextafter(M(2, 11), 0.0);
  plant::NewtonSchur schur;
  ASSERT_EQ(schur.setup(M), 0);
  EXPECT_FALSE(schur.structured());
  XVec b = XVec::LinSpaced(kNx, -1.0, 1.0), x;
  schur.solve(b.data(), x.data());
  EXPECT_LT((M * x - b).norm() / (M.norm() * x.norm() + b.norm()), 1e-15);
  // singular: a zero Schur complement column (γ²A + γB = I in that column) is reported
  XMat S = XMat::Identity();
  S.topRightCorner<kNq, kNq>() = -1.0 * model::MatQd::Identity();
  S.bottomLeftCorner<kNq, kNq>().setZero();
  S(kNq + 4, kNq + 4) = 0.0;
  EXPECT_EQ(schur.setup(S), 5);
}

// And the integration with it ends where the 18 × 18 LU's does, within the tolerances, with
// either Jacobian (the difference quotients' matrices go to the whole-matrix path).
TEST(PlantJacobian, SchurIntegratesLikeEigenLu) {
  for (const bool analytic : {false, true}) {
    plant::IntegratorSettings a, b;
    a.jacobian = b.jacobian = analytic ? plant::JacobianMethod::kAnalytic : plant::JacobianMethod::kDifferenceQuotient;
    a.linear_solver = plant::LinearSolverKind::kEigenLu;
    b.linear_solver = plant::LinearSolverKind::kSchur;
    const DropRun ra = drop(a, 0.002, 0.3), rb = drop(b, 0.002, 0.3);
    for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(ra.s.contact.mode[c], rb.s.contact.mode[c]);
    EXPECT_LT(max_diff(ra.s, rb.s), 1e-4) << analytic;
    EXPECT_EQ(ra.stats.events, rb.stats.events);
    RecordProperty(std::string("steps_") + (analytic ? "an" : "dq"),
                   std::to_string(ra.stats.steps) + " vs " + std::to_string(rb.stats.steps) + ", max diff " +
                       std::to_string(max_diff(ra.s, rb.s)));
  }
}
