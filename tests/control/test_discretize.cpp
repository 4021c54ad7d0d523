// Tests for the matrix exponential, the zero-order-hold discretization and the step
// responses (control/discretize.hpp).
//
// References: Eigen's unsupported MatrixFunctions exp (the same Higham 2005 algorithm, an
// independent implementation), closed forms (double integrator, diagonal, nilpotent), and a
// fine RK4 integration of the continuous system (step Δt/100: RK4's global error
// ~ (h‖A‖)⁴ ≈ 1e-13 relative for ‖A‖Δt ≤ 0.5, so 1e-10 leaves a margin for rounding).
#include "control/discretize.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <unsupported/Eigen/MatrixFunctions>

namespace {

using biped::control::MatrixExponential;
using biped::control::step_responses;
using biped::control::ZohDiscretizer;
using Eigen::MatrixXd;
using Eigen::VectorXd;

MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd A(rows, cols);
  for (int i = 0; i < rows * cols; ++i) A.data()[i] = N(rng);
  return A;
}

double rel_err(const MatrixXd& a, const MatrixXd& ref) {
  return (a - ref).norm() / std::max(ref.norm(), 1e-300);
}

// A biped-shaped continuous linearization: x = (q, q̇) with nq = nx/2, A_c = [0 I; K D],
// B_c = [0; Bq]; the first column of K is zero (a floating coordinate), so A_c is singular.
void biped_like(std::mt19937& rng, int nx, int nu, MatrixXd& A, MatrixXd& B) {
  const int nq = nx / 2;
  A = MatrixXd::Zero(nx, nx);
  A.topRightCorner(nq, nq).setIdentity();
  MatrixXd K = -5.0 * random_matrix(rng, nq, nq);
  K.col(0).setZero();
  A.bottomLeftCorner(nq, nq) = K;
  A.bottomRightCorner(nq, nq) = -0.5 * MatrixXd::Identity(nq, nq) + 0.2 * random_matrix(rng, nq, nq);
  B = MatrixXd::Zero(nx, nu);
  B.bottomRows(nq) = random_matrix(rng, nq, nu);
}

TEST(DiscretizeExp, MatchesEigenMatrixFunctions) {
  std::mt19937 rng(7);
  MatrixExponential expm(30);
  int degrees_seen = 0;
  for (int n : {1, 2, 5, 12, 24, 30}) {
    for (double norm : {1e-3, 0.1, 0.5, 1.5, 4.0, 20.0, 60.0}) {
      MatrixXd A = random_matrix(rng, n, n);
      A *= norm / A.cwiseAbs().colwise().sum().maxCoeff();
      MatrixXd E(n, n);
      ASSERT_TRUE(expm.compute(A, E));
      const MatrixXd ref = A.exp();
      EXPECT_LT(rel_err(E, ref), 1e-12) << "n = " << n << ", ‖A‖₁ = " << norm
                                        << ", degree " << expm.last_degree() << ", s = "
                                        << expm.last_squarings();
      degrees_seen |= 1 << (expm.last_degree() / 2);
    }
  }
  EXPECT_EQ(degrees_seen, (1 << 1) | (1 << 2) | (1 << 3) | (1 << 4) | (1 << 6));  // 3,5,7,9,13
}

TEST(DiscretizeExp, BipedAugmentedMatchesEigen) {
  std::mt19937 rng(11);
  MatrixXd A, B;
  biped_like(rng, 18, 6, A, B);
  MatrixXd M = MatrixXd::Zero(24, 24);
  for (double dt : {0.002, 0.01, 0.05}) {
    M.topLeftCorner(18, 18) = A * dt;
    M.topRightCorner(18, 6) = B * dt;
    MatrixExponential expm(24);
    MatrixXd E(24, 24);
    ASSERT_TRUE(expm.compute(M, E));
    EXPECT_LT(rel_err(E, M.exp()), 1e-12) << "dt = " << dt;
  }
}

TEST(DiscretizeExp, ClosedForms) {
  MatrixExponential expm(4);
  MatrixXd E(3, 3);
  ASSERT_TRUE(expm.compute(MatrixXd::Zero(3, 3), E));
  EXPECT_EQ(E, MatrixXd::Identity(3, 3));  // exactly: r_m(0) = 1
  const VectorXd d = (VectorXd(3) << -3.0, 0.25, 7.0).finished();
  ASSERT_TRUE(expm.compute(d.asDiagonal().toDenseMatrix(), E));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(E(i, i) / std::exp(d(i)), 1.0, 1e-14);
  EXPECT_EQ((E - MatrixXd(E.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  // nilpotent: exp([0 t; 0 0]) = [1 t; 0 1]
  MatrixXd Nil = MatrixXd::Zero(2, 2);
  Nil(0, 1) = 3.5;
  MatrixXd E2(2, 2);
  ASSERT_TRUE(expm.compute(Nil, E2));
  EXPECT_NEAR(E2(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(E2(0, 1), 3.5, 1e-14);
  EXPECT_NEAR(E2(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(E2(1, 1), 1.0, 1e-15);
  // in place (out aliases A)
  MatrixXd A = Nil;
  ASSERT_TRUE(expm.compute(A, A));
  EXPECT_LT(rel_err(A, E2), 1e-15);
}

TEST(DiscretizeExp, RejectsBadInput) {
  MatrixExponential expm(3);
  MatrixXd E(4, 4);
  EXPECT_FALSE(expm.compute(MatrixXd::Identity(4, 4), E));  // n > n_max
  MatrixXd A = MatrixXd::Identity(2, 2), E2(2, 2);
  A(0, 1) = std::nan("");
  EXPECT_FALSE(expm.compute(A, E2));
  ZohDiscretizer zoh(2, 1);
  MatrixXd Phi(2, 2), Gam(2, 1);
  EXPECT_FALSE(zoh.discretize(MatrixXd::Zero(2, 2), MatrixXd::Zero(2, 1), 0.0, Phi, Gam));
  EXPECT_FALSE(zoh.discretize(MatrixXd::Zero(3, 3), MatrixXd::Zero(3, 1), 0.1, Phi, Gam));
}

TEST(DiscretizeZoh, DoubleIntegratorExact) {
  // ẋ = [0 1; 0 0] x + [0; 1] u  (A singular):  Φ = [1 Δt; 0 1], Γ = [Δt²/2; Δt]
  MatrixXd A(2, 2), B(2, 1);
  A << 0, 1, 0, 0;
  B << 0, 1;
  ZohDiscretizer zoh(2, 1);
  MatrixXd Phi(2, 2), Gam(2, 1);
  for (double dt : {1e-3, 0.01, 0.3, 2.0}) {
    ASSERT_TRUE(zoh.discretize(A, B, dt, Phi, Gam));
    EXPECT_NEAR(Phi(0, 0), 1.0, 1e-15);
    EXPECT_NEAR(Phi(0, 1), dt, 1e-15 * std::max(1.0, dt));
    EXPECT_NEAR(Phi(1, 0), 0.0, 1e-15);
    EXPECT_NEAR(Phi(1, 1), 1.0, 1e-15);
    EXPECT_NEAR(Gam(0) / (0.5 * dt * dt), 1.0, 1e-14);
    EXPECT_NEAR(Gam(1) / dt, 1.0, 1e-14);
  }
  // step response of the position: S_i = (iΔt)²/2
  const double dt = 0.02;
  ASSERT_TRUE(zoh.discretize(A, B, dt, Phi, Gam));
  MatrixXd C(1, 2);
  C << 1, 0;
  const int P = 40;
  MatrixXd S(1, P), W(2, 1), Wn(2, 1);
  step_responses(Phi, Gam, C, P, S, W, Wn);
  for (int i = 1; i <= P; ++i) EXPECT_NEAR(S(0, i - 1) / (0.5 * i * i * dt * dt), 1.0, 1e-13);
}

// x(t) after a unit step in each input from x = 0, by RK4 with nsub steps per sample.
MatrixXd rk4_step_responses(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C, double dt,
                            int P, int nsub) {
  const int nx = static_cast<int>(A.rows()), nu = static_cast<int>(B.cols());
  const int ny = static_cast<int>(C.rows());
  MatrixXd S(ny, nu * P);
  const double h = dt / nsub;
  for (int s = 0; s < nu; ++s) {
    VectorXd x = VectorXd::Zero(nx);
    const VectorXd bu = B.col(s);
    for (int i = 1; i <= P; ++i) {
      for (int k = 0; k < nsub; ++k) {
        const VectorXd k1 = A * x + bu;
        const VectorXd k2 = A * (x + 0.5 * h * k1) + bu;
        const VectorXd k3 = A * (x + 0.5 * h * k2) + bu;
        const VectorXd k4 = A * (x + h * k3) + bu;
        x += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      S.col((i - 1) * nu + s) = C * x;
    }
  }
  return S;
}

void expect_step_responses_match_rk4(const MatrixXd& A, const MatrixXd& B, const MatrixXd& C,
                                     double dt, int P, const char* what) {
  const int nx = static_cast<int>(A.rows()), nu = static_cast<int>(B.cols());
  ZohDiscretizer zoh(nx, nu);
  MatrixXd Phi(nx, nx), Gam(nx, nu), W(nx, nu), Wn(nx, nu), S(C.rows(), nu * P);
  ASSERT_TRUE(zoh.discretize(A, B, dt, Phi, Gam));
  step_responses(Phi, Gam, C, P, S, W, Wn);
  const MatrixXd ref = rk4_step_responses(A, B, C, dt, P, 100);
  EXPECT_LT((S - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff(), 1e-10) << what;
}

TEST(DiscretizeStep, MatchesRk4Stable) {
  std::mt19937 rng(3);
  MatrixXd A = random_matrix(rng, 6, 6);
  A -= 4.0 * MatrixXd::Identity(6, 6);  // mostly stable, ‖A‖Δt ≈ 0.1
  expect_step_responses_match_rk4(A, random_matrix(rng, 6, 2), random_matrix(rng, 3, 6), 0.02, 30,
                                  "random stable 6x6");
}

TEST(DiscretizeStep, MatchesRk4SingularDoubleIntegrator) {
  // two decoupled double integrators and a coupling: A_c singular (rank 2 of 4)
  MatrixXd A = MatrixXd::Zero(4, 4), B = MatrixXd::Zero(4, 2), C = MatrixXd::Zero(3, 4);
  A(0, 2) = 1;
  A(1, 3) = 1;
  B(2, 0) = 1;
  B(3, 1) = 2;
  B(2, 1) = -0.5;
  C(0, 0) = 1;
  C(1, 1) = 1;
  C(2, 2) = 1;
  C(2, 3) = 0.3;
  expect_step_responses_match_rk4(A, B, C, 0.01, 50, "double integrators");
}

TEST(DiscretizeStep, MatchesRk4BipedShaped) {
  std::mt19937 rng(5);
  MatrixXd A, B;
  biped_like(rng, 18, 6, A, B);
  const MatrixXd C = random_matrix(rng, 4, 18);
  expect_step_responses_match_rk4(A, B, C, 0.01, 40, "18x6, singular");
}

}  // namespace
