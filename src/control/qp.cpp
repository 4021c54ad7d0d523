// Goldfarb–Idnani dual active-set QP solver; see qp.hpp for the problem, method and
// tolerances.  Implementation notes:
//  * Constraints are addressed by codes (qp.hpp): rows of C, then lower bounds, then
//    upper bounds.  A constraint is n_kᵀx ≥ b_k with n = C_iᵀ, e_i or −e_i.
//  * J is stored full (n×n) in J_, R in the top-left q×q corner of R_, both column-major
//    with leading dimension n_max.  Column rotations on J touch contiguous memory.
//  * Nothing here allocates: every Eigen expression writes into a preallocated block with
//    noalias() or is a coefficient-wise/reduction expression.
#include "control/qp.hpp"

#include <algorithm>
#include <cmath>

namespace biped::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();

// Givens rotation (c, s) with c·a + s·b = h ≥ 0 and −s·a + c·b = 0, without overflow.
inline void givens(double a, double b, double& c, double& s, double& h) {
  if (b == 0.0) {
    c = a >= 0.0 ? 1.0 : -1.0;
    s = 0.0;
    h = std::abs(a);
  } else if (std::abs(a) >= std::abs(b)) {
    const double t = b / a;
    const double w = std::sqrt(1.0 + t * t);
    c = (a > 0.0 ? 1.0 : -1.0) / w;
    s = c * t;
    h = std::abs(a) * w;
  } else {
    const double t = a / b;
    const double w = std::sqrt(1.0 + t * t);
    s = (b > 0.0 ? 1.0 : -1.0) / w;
    c = s * t;
    h = std::abs(b) * w;
  }
}

// (x, y) ← (c·x + s·y, −s·x + c·y), element-wise over two contiguous columns.
inline void rotate(double* __restrict x, double* __restrict y, int len, double c, double s) {
  for (int i = 0; i < len; ++i) {
    const double xi = x[i];
    const double yi = y[i];
    x[i] = c * xi + s * yi;
    y[i] = -s * xi + c * yi;
  }
}

}  // namespace

const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::Solved: return "solved";
    case QpStatus::Infeasible: return "infeasible";
    case QpStatus::IterationLimit: return "iteration_limit";
    case QpStatus::NumericalFailure: return "numerical_failure";
    case QpStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}

// The problem data of one solve, by reference.
struct QpWorkspace::Problem {
  const Eigen::Ref<const Eigen::MatrixXd>& H;
  const Eigen::Ref<const Eigen::VectorXd>& g;
  const Eigen::Ref<const Eigen::MatrixXd>& C;
  const Eigen::Ref<const Eigen::VectorXd>& c;
  const Eigen::Ref<const Eigen::VectorXd>& lb;
  const Eigen::Ref<const Eigen::VectorXd>& ub;
  int n, m;
};

QpWorkspace::QpWorkspace(int n_max, int m_max)
    : n_max_(std::max(n_max, 1)), m_max_(std::max(m_max, 0)) {
  const int N = n_max_, M = m_max_;
  H_prev_.setZero(N, N);
  J0_.setZero(N, N);
  J_.setZero(N, N);
  R_.setZero(N, N);
  for (Eigen::VectorXd* v : {&x_, &d_, &z_, &np_, &tmp_, &hx_, &ctl_, &mu_lower_, &mu_upper_})
    v->setZero(N);
  r_.setZero(N + 1);
  u_.setZero(N + 1);
  for (Eigen::VectorXd* v : {&slack_g_, &row_norm_, &cx_, &lambda_}) v->setZero(std::max(M, 1));
  active_.setZero(N);
  prev_active_.setZero(N);
  is_active_.setZero(M + 2 * N);
}

QpConstraintId QpWorkspace::decode(int code) const {
  if (code < m_) return {QpConstraintKind::General, code};
  if (code < m_ + n_) return {QpConstraintKind::LowerBound, code - m_};
  return {QpConstraintKind::UpperBound, code - m_ - n_};
}

// H = UᵀU by an up-looking Cholesky (U built in J_), then J0_ = U⁻¹ column by column.
bool QpWorkspace::factorize(const Eigen::Ref<const Eigen::MatrixXd>& H, int n) {
  auto U = J_.topLeftCorner(n, n);
  double max_diag = 0.0;
  condition_ = std::numeric_limits<double>::quiet_NaN();
  for (int j = 0; j < n; ++j) max_diag = std::max(max_diag, H(j, j));
  if (!(max_diag > 0.0) || !std::isfinite(max_diag)) return false;
  const double pivot_min = n * kEps * max_diag;
  for (int j = 0; j < n; ++j) {
    auto col = U.col(j).head(j);
    col = H.col(j).head(j);
    if (j > 0) U.topLeftCorner(j, j).transpose().triangularView<Eigen::Lower>().solveInPlace(col);
    const double dj = H(j, j) - col.squaredNorm();
    if (!(dj > pivot_min)) {  // also catches NaN
      // numerically singular: a pivot below n·ε·max H_ii means cond₂(H) beyond ~1/(n·ε)
      if (!std::isnan(dj)) condition_ = std::numeric_limits<double>::infinity();
      return false;
    }
    U(j, j) = std::sqrt(dj);
  }
  invert_factor(n);
  return true;
}

void QpWorkspace::invert_factor(int n) {
  auto U = J_.topLeftCorner(n, n);
  auto X = J0_.topLeftCorner(n, n);
  for (int j = 0; j < n; ++j) {
    const double xjj = 1.0 / U(j, j);
    if (j > 0) {
      X.col(j).head(j).noalias() = X.topLeftCorner(j, j).triangularView<Eigen::Upper>() * U.col(j).head(j);
      X.col(j).head(j) *= -xjj;
    }
    X(j, j) = xjj;
    X.col(j).tail(n - j - 1).setZero();
  }
  // κ_F = (‖U‖_F ‖U⁻¹‖_F)²: cond₂(U) ≤ ‖U‖_F ‖U⁻¹‖_F ≤ n cond₂(U) and cond₂(H) = cond₂(U)², so
  // cond₂(H) ≤ κ_F ≤ n² cond₂(H); O(n²) beside the factorization's O(n³)
  double u2 = 0.0;
  for (int j = 0; j < n; ++j) u2 += U.col(j).head(j + 1).squaredNorm();  // U's upper triangle only
  condition_ = u2 * X.squaredNorm();                                    // X is zero below its diagonal
}

bool QpWorkspace::exists(const Problem& pr, int code) const {
  if (code < pr.m) return pr.c(code) > -kInf;
  if (code < pr.m + pr.n) return pr.lb(code - pr.m) > -kInf;
  return pr.ub(code - pr.m - pr.n) < kInf;
}

double QpWorkspace::rhs(const Problem& pr, int code) const {
  if (code < pr.m) return pr.c(code);
  if (code < pr.m + pr.n) return pr.lb(code - pr.m);
  return -pr.ub(code - pr.m - pr.n);
}

double QpWorkspace::slack(const Problem& pr, int code) const {
  const int n = pr.n;
  if (code < pr.m) return pr.C.row(code).dot(x_.head(n)) - pr.c(code);
  if (code < pr.m + n) return x_(code - pr.m) - pr.lb(code - pr.m);
  const int i = code - pr.m - n;
  return pr.ub(i) - x_(i);
}

void QpWorkspace::direction(const Problem& pr, int code) {
  const int n = pr.n;
  auto J = J_.topLeftCorner(n, n);
  if (code < pr.m) {
    np_.head(n) = pr.C.row(code).transpose();
    d_.head(n).noalias() = J.transpose() * np_.head(n);
  } else if (code < pr.m + n) {
    d_.head(n) = J.row(code - pr.m).transpose();
  } else {
    d_.head(n) = -J.row(code - pr.m - n).transpose();
  }
}

// Zeroes d_(q+1..n−1) by rotations of J's columns, then appends d_(0..q) as R's column q.
void QpWorkspace::add_to_factor(int n) {
  const int q = q_;
  const int ld = n_max_;
  double* J = J_.data();
  for (int j = n - 1; j > q; --j) {
    if (d_(j) == 0.0) continue;
    double c, s, h;
    givens(d_(j - 1), d_(j), c, s, h);
    d_(j - 1) = h;
    d_(j) = 0.0;
    rotate(J + (j - 1) * ld, J + j * ld, n, c, s);
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  ++q_;
}

// Removes the k-th active constraint: shifts R's columns left and restores the
// triangular form with rotations of rows (j, j+1), applied to J's columns too.
void QpWorkspace::drop_from_factor(int k, int n) {
  const int q = q_;
  const int ld = n_max_;
  double* J = J_.data();
  is_active_(active_(k)) = 0;
  for (int j = k; j < q - 1; ++j) {
    R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    active_(j) = active_(j + 1);
    u_(j) = u_(j + 1);
  }
  for (int j = k; j < q - 1; ++j) {
    const double b = R_(j + 1, j);
    if (b == 0.0) continue;
    double c, s, h;
    givens(R_(j, j), b, c, s, h);
    R_(j, j) = h;
    R_(j + 1, j) = 0.0;
    for (int jj = j + 1; jj < q - 1; ++jj) {
      const double ra = R_(j, jj), rb = R_(j + 1, jj);
      R_(j, jj) = c * ra + s * rb;
      R_(j + 1, jj) = -s * ra + c * rb;
    }
    rotate(J + j * ld, J + (j + 1) * ld, n, c, s);
  }
  --q_;
}

// With the active set held as equalities: x = J·[w; (Jᵀg)₂] with Rᵀw = b_A, and
// u = R⁻¹(w − (Jᵀg)₁).
void QpWorkspace::equality_start(const Problem& pr) {
  const int n = pr.n, q = q_;
  auto J = J_.topLeftCorner(n, n);
  tmp_.head(n).noalias() = J.transpose() * pr.g;
  for (int j = 0; j < q; ++j) r_(j) = rhs(pr, active_(j));
  auto Rq = R_.topLeftCorner(q, q);
  Rq.transpose().triangularView<Eigen::Lower>().solveInPlace(r_.head(q));  // r = w
  u_.head(q) = r_.head(q) - tmp_.head(q);
  Rq.triangularView<Eigen::Upper>().solveInPlace(u_.head(q));
  tmp_.head(q) = r_.head(q);
  x_.head(n).noalias() = J * tmp_.head(n);
}

QpResult QpWorkspace::solve(const Eigen::Ref<const Eigen::MatrixXd>& H,
                            const Eigen::Ref<const Eigen::VectorXd>& g,
                            const Eigen::Ref<const Eigen::MatrixXd>& C,
                            const Eigen::Ref<const Eigen::VectorXd>& c,
                            const Eigen::Ref<const Eigen::VectorXd>& lb,
                            const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& s,
                            bool warm_start) {
  return solve_impl(nullptr, nullptr, H, g, C, c, lb, ub, s, warm_start);
}

QpResult QpWorkspace::solve_with_factor(const Eigen::Ref<const Eigen::MatrixXd>& U,
                                        const Eigen::Ref<const Eigen::VectorXd>& x0,
                                        const Eigen::Ref<const Eigen::MatrixXd>& H,
                                        const Eigen::Ref<const Eigen::VectorXd>& g,
                                        const Eigen::Ref<const Eigen::MatrixXd>& C,
                                        const Eigen::Ref<const Eigen::VectorXd>& c,
                                        const Eigen::Ref<const Eigen::VectorXd>& lb,
                                        const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& s,
                                        bool warm_start) {
  return solve_impl(&U, &x0, H, g, C, c, lb, ub, s, warm_start);
}

QpResult QpWorkspace::solve_impl(const Eigen::Ref<const Eigen::MatrixXd>* U_given,
                                 const Eigen::Ref<const Eigen::VectorXd>* x0,
                                 const Eigen::Ref<const Eigen::MatrixXd>& H,
                                 const Eigen::Ref<const Eigen::VectorXd>& g,
                                 const Eigen::Ref<const Eigen::MatrixXd>& C,
                                 const Eigen::Ref<const Eigen::VectorXd>& c,
                                 const Eigen::Ref<const Eigen::VectorXd>& lb,
                                 const Eigen::Ref<const Eigen::VectorXd>& ub, const QpSettings& s,
                                 bool warm_start) {
  QpResult res;
  const int n = static_cast<int>(H.rows());
  const int m = static_cast<int>(C.rows());

  // ---- dimensions -------------------------------------------------------------------
  const bool dims_ok = n >= 1 && n <= n_max_ && m <= m_max_ && H.cols() == n && g.size() == n &&
                       (m == 0 || C.cols() == n) && c.size() == m && lb.size() == n &&
                       ub.size() == n && (!U_given || (U_given->rows() == n && U_given->cols() == n)) &&
                       (!x0 || x0->size() == n);
  if (!dims_ok) {
    res.status = QpStatus::InvalidInput;
    n_ = m_ = q_ = 0;
    warm_valid_ = false;
    return res;
  }

  // Previous active set for a warm start (before anything is reset).
  int q_prev = 0;
  if (warm_start && warm_valid_ && n == n_ && m == m_) {
    q_prev = q_;
    prev_active_.head(q_prev) = active_.head(q_prev);
  }
  for (int j = 0; j < q_; ++j) is_active_(active_(j)) = 0;
  n_ = n;
  m_ = m;
  q_ = 0;
  warm_valid_ = true;
  x_.head(n).setZero();
  const Problem pr{H, g, C, c, lb, ub, n, m};
  int candidate = -1;  // constraint being added when the loop stopped (its multiplier: up)
  double up = 0.0;

  // ---- data checks --------------------------------------------------------------------
  bool nan = !H.allFinite() || !g.allFinite() || (m > 0 && !C.allFinite()) || (x0 && !x0->allFinite());
  bool infeasible = false;
  for (int i = 0; i < m; ++i) {
    if (std::isnan(c(i))) nan = true;
    if (c(i) == kInf) infeasible = true;
  }
  for (int i = 0; i < n; ++i) {
    if (std::isnan(lb(i)) || std::isnan(ub(i))) nan = true;
    if (lb(i) > ub(i) || lb(i) == kInf || ub(i) == -kInf) infeasible = true;
  }
  if (nan || infeasible) {
    warm_valid_ = false;
    res.status = nan ? QpStatus::NumericalFailure : QpStatus::Infeasible;
    finish(pr, up, candidate, s, res);
    return res;
  }

  // ---- factorization: J = U⁻¹, x = H⁻¹g -------------------------------------------------
  const bool reuse = !U_given && s.reuse_factorization && have_factor_ && factor_n_ == n &&
                     (H.array() == H_prev_.topLeftCorner(n, n).array()).all();
  if (U_given) {
    // the given factor, its diagonal made positive (a row's sign does not change UᵀU)
    auto U = J_.topLeftCorner(n, n);
    bool ok = true;
    for (int j = 0; j < n; ++j) {
      const double sign = (*U_given)(j, j) < 0.0 ? -1.0 : 1.0;
      for (int k = j; k < n; ++k) U(j, k) = sign * (*U_given)(j, k);
      ok = ok && U(j, j) > 0.0 && std::isfinite(U(j, j));
    }
    have_factor_ = false;  // the next solve factorizes its own H
    if (!ok) {
      warm_valid_ = false;
      res.condition_estimate = std::numeric_limits<double>::infinity();
      res.status = QpStatus::NumericalFailure;
      finish(pr, up, candidate, s, res);
      return res;
    }
    invert_factor(n);
  } else if (!reuse) {
    have_factor_ = false;
    H_prev_.topLeftCorner(n, n) = H;
    if (!factorize(H, n)) {
      warm_valid_ = false;
      res.condition_estimate = condition_;
      res.status = QpStatus::NumericalFailure;
      finish(pr, up, candidate, s, res);
      return res;
    }
    have_factor_ = true;
    factor_n_ = n;
  }
  res.factorization_reused = reuse;
  res.condition_estimate = condition_;
  auto J = J_.topLeftCorner(n, n);
  J = J0_.topLeftCorner(n, n);
  if (x0) {
    x_.head(n) = *x0;
  } else {
    tmp_.head(n).noalias() = J.transpose() * g;
    x_.head(n).noalias() = J * tmp_.head(n);
  }

  if (m > 0) {
    row_norm_.head(m).setZero();
    for (int j = 0; j < n; ++j) row_norm_.head(m) += C.col(j).cwiseAbs2();
    row_norm_.head(m) = row_norm_.head(m).cwiseSqrt();
  }
  const double dep2 = s.dependence_tol * s.dependence_tol;

  // ---- warm start: re-add the previous active set, then drop negative multipliers -----
  for (int k = 0; k < q_prev; ++k) {
    const int code = prev_active_(k);
    if (!exists(pr, code) || is_active_(code) || q_ == n) continue;
    direction(pr, code);
    const double d2 = d_.segment(q_, n - q_).squaredNorm();
    if (!(d2 > dep2 * d_.head(n).squaredNorm())) continue;  // dependent (or zero row)
    active_(q_) = code;
    is_active_(code) = 1;
    add_to_factor(n);
  }
  if (q_ > 0) {
    for (;;) {
      equality_start(pr);
      int worst = -1;
      double most_negative = 0.0;
      for (int j = 0; j < q_; ++j) {
        if (u_(j) < most_negative) {
          most_negative = u_(j);
          worst = j;
        }
      }
      if (worst < 0) break;
      drop_from_factor(worst, n);
      if (q_ == 0) {
        tmp_.head(n).noalias() = J.transpose() * g;
        x_.head(n).noalias() = J * tmp_.head(n);
        break;
      }
    }
  }
  res.warm_start_active = q_;

  // ---- the dual method ------------------------------------------------------------------
  const double ftol = s.feasibility_tol;
  int iter = 0;
  QpStatus status = QpStatus::Solved;
  for (;;) {
    // Step 1: the most violated constraint, by slack / ‖normal‖.
    int p = -1;
    double best = 0.0;
    if (m > 0) {
      slack_g_.head(m).noalias() = C * x_.head(n);
      slack_g_.head(m) -= c;
      for (int i = 0; i < m; ++i) {
        const double si = slack_g_(i);
        if (is_active_(i) || !(si < -ftol * (row_norm_(i) + std::abs(c(i))))) continue;
        const double score = si / (row_norm_(i) > 0.0 ? row_norm_(i) : 1.0);
        if (score < best) {
          best = score;
          p = i;
        }
      }
    }
    for (int i = 0; i < n; ++i) {
      if (lb(i) > -kInf && !is_active_(m + i)) {
        const double si = x_(i) - lb(i);
        if (si < -ftol * (1.0 + std::abs(lb(i))) && si < best) {
          best = si;
          p = m + i;
        }
      }
      if (ub(i) < kInf && !is_active_(m + n + i)) {
        const double si = ub(i) - x_(i);
        if (si < -ftol * (1.0 + std::abs(ub(i))) && si < best) {
          best = si;
          p = m + n + i;
        }
      }
    }
    if (p < 0) break;  // primal feasible: optimal

    candidate = p;
    up = 0.0;
    double sp = slack(pr, p);
    bool added = false;
    while (!added) {
      if (iter >= s.max_iterations) {
        status = QpStatus::IterationLimit;
        break;
      }
      ++iter;
      const int q = q_;
      // Step 2: primal direction z = J₂d₂, dual direction r = R⁻¹d₁.
      direction(pr, p);
      const double d2 = d_.segment(q, n - q).squaredNorm();
      const bool dependent = !(d2 > dep2 * d_.head(n).squaredNorm());
      if (!dependent) z_.head(n).noalias() = J.rightCols(n - q) * d_.segment(q, n - q);
      r_.head(q) = d_.head(q);
      R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r_.head(q));

      // Step 3: partial step length t1 (first active multiplier to reach zero).
      const double r_min =
          (dependent && q > 0) ? 1e-12 * r_.head(q).cwiseAbs().maxCoeff() : 0.0;
      double t1 = kInf;
      int l = -1;
      for (int j = 0; j < q; ++j) {
        if (r_(j) > r_min) {
          const double t = u_(j) / r_(j);
          if (t < t1) {
            t1 = t;
            l = j;
          }
        }
      }
      if (dependent) {
        if (l < 0) {
          status = QpStatus::Infeasible;
          break;
        }
        // Dual-only step, then drop constraint l.
        for (int j = 0; j < q; ++j) u_(j) = std::max(0.0, u_(j) - t1 * r_(j));
        up += t1;
        u_(l) = 0.0;
        drop_from_factor(l, n);
        continue;
      }
      const double t2 = std::max(0.0, -sp / d2);  // full step: n_pᵀz = ‖d₂‖²
      const double t = std::min(t1, t2);
      x_.head(n) += t * z_.head(n);
      for (int j = 0; j < q; ++j) u_(j) = std::max(0.0, u_(j) - t * r_(j));
      up += t;
      if (t2 <= t1) {
        active_(q) = p;
        is_active_(p) = 1;
        u_(q) = up;
        add_to_factor(n);
        added = true;
        candidate = -1;
        up = 0.0;
      } else {
        u_(l) = 0.0;
        drop_from_factor(l, n);
        sp = slack(pr, p);
      }
    }
    if (status != QpStatus::Solved) break;
  }
  res.status = status;
  res.iterations = iter;
  finish(pr, up, candidate, s, res);
  return res;
}

// Multipliers from the active set (plus the constraint being added, if the loop stopped
// in the middle of a step), objective and KKT residuals.
void QpWorkspace::finish(const Problem& pr, double u_candidate, int candidate,
                         const QpSettings& s, QpResult& res) {
  const int n = pr.n, m = pr.m;
  lambda_.head(m).setZero();
  mu_lower_.head(n).setZero();
  mu_upper_.head(n).setZero();
  auto put = [&](int code, double value) {
    if (code < m) lambda_(code) = value;
    else if (code < m + n) mu_lower_(code - m) = value;
    else mu_upper_(code - m - n) = value;
  };
  for (int j = 0; j < q_; ++j) put(active_(j), u_(j));
  if (candidate >= 0) put(candidate, u_candidate);
  res.active_count = q_;

  auto x = x_.head(n);
  hx_.head(n).noalias() = pr.H * x;
  res.objective = 0.5 * x.dot(hx_.head(n)) - pr.g.dot(x);
  if (!s.check_kkt) return;

  auto lam = lambda_.head(m);
  auto mul = mu_lower_.head(n);
  auto muu = mu_upper_.head(n);
  double ctl_norm = 0.0;
  if (m > 0) {
    ctl_.head(n).noalias() = pr.C.transpose() * lam;
    ctl_norm = ctl_.head(n).lpNorm<Eigen::Infinity>();
    cx_.head(m).noalias() = pr.C * x;
  } else {
    ctl_.head(n).setZero();
  }
  tmp_.head(n) = hx_.head(n) - pr.g - ctl_.head(n) - mul + muu;
  const double mul_norm = mul.lpNorm<Eigen::Infinity>();
  const double muu_norm = muu.lpNorm<Eigen::Infinity>();
  const double lam_norm = m > 0 ? lam.lpNorm<Eigen::Infinity>() : 0.0;
  const double S = 1.0 + std::max({hx_.head(n).lpNorm<Eigen::Infinity>(),
                                   pr.g.lpNorm<Eigen::Infinity>(), ctl_norm, mul_norm, muu_norm});
  const double D = 1.0 + std::max({lam_norm, mul_norm, muu_norm});
  double P = x.lpNorm<Eigen::Infinity>();
  double viol = 0.0, dual = 0.0, comp = 0.0;
  for (int i = 0; i < m; ++i) {
    P = std::max(P, std::abs(cx_(i)));
    dual = std::max(dual, -lam(i));
    if (!std::isfinite(pr.c(i))) continue;
    P = std::max(P, std::abs(pr.c(i)));
    const double si = cx_(i) - pr.c(i);
    viol = std::max(viol, -si);
    comp = std::max(comp, std::abs(lam(i) * si));
  }
  for (int i = 0; i < n; ++i) {
    dual = std::max({dual, -mul(i), -muu(i)});
    if (std::isfinite(pr.lb(i))) {
      P = std::max(P, std::abs(pr.lb(i)));
      const double si = x(i) - pr.lb(i);
      viol = std::max(viol, -si);
      comp = std::max(comp, std::abs(mul(i) * si));
    }
    if (std::isfinite(pr.ub(i))) {
      P = std::max(P, std::abs(pr.ub(i)));
      const double si = pr.ub(i) - x(i);
      viol = std::max(viol, -si);
      comp = std::max(comp, std::abs(muu(i) * si));
    }
  }
  P += 1.0;
  res.stationarity = tmp_.head(n).lpNorm<Eigen::Infinity>() / S;
  res.primal_infeasibility = std::max(0.0, viol) / P;
  res.dual_infeasibility = std::max(0.0, dual) / D;
  res.complementarity = comp / (P * D);
  const double tol = s.kkt_tol;
  res.kkt_ok = res.status == QpStatus::Solved && res.stationarity <= tol &&
               res.primal_infeasibility <= tol && res.dual_infeasibility <= tol &&
               res.complementarity <= tol;
}

}  // namespace biped::control
