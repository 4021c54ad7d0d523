#pragma once
// Dense factorizations of the model's small fixed-size systems, written out for a size N known
// at compile time: the 9 × 9 mass matrix of Eq. 1 (Cholesky, at every right-hand side and
// Jacobian) and the 9 × 9 Schur complement of CVODE's Newton matrix (pivoted LU, plant.cpp).
//
//   Cholesky  A = L Lᵀ:   L_jj = √(A_jj − Σ_{k<j} L_jk²),
//                          L_ij = (A_ij − Σ_{k<j} L_ik L_jk) / L_jj            (i > j)
//   LU        P A = L U:   at column k the row with the largest |a_ik| (i ≥ k) is swapped
//                          to k (partial pivoting), l_ik = a_ik / a_kk, a_ij −= l_ik a_kj
//
// They are the textbook algorithms, the same as Eigen's LLT and PartialPivLU; they differ from
// those only in the order of the floating-point operations (Eigen reaches its fixed-size
// matrices through run-time-size kernels, blocked for vectors it never has here, which cost
// more than the arithmetic at N = 9). Tests: tests/model/test_small_dense.cpp, against Eigen
// to rounding and by the residual. Both are plain loops over fixed-size arrays: no allocation.
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <limits>

namespace biped::model {

// A = L Lᵀ of a symmetric positive definite N × N matrix (its lower triangle is read).
template <int N>
class FixedCholesky {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  FixedCholesky() = default;
  explicit FixedCholesky(const Mat& a) { compute(a); }

  // False when A is not numerically positive definite (a pivot ≤ 0 or not finite); solve()
  // then gives NaN, so that a caller's finiteness check sees it.
  bool compute(const Mat& a) {
    ok_ = true;
    for (int j = 0; j < N; ++j) {
      double d = a(j, j);
      for (int k = 0; k < j; ++k) d -= l_(j, k) * l_(j, k);
      if (!(d > 0.0) || !std::isfinite(d)) {
        ok_ = false;
        return false;
      }
      l_(j, j) = std::sqrt(d);
      inv_diag_[j] = 1.0 / l_(j, j);
      for (int i = j + 1; i < N; ++i) {
        double s = a(i, j);
        for (int k = 0; k < j; ++k) s -= l_(i, k) * l_(j, k);
        l_(i, j) = s * inv_diag_[j];
      }
    }
    return true;
  }
  bool ok() const { return ok_; }
  const Mat& matrix_l() const { return l_; }  // lower triangle

  // X = A⁻¹ B for an N × K right-hand side (any K), in place.
  template <typename Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& b) const {
    if (!ok_) {
      b.setConstant(std::numeric_limits<double>::quiet_NaN());
      return;
    }
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      for (int i = 0; i < N; ++i) {  // L y = b
        double s = b(i, c);
        for (int k = 0; k < i; ++k) s -= l_(i, k) * b(k, c);
        b(i, c) = s * inv_diag_[i];
      }
      for (int i = N - 1; i >= 0; --i) {  // Lᵀ x = y
        double s = b(i, c);
        for (int k = i + 1; k < N; ++k) s -= l_(k, i) * b(k, c);
        b(i, c) = s * inv_diag_[i];
      }
    }
  }
  template <typename Derived>
  typename Derived::PlainObject solve(const Eigen::MatrixBase<Derived>& b) const {
    typename Derived::PlainObject x = b;
    solve_in_place(x);
    return x;
  }

 private:
  Mat l_ = Mat::Zero();
  std::array<double, N> inv_diag_{};
  bool ok_ = false;
};

// P A = L U with partial (row) pivoting of an N × N matrix.
template <int N>
class FixedPivotedLu {
 public:
  using Mat = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  // 0 on success; k + 1 when the k-th pivot is zero or not finite (singular), as SUNDIALS'
  // dense LU reports it. `a` may be an expression: it is evaluated into the factor's storage.
  template <typename Derived>
  int compute(const Eigen::MatrixBase<Derived>& a) {
    lu_ = a;
    for (int k = 0; k < N; ++k) {
      int p = k;
      double big = std::fabs(lu_(k, k));
      for (int i = k + 1; i < N; ++i) {
        const double v = std::fabs(lu_(i, k));
        if (v > big) {
          big = v;
          p = i;
        }
      }
      perm_[k] = p;
      if (p != k) lu_.row(k).swap(lu_.row(p));
      const double pivot = lu_(k, k);
      if (pivot == 0.0 || !std::isfinite(pivot)) return k + 1;
      const double inv = 1.0 / pivot;
      for (int i = k + 1; i < N; ++i) lu_(i, k) *= inv;
      for (int j = k + 1; j < N; ++j) {
        const double u = lu_(k, j);
        for (int i = k + 1; i < N; ++i) lu_(i, j) -= lu_(i, k) * u;
      }
    }
    return 0;
  }
  const Mat& matrix_lu() const { return lu_; }

  // x = A⁻¹ b, in place.
  void solve_in_place(Vec& b) const {
    for (int k = 0; k < N; ++k) {  // P b, then L y = P b (unit diagonal)
      if (perm_[k] != k) std::swap(b[k], b[perm_[k]]);
    }
    for (int j = 0; j < N; ++j) {
      const double y = b[j];
      for (int i = j + 1; i < N; ++i) b[i] -= lu_(i, j) * y;
    }
    for (int j = N - 1; j >= 0; --j) {  // U x = y
      b[j] /= lu_(j, j);
      const double x = b[j];
      for (int i = 0; i < j; ++i) b[i] -= lu_(i, j) * x;
    }
  }

 private:
  Mat lu_ = Mat::Zero();
  std::array<int, N> perm_{};
};

}  // namespace biped::model
