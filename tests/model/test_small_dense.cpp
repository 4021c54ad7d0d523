// small_dense.hpp's fixed-size Cholesky and pivoted LU: against Eigen's LLT and PartialPivLU
// (the same algorithms; they differ only in the order of the operations, so to rounding), by
// the residual of their solutions, on the model's own mass matrices, and on the failures
// (not positive definite, singular, not finite) that the plant's callers rely on.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <random>

#include "model/dynamics.hpp"
#include "model/small_dense.hpp"

using namespace biped;

namespace {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

Mat9 random_matrix(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat9 a;
  for (int j = 0; j < 9; ++j)
    for (int i = 0; i < 9; ++i) a(i, j) = u(rng);
  return a;
}

// ‖A x − b‖ / (‖A‖ ‖x‖ + ‖b‖): of the order of the unit round-off for a backward-stable solve.
template <class M, class V>
double relative_residual(const M& a, const V& x, const V& b) {
  return (a * x - b).norm() / (a.norm() * x.norm() + b.norm());
}

}  // namespace

TEST(SmallDense, CholeskyMatchesEigenOnRandomSpdMatrices) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat9 r = random_matrix(rng);
    const Mat9 a = r * r.transpose() + 0.1 * Mat9::Identity();
    const Vec9 b = random_matrix(rng).col(0);
    model::FixedCholesky<9> ours(a);
    ASSERT_TRUE(ours.ok());
    const Eigen::LLT<Mat9> eigen(a);
    const Mat9 l_ours = ours.matrix_l().triangularView<Eigen::Lower>();
    const Mat9 l_eigen = eigen.matrixL();
    EXPECT_LT((l_ours - l_eigen).cwiseAbs().maxCoeff(), 1e-13 * l_eigen.cwiseAbs().maxCoeff()) << trial;
    const Vec9 x = ours.solve(b);
    const Vec9 xe = eigen.solve(b);
    EXPECT_LT(relative_residual(a, x, b), 1e-15) << trial;
    EXPECT_LT((x - xe).norm(), 1e-9 * xe.norm()) << trial;  // cond(a) ≲ 1e3·‖r‖² here
  }
}

TEST(SmallDense, CholeskySolvesTheModelsMassMatrixWithManyRightHandSides) {
  const model::Model m = model::default_model();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> angle(-1.5, 1.5);
  for (int trial = 0; trial < 50; ++trial) {
    model::VecQd q = model::standing_posture(m, 0.0);
    for (int i = 2; i < model::kNq; ++i) q[i] = angle(rng);
    const model::MatQd M = model::mass_matrix(m, q);
    Eigen::Matrix<double, 9, 18> B;
    for (int c = 0; c < 18; ++c) B.col(c) = random_matrix(rng).col(c % 9);
    const model::FixedCholesky<9> ours(M);
    ASSERT_TRUE(ours.ok());
    const Eigen::Matrix<double, 9, 18> X = ours.solve(B);
    const Eigen::Matrix<double, 9, 18> Xe = Eigen::LLT<model::MatQd>(M).solve(B);
    for (int c = 0; c < 18; ++c) {
      EXPECT_LT(relative_residual(M, X.col(c).eval(), B.col(c).eval()), 1e-15);
      EXPECT_LT((X.col(c) - Xe.col(c)).norm(), 1e-10 * Xe.col(c).norm());
    }
  }
}

TEST(SmallDense, CholeskyRefusesMatricesThatAreNotPositiveDefinite) {
  Mat9 a = Mat9::Identity();
  a(4, 4) = -1.0;
  model::FixedCholesky<9> c(a);
  EXPECT_FALSE(c.ok());
  const Vec9 x = c.solve(Vec9::Ones().eval());
  EXPECT_TRUE(x.array().isNaN().all());  // the plant's finiteness check sees it
  a(4, 4) = 0.0;
  EXPECT_FALSE(c.compute(a));
  a(4, 4) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.compute(a));
  a(4, 4) = 2.0;
  EXPECT_TRUE(c.compute(a));  // and it recovers
  EXPECT_DOUBLE_EQ(c.solve(Vec9::Ones().eval())[4], 0.5);
}

TEST(SmallDense, PivotedLuMatchesEigensPartialPivLu) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Mat9 a = random_matrix(rng);
    const Vec9 b = random_matrix(rng).col(1);
    model::FixedPivotedLu<9> ours;
    ASSERT_EQ(ours.compute(a), 0);
    const Eigen::PartialPivLU<Mat9> eigen(a);
    // the same pivots (the largest entry of each column) give the same factors, to rounding
    EXPECT_LT((ours.matrix_lu() - eigen.matrixLU()).cwiseAbs().maxCoeff(), 1e-10) << trial;
    Vec9 x = b;
    ours.solve_in_place(x);
    EXPECT_LT(relative_residual(a, x, b), 1e-15) << trial;
    const Vec9 xe = eigen.solve(b);
    EXPECT_LT((x - xe).norm(), 1e-8 * xe.norm()) << trial;
  }
}

TEST(SmallDense, PivotedLuPivotsAndReportsSingularity) {
  // a zero leading entry needs a row swap: without pivoting the first pivot would be 0
  Mat9 a = Mat9::Identity();
  a.row(0).swap(a.row(5));
  model::FixedPivotedLu<9> lu;
  ASSERT_EQ(lu.compute(a), 0);
  Vec9 b;
  b << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  Vec9 x = b;
  lu.solve_in_place(x);
  EXPECT_EQ((a * x - b).cwiseAbs().maxCoeff(), 0.0);
  // two equal rows: the second pivot vanishes exactly after the first elimination
  Mat9 e = Mat9::Identity();
  e(0, 1) = 1.0;
  e.row(1) = e.row(0);
  EXPECT_EQ(lu.compute(e), 2);
  Mat9 z = Mat9::Identity();
  z.col(6).setZero();
  EXPECT_EQ(lu.compute(z), 7);  // exactly singular at k = 6: as SUNDIALS' dense LU reports it
  z(6, 6) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(lu.compute(z), 7);
}

TEST(SmallDense, PivotedLuAtEighteen) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, 18, 18> a;
  for (int j = 0; j < 18; ++j)
    for (int i = 0; i < 18; ++i) a(i, j) = u(rng);
  Eigen::Matrix<double, 18, 1> b = a.col(0).reverse(), x = b;
  model::FixedPivotedLu<18> lu;
  ASSERT_EQ(lu.compute(a), 0);
  lu.solve_in_place(x);
  EXPECT_LT(relative_residual(a, x, b), 1e-15);
  EXPECT_LT((lu.matrix_lu() - Eigen::PartialPivLU<Eigen::Matrix<double, 18, 18>>(a).matrixLU()).cwiseAbs().maxCoeff(),
            1e-10);
}
