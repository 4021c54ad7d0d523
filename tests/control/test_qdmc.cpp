// Tests for the QDMC problem (control/qdmc.hpp): the QP against Eq. 14 computed densely here
// from its definition, the structured H against the dense product, the two variable
// formulations against each other, and the constraint handling.
//
// Tolerances: Eq. 14 and the QP answer agree to 1e-10 relative (both are backward stable
// solves of the same SPD system, κ(H) ≲ 1e5 here); structured vs dense H to 1e-12 relative
// (the same sums in a different order); Moves vs AbsoluteInputs to 1e-8 relative (two
// different QPs, each solved to the QP's KKT tolerance and feasibility_tol = 1e-9).
#include "control/qdmc.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "control/discretize.hpp"

namespace {

using biped::control::doubling_blocks;
using biped::control::OutputKind;
using biped::control::QdmcObjectives;
using biped::control::QdmcResult;
using biped::control::QdmcSettings;
using biped::control::QdmcSolver;
using biped::control::QdmcVariables;
using biped::control::QpStatus;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd A(rows, cols);
  for (int i = 0; i < rows * cols; ++i) A.data()[i] = N(rng);
  return A;
}

// Step responses of a random, lightly damped discrete system (nx states), P samples.
MatrixXd random_step_responses(std::mt19937& rng, int nx, int nu, int ny, int P) {
  MatrixXd A = random_matrix(rng, nx, nx);
  A -= 1.5 * MatrixXd::Identity(nx, nx);
  MatrixXd Phi(nx, nx), Gam(nx, nu), W(nx, nu), Wn(nx, nu), S(ny, nu * P);
  biped::control::ZohDiscretizer zoh(nx, nu);
  EXPECT_TRUE(zoh.discretize(A, random_matrix(rng, nx, nu), 0.05, Phi, Gam));
  biped::control::step_responses(Phi, Gam, random_matrix(rng, ny, nx), P, S, W, Wn);
  return S;
}

// Block starts as the header specifies them (independent re-implementation).
std::vector<int> block_starts(const std::vector<int>& lengths, int P_eff) {
  std::vector<int> j;
  if (lengths.empty()) {
    for (int i = 0; i < P_eff; ++i) j.push_back(i);
    return j;
  }
  int t = 0;
  for (int len : lengths) {
    if (t >= P_eff) break;
    j.push_back(t);
    t += len;
  }
  return j;
}

struct Dense {
  MatrixXd A;       // dynamic matrix (Eqs. 3b, 8), blocked columns
  VectorXd gamma;   // diagonal of Γ (Eq. 12)
  VectorXd lambda;  // diagonal of Λ (Eq. 11b)
  VectorXd e;       // y_ref − y* (Eq. 4)
  // Not in the paper (QdmcObjectives::input_weight): ρ_s u_s(k+i) = ρ_s (u_s(k−1) + (L Δu_s)(i))
  // for i = 0..P_eff−1, L(i, b) = [j_b ≤ i]; with ρ = 0 (the default) H and g are the paper's.
  MatrixXd L;       // P_eff × n_b
  VectorXd rho, u_prev;  // nu
  MatrixXd H() const {
    MatrixXd H = A.transpose() * gamma.asDiagonal() * gamma.asDiagonal() * A +
                 MatrixXd(lambda.cwiseAbs2().asDiagonal());
    const auto nb = L.cols();
    for (int s = 0; s < rho.size(); ++s) H.block(s * nb, s * nb, nb, nb) += rho(s) * rho(s) * L.transpose() * L;
    return H;
  }
  VectorXd g() const {
    VectorXd g = A.transpose() * gamma.cwiseAbs2().asDiagonal() * e;
    const auto nb = L.cols();
    for (int s = 0; s < rho.size(); ++s)
      g.segment(s * nb, nb) -= rho(s) * rho(s) * u_prev(s) * L.transpose() * VectorXd::Ones(L.rows());
    return g;
  }
  VectorXd eq14() const { return H().ldlt().solve(g()); }  // Δu of Eq. 14 (with ρ: so extended)
};

// Eqs. 3b, 4, 8, 11b, 12 written out from their definitions; P_min as in the header.
Dense build_dense(const QdmcObjectives& o, const MatrixXd& S, const MatrixXd& y_free, const VectorXd& u_prev,
                  int P, int P_min, const std::vector<int>& lengths) {
  const int nu = o.num_inputs(), ny = o.num_outputs();
  const int Pe = std::max(P, P_min);
  const std::vector<int> j = block_starts(lengths, Pe);
  const int nb = static_cast<int>(j.size());
  Dense d;
  d.A = MatrixXd::Zero(ny * Pe, nu * nb);
  d.gamma = VectorXd::Zero(ny * Pe);
  d.e = VectorXd::Zero(ny * Pe);
  d.lambda = VectorXd::Zero(nu * nb);
  for (int r = 0; r < ny; ++r) {
    const auto& out = o.outputs[r];
    const int k_end = std::max(out.end_sample > 0 ? out.end_sample : P, P_min);
    for (int m = 1; m <= Pe; ++m) {
      const int row = r * Pe + m - 1;
      d.e(row) = o.y_ref(r, m - 1) - y_free(r, m - 1);
      if (out.kind == OutputKind::Continuous || m == k_end) d.gamma(row) = out.weight;
      for (int s = 0; s < nu; ++s)
        for (int b = 0; b < nb; ++b)
          if (j[b] < m) d.A(row, s * nb + b) = S(r, (m - j[b] - 1) * nu + s);
    }
  }
  for (int s = 0; s < nu; ++s)
    for (int b = 0; b < nb; ++b) d.lambda(s * nb + b) = o.move_suppression(s);
  d.L = MatrixXd::Zero(Pe, nb);
  for (int i = 0; i < Pe; ++i)
    for (int b = 0; b < nb; ++b) d.L(i, b) = j[b] <= i ? 1.0 : 0.0;
  d.rho = o.input_weight;
  d.u_prev = u_prev;
  return d;
}

double rel(const MatrixXd& a, const MatrixXd& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

struct Case {
  const char* name;
  int nu, ny, P, P_min;
  std::vector<OutputKind> kinds;
  std::vector<int> end_samples;
  std::vector<int> blocks;
};

std::vector<Case> cases() {
  using K = OutputKind;
  return {
      {"siso continuous", 1, 1, 15, 3, {K::Continuous}, {0}, {}},
      {"siso end point", 1, 1, 15, 3, {K::EndPoint}, {0}, {}},
      {"siso end point P<P_min", 1, 1, 2, 6, {K::EndPoint}, {0}, {}},
      {"mimo mixed", 3, 4, 20, 4,
       {K::Continuous, K::EndPoint, K::Continuous, K::EndPoint}, {0, 0, 0, 9}, {}},
      {"mimo mixed blocked", 3, 4, 20, 4,
       {K::Continuous, K::EndPoint, K::Continuous, K::EndPoint}, {0, 0, 0, 9}, doubling_blocks(6)},
      {"mimo blocked short", 2, 2, 7, 2, {K::EndPoint, K::Continuous}, {0, 0}, {1, 3, 2, 5}},
      {"biped shape P=10", 6, 4, 10, 3,
       {K::Continuous, K::Continuous, K::EndPoint, K::EndPoint}, {0, 0, 0, 0}, {}},
  };
}

void fill_random_problem(std::mt19937& rng, const Case& c, QdmcObjectives& o, MatrixXd& S,
                         MatrixXd& y_free, VectorXd& u_prev) {
  std::uniform_real_distribution<double> U(0.5, 2.0);
  const int Pe = std::max(c.P, c.P_min);
  S = random_step_responses(rng, 5, c.nu, c.ny, Pe);
  y_free = random_matrix(rng, c.ny, Pe);
  u_prev = random_matrix(rng, c.nu, 1);
  for (int r = 0; r < c.ny; ++r) {
    o.outputs[r].kind = c.kinds[r];
    o.outputs[r].weight = 10.0 * U(rng);
    o.outputs[r].end_sample = c.end_samples[r];
  }
  o.y_ref.leftCols(Pe) = random_matrix(rng, c.ny, Pe);
  for (int s = 0; s < c.nu; ++s) o.move_suppression(s) = 0.3 * U(rng);
}

TEST(QdmcUnconstrained, EqualsEq14) {
  std::mt19937 rng(42);
  for (const Case& c : cases()) {
    for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
      for (bool structured : {true, false}) {
        QdmcSettings set;
        set.min_horizon = c.P_min;
        set.block_lengths = c.blocks;
        set.variables = vars;
        set.structured_hessian = structured;
        const int Pe = std::max(c.P, c.P_min);
        QdmcSolver solver(c.nu, c.ny, Pe + 3, set);
        QdmcObjectives o(c.nu, c.ny, Pe + 3);
        MatrixXd S, y_free;
        VectorXd u_prev;
        fill_random_problem(rng, c, o, S, y_free, u_prev);
        const QdmcResult res = solver.solve(o, S, y_free, u_prev, c.P);
        ASSERT_EQ(res.status, QpStatus::Solved) << c.name << ": " << res.message;
        EXPECT_EQ(res.effective_horizon, Pe);
        EXPECT_EQ(res.num_constraints, 0);
        const Dense d = build_dense(o, S, y_free, u_prev, c.P, c.P_min, c.blocks);
        const VectorXd du = d.eq14();
        ASSERT_EQ(solver.moves().size(), du.size()) << c.name;
        EXPECT_LT(rel(solver.moves(), du), 1e-10)
            << c.name << (structured ? " structured" : " dense")
            << (vars == QdmcVariables::Moves ? " moves" : " absolute");
        // u(k) = u(k−1) + Δu(k); predicted outputs y* + AΔu
        const int nb = static_cast<int>(du.size()) / c.nu;
        for (int s = 0; s < c.nu; ++s)
          EXPECT_NEAR(solver.u_next()(s), u_prev(s) + du(s * nb), 1e-10 * (1 + du.norm()));
        VectorXd y_pred = d.A * du;
        for (int r = 0; r < c.ny; ++r)
          for (int m = 0; m < Pe; ++m) y_pred(r * Pe + m) += y_free(r, m);
        // to rounding of Δu (1e-10 relative) propagated through A
        const double tol = 1e-10 * (1 + y_free.norm() + d.A.norm() * du.norm());
        MatrixXd Yp = solver.predicted_outputs();
        for (int r = 0; r < c.ny; ++r)
          for (int m = 0; m < Pe; ++m) EXPECT_NEAR(Yp(r, m), y_pred(r * Pe + m), tol);
      }
    }
  }
}

TEST(QdmcHessian, StructuredEqualsDense) {
  std::mt19937 rng(9);
  for (const Case& c : cases()) {
    const int Pe = std::max(c.P, c.P_min);
    QdmcObjectives o(c.nu, c.ny, Pe);
    MatrixXd S, y_free;
    VectorXd u_prev;
    fill_random_problem(rng, c, o, S, y_free, u_prev);
    const Dense d = build_dense(o, S, y_free, u_prev, c.P, c.P_min, c.blocks);
    for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
      QdmcSettings set;
      set.min_horizon = c.P_min;
      set.block_lengths = c.blocks;
      set.variables = vars;
      QdmcSolver structured(c.nu, c.ny, Pe, set);
      set.structured_hessian = false;
      QdmcSolver dense(c.nu, c.ny, Pe, set);
      ASSERT_EQ(structured.solve(o, S, y_free, u_prev, c.P).status, QpStatus::Solved);
      ASSERT_EQ(dense.solve(o, S, y_free, u_prev, c.P).status, QpStatus::Solved);
      EXPECT_LT(rel(structured.hessian(), dense.hessian()), 1e-12) << c.name;
      EXPECT_LT(rel(structured.gradient(), dense.gradient()), 1e-12) << c.name;
      EXPECT_EQ(MatrixXd(structured.hessian()), MatrixXd(structured.hessian()).transpose());
      if (vars == QdmcVariables::Moves) {
        EXPECT_LT(rel(structured.hessian(), d.H()), 1e-12) << c.name;
        EXPECT_LT(rel(structured.gradient(), d.g()), 1e-12) << c.name;
        EXPECT_LT(rel(dense.dense_dynamic_matrix(S, Pe), d.A), 1e-15) << c.name;
      }
    }
  }
}

// A constrained MIMO problem: input, move and output limits all present, some active.
TEST(QdmcConstraints, MovesAndAbsoluteAgree) {
  std::mt19937 rng(17);
  for (const std::vector<int>& blocks : {std::vector<int>{}, doubling_blocks(5)}) {
    const Case c{"", 3, 2, 16, 3, {OutputKind::Continuous, OutputKind::EndPoint}, {0, 0}, blocks};
    QdmcObjectives o(c.nu, c.ny, c.P);
    MatrixXd S, y_free;
    VectorXd u_prev;
    fill_random_problem(rng, c, o, S, y_free, u_prev);
    y_free *= 0.3;   // within the output limits at the first samples (feasible)
    o.y_ref *= 5.0;  // demanding references: limits become active
    o.u_min.setConstant(-1.5);
    o.u_max.setConstant(1.5);
    o.du_min.setConstant(-0.6);
    o.du_max.setConstant(0.8);
    o.y_min.row(0).setConstant(-2.0);
    o.y_max.row(0).setConstant(2.0);
    u_prev.setConstant(0.2);
    QdmcSettings set;
    set.min_horizon = c.P_min;
    set.block_lengths = blocks;
    QdmcSolver moves(c.nu, c.ny, c.P, set);
    set.variables = QdmcVariables::AbsoluteInputs;
    QdmcSolver absolute(c.nu, c.ny, c.P, set);
    const QdmcResult rm = moves.solve(o, S, y_free, u_prev, c.P);
    const QdmcResult ra = absolute.solve(o, S, y_free, u_prev, c.P);
    EXPECT_EQ(rm.status, ra.status);
    ASSERT_EQ(rm.status, QpStatus::Solved) << rm.message;
    ASSERT_EQ(ra.status, QpStatus::Solved) << ra.message;
    EXPECT_TRUE(rm.qp.kkt_ok);
    EXPECT_TRUE(ra.qp.kkt_ok);
    EXPECT_GT(rm.qp.active_count, 0);
    EXPECT_LT(rel(moves.moves(), absolute.moves()), 1e-8);
    EXPECT_LT(rel(moves.u_next(), absolute.u_next()), 1e-8);
    // every limit holds along the plan
    const int nb = rm.num_blocks;
    for (int s = 0; s < c.nu; ++s) {
      double u = u_prev(s);
      for (int b = 0; b < nb; ++b) {
        const double du = moves.moves()(s * nb + b);
        u += du;
        EXPECT_GE(du, -0.6 - 1e-8);
        EXPECT_LE(du, 0.8 + 1e-8);
        EXPECT_GE(u, -1.5 - 1e-8);
        EXPECT_LE(u, 1.5 + 1e-8);
      }
    }
    EXPECT_LE(moves.predicted_outputs().row(0).cwiseAbs().maxCoeff(), 2.0 + 1e-7);
  }
}

// QdmcSettings::square_root_condition: with the threshold at 0 every QP is solved again from
// the QR factor of [ΓA; Λ]; on these well-conditioned problems (constraints active, with and
// without move blocks, in moves and in absolute inputs) the answer is the normal equations'.
TEST(QdmcConstraints, SquareRootFactorGivesTheSameAnswer) {
  std::mt19937 rng(23);
  for (const std::vector<int>& blocks : {std::vector<int>{}, doubling_blocks(5)})
    for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
      const Case c{"", 3, 2, 16, 3, {OutputKind::Continuous, OutputKind::EndPoint}, {0, 0}, blocks};
      QdmcObjectives o(c.nu, c.ny, c.P);
      MatrixXd S, y_free;
      VectorXd u_prev;
      fill_random_problem(rng, c, o, S, y_free, u_prev);
      y_free *= 0.3;
      o.y_ref *= 5.0;
      o.u_min.setConstant(-1.5);
      o.u_max.setConstant(1.5);
      o.du_min.setConstant(-0.6);
      o.du_max.setConstant(0.8);
      u_prev.setConstant(0.2);
      QdmcSettings set;
      set.min_horizon = c.P_min;
      set.block_lengths = blocks;
      set.variables = vars;
      QdmcSolver normal(c.nu, c.ny, c.P, set);
      set.square_root_condition = 0.0;
      QdmcSolver root(c.nu, c.ny, c.P, set);
      const QdmcResult rn = normal.solve(o, S, y_free, u_prev, c.P);
      const QdmcResult rr = root.solve(o, S, y_free, u_prev, c.P);
      ASSERT_EQ(rn.status, QpStatus::Solved) << rn.message;
      ASSERT_EQ(rr.status, QpStatus::Solved) << rr.message;
      EXPECT_FALSE(rn.square_root);
      EXPECT_TRUE(rr.square_root);
      EXPECT_TRUE(rr.qp.kkt_ok);
      EXPECT_GT(rr.qp.active_count, 0);
      EXPECT_LT(rel(normal.moves(), root.moves()), 1e-9);
      EXPECT_LT(rel(normal.u_next(), root.u_next()), 1e-9);
      EXPECT_NEAR(rr.qp.condition_estimate, rn.qp.condition_estimate, 1e-6 * rn.qp.condition_estimate);
    }
}

// A random problem of case c with an input weight on every input but `unweighted`, and its
// dense reference.
struct WeightedProblem {
  QdmcObjectives o;
  MatrixXd S, y_free;
  VectorXd u_prev;
  Dense d;
};
WeightedProblem weighted_problem(std::mt19937& rng, const Case& c, int unweighted) {
  std::uniform_real_distribution<double> U(0.2, 1.0);
  WeightedProblem p{QdmcObjectives(c.nu, c.ny, std::max(c.P, c.P_min)), {}, {}, {}, {}};
  fill_random_problem(rng, c, p.o, p.S, p.y_free, p.u_prev);
  for (int s = 0; s < c.nu; ++s) p.o.input_weight(s) = (s == unweighted) ? 0.0 : U(rng);
  p.d = build_dense(p.o, p.S, p.y_free, p.u_prev, c.P, c.P_min, c.blocks);
  return p;
}

// QdmcObjectives::input_weight (not in the paper): ρ_s² Σ_i u_s(k+i)² over the horizon, with
// u_s(k+i) = u_s(k−1) + Σ_{j_b ≤ i} Δu_{s,b}. Written out here from that definition, with the
// independent block starts: L(i, b) = [j_b ≤ i], so Eq. 14 becomes
// Δu = (AᵀΓᵀΓA + ΛᵀΛ + ρ²LᵀL)⁻¹ (AᵀΓᵀΓe − ρ²Lᵀ1 u(k−1)), per input s. Every case, both
// variable formulations, structured and dense, and the square-root factor; one input left
// unweighted. And what the weight does: the first move takes the inputs towards zero.
TEST(QdmcInputWeight, EqualsEq14WithTheInputsOwnWeight) {
  std::mt19937 rng(77);
  for (const Case& c : cases()) {
    const int Pe = std::max(c.P, c.P_min);
    const auto [o, S, y_free, u_prev, d] = weighted_problem(rng, c, 1);
    const MatrixXd H = d.H();
    const VectorXd g = d.g();
    const VectorXd du = d.eq14();
    for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs})
      for (int path = 0; path < 3; ++path) {  // structured, dense, square-root factor
        QdmcSettings set;
        set.min_horizon = c.P_min;
        set.block_lengths = c.blocks;
        set.variables = vars;
        set.structured_hessian = path != 1;
        if (path == 2) set.square_root_condition = 0.0;
        QdmcSolver solver(c.nu, c.ny, Pe, set);
        const QdmcResult res = solver.solve(o, S, y_free, u_prev, c.P);
        ASSERT_EQ(res.status, QpStatus::Solved) << c.name << ": " << res.message;
        EXPECT_EQ(res.square_root, path == 2);
        EXPECT_LT(rel(solver.moves(), du), 1e-9) << c.name << " path " << path
                                                 << (vars == QdmcVariables::Moves ? " moves" : " absolute");
        if (vars == QdmcVariables::Moves && path == 0) {
          EXPECT_LT(rel(solver.hessian(), H), 1e-12) << c.name;
          EXPECT_LT(rel(solver.gradient(), g), 1e-12) << c.name;
        }
      }
  }
  // Nothing asked of the outputs: without the weight the inputs are held (Δu = 0); with it
  // the plan takes every weighted input towards zero and leaves the unweighted one held.
  const Case c = cases()[3];
  QdmcObjectives o(c.nu, c.ny, c.P);
  MatrixXd S, y_free;
  VectorXd u_prev;
  fill_random_problem(rng, c, o, S, y_free, u_prev);
  for (auto& out : o.outputs) out.weight = 0.0;
  QdmcSettings set;
  set.min_horizon = c.P_min;
  QdmcSolver solver(c.nu, c.ny, c.P, set);
  ASSERT_EQ(solver.solve(o, S, y_free, u_prev, c.P).status, QpStatus::Solved);
  EXPECT_LT(solver.moves().norm(), 1e-12);
  o.input_weight.setConstant(0.5);
  o.input_weight(1) = 0.0;
  ASSERT_EQ(solver.solve(o, S, y_free, u_prev, c.P).status, QpStatus::Solved);
  for (int s = 0; s < c.nu; ++s) {
    if (s == 1) {
      EXPECT_NEAR(solver.u_next()(s), u_prev(s), 1e-12);
    } else {
      EXPECT_LT(std::fabs(solver.u_next()(s)), std::fabs(u_prev(s))) << s;
      EXPECT_GT(solver.u_next()(s) * u_prev(s), 0.0) << s;  // towards zero, not past it
    }
  }
}

// The first move split by objective (QdmcSolver::first_move_shares): the shares sum to Eq. 14's
// first move (the dense reference above), and each share is the move the QP itself makes when
// that objective's error is the only one (the others' references set to their free response,
// u(k−1) = 0 so the input weight asks nothing): H does not depend on the errors.
TEST(QdmcShares, SumToEq14AndEachIsTheMoveForItsErrorAlone) {
  std::mt19937 rng(91);
  for (const Case& c : cases()) {
    const int Pe = std::max(c.P, c.P_min);
    const auto [o, S, y_free, u_prev, d] = weighted_problem(rng, c, 0);
    const VectorXd du = d.eq14();
    const int nb = static_cast<int>(du.size()) / c.nu;
    for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
      QdmcSettings set;
      set.min_horizon = c.P_min;
      set.block_lengths = c.blocks;
      set.variables = vars;
      QdmcSolver solver(c.nu, c.ny, Pe, set);
      const MatrixXd sh = solver.first_move_shares(o, S, y_free, u_prev, c.P);
      ASSERT_EQ(sh.rows(), c.nu);
      ASSERT_EQ(sh.cols(), c.ny + 1);
      for (int s = 0; s < c.nu; ++s)
        EXPECT_NEAR(sh.row(s).sum(), du(s * nb), 1e-10 * (1 + du.norm())) << c.name << " input " << s;
      QdmcObjectives unweighted = o;
      unweighted.input_weight.setZero();
      EXPECT_EQ(solver.first_move_shares(unweighted, S, y_free, u_prev, c.P).col(c.ny).norm(), 0.0) << c.name;
      for (int r = 0; r <= c.ny; ++r) {
        QdmcObjectives alone = o;
        for (int r2 = 0; r2 < c.ny; ++r2)
          if (r2 != r) alone.y_ref.row(r2).head(Pe) = y_free.row(r2).head(Pe);
        const VectorXd u0 = (r == c.ny) ? u_prev : VectorXd::Zero(c.nu);  // r == ny: no output's error
        ASSERT_EQ(solver.solve(alone, S, y_free, u0, c.P).status, QpStatus::Solved) << c.name;
        for (int s = 0; s < c.nu; ++s)
          EXPECT_NEAR(solver.u_next()(s) - u0(s), sh(s, r), 1e-9 * (1 + sh.norm()))
              << c.name << " output " << r << " input " << s
              << (vars == QdmcVariables::Moves ? " moves" : " absolute");
      }
    }
  }
}

TEST(QdmcConstraints, InfeasibleOutputLimitIsAStatus) {
  std::mt19937 rng(23);
  const Case c{"", 2, 2, 10, 2, {OutputKind::Continuous, OutputKind::Continuous}, {0, 0}, {}};
  QdmcObjectives o(c.nu, c.ny, c.P);
  MatrixXd S, y_free;
  VectorXd u_prev;
  fill_random_problem(rng, c, o, S, y_free, u_prev);
  for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
    QdmcSettings set;
    set.min_horizon = c.P_min;
    set.variables = vars;
    QdmcSolver solver(c.nu, c.ny, c.P, set);
    // y_min > y_max at one sample: no Δu satisfies it
    QdmcObjectives bad = o;
    bad.y_min(0, 4) = 1.0;
    bad.y_max(0, 4) = 0.0;
    QdmcResult res = solver.solve(bad, S, y_free, u_prev, c.P);
    EXPECT_EQ(res.status, QpStatus::Infeasible);
    EXPECT_NE(res.message[0], '\0');
    EXPECT_EQ(VectorXd(solver.u_next()), u_prev);  // inputs held
    // an unreachable level at the first sample with tight input limits
    QdmcObjectives far = o;
    far.u_min.setConstant(-0.01);
    far.u_max.setConstant(0.01);
    far.y_min(0, 0) = y_free(0, 0) + 100.0;
    res = solver.solve(far, S, y_free, VectorXd::Zero(c.nu), c.P);
    EXPECT_EQ(res.status, QpStatus::Infeasible);
    // and the solver recovers on a feasible problem
    res = solver.solve(o, S, y_free, u_prev, c.P);
    EXPECT_EQ(res.status, QpStatus::Solved);
  }
}

TEST(QdmcInput, InvalidInputIsAStatus) {
  QdmcSettings set;
  set.min_horizon = 2;
  QdmcSolver solver(1, 1, 10, set);
  QdmcObjectives o(1, 1, 10);
  o.outputs[0].weight = 1.0;
  const MatrixXd S = MatrixXd::Ones(1, 10), y = MatrixXd::Zero(1, 10);
  const VectorXd u = VectorXd::Zero(1);
  EXPECT_EQ(solver.solve(o, S, y, u, 11).status, QpStatus::InvalidInput);  // P > P_max
  EXPECT_EQ(solver.solve(o, S.leftCols(4), y, u, 5).status, QpStatus::InvalidInput);
  o.outputs[0].weight = -1.0;
  EXPECT_EQ(solver.solve(o, S, y, u, 5).status, QpStatus::InvalidInput);
  o.outputs[0].weight = 1.0;
  o.outputs[0].kind = OutputKind::EndPoint;
  o.outputs[0].end_sample = 7;  // beyond P_eff = 5
  const QdmcResult r = solver.solve(o, S, y, u, 5);
  EXPECT_EQ(r.status, QpStatus::InvalidInput);
  EXPECT_NE(std::string(r.message).find("end_sample = 7"), std::string::npos) << r.message;
  o.outputs[0].end_sample = 5;
  EXPECT_EQ(solver.solve(o, S, y, u, 5).status, QpStatus::Solved);
  EXPECT_THROW(QdmcSolver(1, 1, 1, set), std::invalid_argument);  // P_max < P_min
}

TEST(QdmcHorizon, MinimumHorizonPlacesEndPoint) {
  // P < P_min: the end point sits at sample P_min; P ≥ P_min: at P; explicit end_sample k:
  // at max(k, P_min).  Checked through g, which is nonzero only where A has support.
  QdmcSettings set;
  set.min_horizon = 4;
  QdmcSolver solver(1, 1, 12, set);
  QdmcObjectives o(1, 1, 12);
  o.outputs[0] = {OutputKind::EndPoint, 1.0, 0};
  o.set_reference(0, 1.0);
  MatrixXd S(1, 12);
  for (int i = 0; i < 12; ++i) S(0, i) = i + 1.0;  // S_i = i
  const MatrixXd y = MatrixXd::Zero(1, 12);
  const VectorXd u = VectorXd::Zero(1);
  struct Expect { int P, end_sample, k; };
  for (const Expect& e : {Expect{8, 0, 8}, Expect{4, 0, 4}, Expect{2, 0, 4}, Expect{-3, 0, 4},
                          Expect{10, 6, 6}, Expect{10, 2, 4}}) {
    o.outputs[0].end_sample = e.end_sample;
    const QdmcResult r = solver.solve(o, S, y, u, e.P);
    ASSERT_EQ(r.status, QpStatus::Solved) << r.message;
    EXPECT_EQ(r.effective_horizon, std::max(e.P, 4));
    // g_j = γ² S_{k−j} e = (k − j) for moves j < k, 0 after
    for (int jj = 0; jj < r.num_variables; ++jj)
      EXPECT_DOUBLE_EQ(solver.gradient()(jj), jj < e.k ? double(e.k - jj) : 0.0)
          << "P = " << e.P << ", end_sample = " << e.end_sample << ", j = " << jj;
  }
}

TEST(QdmcWarmStart, SameDimensionsWarmStart) {
  std::mt19937 rng(31);
  const Case c{"", 2, 2, 20, 3, {OutputKind::Continuous, OutputKind::EndPoint}, {0, 0},
               doubling_blocks(6)};  // 6 blocks cover 1+1+2+2+4+4 = 14 < 20: n constant
  QdmcObjectives o(c.nu, c.ny, c.P);
  MatrixXd S, y_free;
  VectorXd u_prev;
  fill_random_problem(rng, c, o, S, y_free, u_prev);
  o.y_ref *= 4.0;
  o.u_min.setConstant(-0.3);
  o.u_max.setConstant(0.3);
  QdmcSettings set;
  set.min_horizon = c.P_min;
  set.block_lengths = c.blocks;
  QdmcSolver solver(c.nu, c.ny, c.P, set);
  const QdmcResult r1 = solver.solve(o, S, y_free, u_prev, 20);
  const QdmcResult r2 = solver.solve(o, S, y_free, u_prev, 19);
  ASSERT_EQ(r1.status, QpStatus::Solved);
  ASSERT_EQ(r2.status, QpStatus::Solved);
  EXPECT_FALSE(r1.warm_start);
  EXPECT_TRUE(r2.warm_start);
  EXPECT_EQ(r1.num_variables, r2.num_variables);
  EXPECT_GT(r2.qp.warm_start_active, 0);
  set.warm_start = false;
  QdmcSolver cold(c.nu, c.ny, c.P, set);
  cold.solve(o, S, y_free, u_prev, 20);
  ASSERT_EQ(cold.solve(o, S, y_free, u_prev, 19).status, QpStatus::Solved);
  EXPECT_LT(rel(solver.moves(), cold.moves()), 1e-9);
}

}  // namespace
