// Tests for the Goldfarb–Idnani QP solver (control/qp.hpp).
#include "control/qp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <numeric>
#include <random>
#include <vector>

// ---- allocation counting ------------------------------------------------------------------
// Global operator new/delete are replaced by counting versions.  Eigen's dense storage goes
// through std::malloc, not operator new, so on glibc malloc/calloc/realloc are interposed as
// well (forwarding to glibc's own allocator).  Counting is enabled only inside
// AllocationCounter's scope; otherwise these are transparent.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_new_calls{0};
std::atomic<long> g_malloc_calls{0};
void* volatile g_sink = nullptr;

void* counted_new(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_new_calls.fetch_add(1, std::memory_order_relaxed);
  void* p = std::malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t size, std::align_val_t al) {
  if (g_counting.load(std::memory_order_relaxed)) g_new_calls.fetch_add(1, std::memory_order_relaxed);
  const std::size_t a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, ((size ? size : 1) + a - 1) / a * a);
  if (!p) throw std::bad_alloc();
  return p;
}

struct AllocationCounter {
  AllocationCounter() {
    g_new_calls = 0;
    g_malloc_calls = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long new_calls() const { return g_new_calls.load(); }
  long malloc_calls() const { return g_malloc_calls.load(); }
};
}  // namespace

void* operator new(std::size_t size) { return counted_new(size); }
void* operator new[](std::size_t size) { return counted_new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_new(size); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_new(size); } catch (...) { return nullptr; }
}
void* operator new(std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void* operator new[](std::size_t size, std::align_val_t al) { return counted_new_aligned(size, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define BIPED_QP_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_malloc_calls.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
}
#else
#define BIPED_QP_COUNT_MALLOC 0
#endif

namespace {

using biped::control::QpResult;
using biped::control::QpSettings;
using biped::control::QpStatus;
using biped::control::QpWorkspace;
using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Qp {
  MatrixXd H, C;
  VectorXd g, c, lb, ub;
  VectorXd x, lam, mul, muu;  // the constructed solution (for known-solution problems)
  int n() const { return static_cast<int>(H.rows()); }
  int m() const { return static_cast<int>(C.rows()); }
};

QpResult solve(QpWorkspace& ws, const Qp& p, const QpSettings& s = {}, bool warm = false) {
  return ws.solve(p.H, p.g, p.C, p.c, p.lb, p.ub, s, warm);
}

MatrixXd random_spd(std::mt19937& rng, int n, double shift = 0.5) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd M(n, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = N(rng);
  MatrixXd H = M.transpose() * M / n;
  H.diagonal().array() += shift;
  return H;
}

MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd A(rows, cols);
  for (int i = 0; i < rows * cols; ++i) A.data()[i] = N(rng);
  return A;
}

// A strictly convex QP with a chosen solution x*, active set and multipliers.  At most n
// constraints are active (general rows are random, so the active normals are linearly
// independent and the multipliers unique); a fraction `degenerate` of the active ones get
// a zero multiplier.
Qp make_known(unsigned seed, int n, int m, double active_frac, double degenerate,
              bool bounds = true) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * U(rng); };
  Qp p;
  p.H = random_spd(rng, n);
  p.C = random_matrix(rng, m, n);
  p.x.resize(n);
  for (int i = 0; i < n; ++i) p.x(i) = uni(-1.0, 1.0);
  p.lam = VectorXd::Zero(m);
  p.mul = VectorXd::Zero(n);
  p.muu = VectorXd::Zero(n);
  p.c = p.C * p.x;
  std::vector<int> rows(m);
  std::iota(rows.begin(), rows.end(), 0);
  std::shuffle(rows.begin(), rows.end(), rng);
  const int ka = std::min<int>(static_cast<int>(std::lround(active_frac * m)), n / 2 + (n == 1));
  for (int k = 0; k < m; ++k) {
    const int i = rows[k];
    if (k < ka) {
      p.lam(i) = U(rng) < degenerate ? 0.0 : uni(0.2, 2.0);
    } else {
      p.c(i) -= uni(0.05, 1.0);
    }
  }
  p.lb = VectorXd::Constant(n, -kInf);
  p.ub = VectorXd::Constant(n, kInf);
  int budget = n - ka;
  for (int i = 0; i < n && bounds; ++i) {
    const double r = U(rng);
    const double mult = U(rng) < degenerate ? 0.0 : uni(0.2, 2.0);
    if (budget > 0 && r < 0.2) {
      p.lb(i) = p.x(i);
      if (U(rng) < 0.5) p.ub(i) = p.x(i) + uni(0.1, 1.0);
      p.mul(i) = mult;
      --budget;
    } else if (budget > 0 && r < 0.35) {
      p.ub(i) = p.x(i);
      if (U(rng) < 0.5) p.lb(i) = p.x(i) - uni(0.1, 1.0);
      p.muu(i) = mult;
      --budget;
    } else if (r < 0.7) {
      p.lb(i) = p.x(i) - uni(0.05, 1.0);
      p.ub(i) = p.x(i) + uni(0.05, 1.0);
    } else if (r < 0.8) {
      p.lb(i) = p.x(i) - uni(0.05, 1.0);
    }
  }
  p.g = p.H * p.x - p.C.transpose() * p.lam - p.mul + p.muu;
  return p;
}

double inf_norm(const VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// Independent KKT residuals (unscaled) of the workspace's answer.
void expect_kkt(const QpWorkspace& ws, const Qp& p, double tol) {
  const VectorXd x = ws.x(), lam = ws.lambda(), mul = ws.mu_lower(), muu = ws.mu_upper();
  const VectorXd stat = p.H * x - p.g - p.C.transpose() * lam - mul + muu;
  EXPECT_LE(inf_norm(stat), tol * (1.0 + inf_norm(p.g) + inf_norm(p.H * x)));
  const VectorXd cx = p.C * x;
  for (int i = 0; i < p.m(); ++i) {
    EXPECT_GE(lam(i), 0.0);
    EXPECT_GE(cx(i) - p.c(i), -tol * (1.0 + std::abs(p.c(i))));
    EXPECT_LE(std::abs(lam(i) * (cx(i) - p.c(i))), tol * (1.0 + lam(i)));
  }
  for (int i = 0; i < p.n(); ++i) {
    EXPECT_GE(mul(i), 0.0);
    EXPECT_GE(muu(i), 0.0);
    if (std::isfinite(p.lb(i))) {
      EXPECT_GE(x(i) - p.lb(i), -tol * (1.0 + std::abs(p.lb(i))));
      EXPECT_LE(std::abs(mul(i) * (x(i) - p.lb(i))), tol * (1.0 + mul(i)));
    } else {
      EXPECT_EQ(mul(i), 0.0);
    }
    if (std::isfinite(p.ub(i))) {
      EXPECT_LE(x(i) - p.ub(i), tol * (1.0 + std::abs(p.ub(i))));
      EXPECT_LE(std::abs(muu(i) * (p.ub(i) - x(i))), tol * (1.0 + muu(i)));
    } else {
      EXPECT_EQ(muu(i), 0.0);
    }
  }
}

void expect_solved_like(const QpWorkspace& ws, const QpResult& r, const Qp& p, double tol) {
  ASSERT_EQ(r.status, QpStatus::Solved) << to_string(r.status);
  EXPECT_TRUE(r.kkt_ok) << "stat " << r.stationarity << " primal " << r.primal_infeasibility
                        << " dual " << r.dual_infeasibility << " comp " << r.complementarity;
  const double scale = 1.0 + inf_norm(p.x);
  EXPECT_LE(inf_norm(ws.x() - p.x), tol * scale);
  const double mscale = 1.0 + std::max({inf_norm(p.lam), inf_norm(p.mul), inf_norm(p.muu)});
  EXPECT_LE(inf_norm(ws.lambda() - p.lam), 10 * tol * mscale);
  EXPECT_LE(inf_norm(ws.mu_lower() - p.mul), 10 * tol * mscale);
  EXPECT_LE(inf_norm(ws.mu_upper() - p.muu), 10 * tol * mscale);
  const double f = 0.5 * p.x.dot(p.H * p.x) - p.g.dot(p.x);
  EXPECT_NEAR(r.objective, f, tol * (1.0 + std::abs(f)));
  expect_kkt(ws, p, 1e-8);
}

// ---- known solutions ------------------------------------------------------------------------

TEST(QpKnownSolution, RandomProblemsUpToN100) {
  QpWorkspace ws(100, 200);
  int total = 0;
  for (int n : {1, 2, 3, 5, 8, 13, 20, 35, 50, 75, 100}) {
    for (int mf : {0, 1, 2}) {  // m = 0, n, 2n
      const int m = mf * n;
      for (unsigned seed = 0; seed < 4; ++seed) {
        SCOPED_TRACE(testing::Message() << "n=" << n << " m=" << m << " seed=" << seed);
        const Qp p = make_known(1000 * n + 10 * mf + seed, n, m, 0.15, 0.0);
        const QpResult r = solve(ws, p);
        expect_solved_like(ws, r, p, 1e-8);
        EXPECT_EQ(r.active_count, (p.lam.array() > 0).count() + (p.mul.array() > 0).count() +
                                      (p.muu.array() > 0).count());
        ++total;
      }
    }
  }
  EXPECT_EQ(total, 11 * 3 * 4);
}

TEST(QpKnownSolution, DegenerateZeroMultipliers) {
  QpWorkspace ws(60, 120);
  for (int n : {2, 4, 10, 30, 60}) {
    for (unsigned seed = 0; seed < 6; ++seed) {
      SCOPED_TRACE(testing::Message() << "n=" << n << " seed=" << seed);
      const Qp p = make_known(77 + 31 * n + seed, n, 2 * n, 0.25, 0.4);
      expect_solved_like(ws, solve(ws, p), p, 1e-8);
    }
  }
}

TEST(QpKnownSolution, ManyActiveFullRank) {
  // Up to n active constraints (half general rows, the rest bounds).
  QpWorkspace ws(40, 80);
  for (unsigned seed = 0; seed < 8; ++seed) {
    const Qp p = make_known(500 + seed, 40, 80, 0.5, 0.1);
    SCOPED_TRACE(seed);
    expect_solved_like(ws, solve(ws, p), p, 1e-8);
  }
}

TEST(QpKnownSolution, BoundsOnlyAndZeroRowC) {
  QpWorkspace ws(30, 10);
  for (unsigned seed = 0; seed < 5; ++seed) {
    Qp p = make_known(900 + seed, 30, 0, 0.0, 0.2);
    ASSERT_EQ(p.C.rows(), 0);
    expect_solved_like(ws, solve(ws, p), p, 1e-8);
  }
  // Unconstrained, with a 0×0 C: x = H⁻¹g.
  std::mt19937 rng(3);
  Qp p;
  p.H = random_spd(rng, 7);
  p.g = random_matrix(rng, 7, 1);
  p.C = MatrixXd(0, 0);
  p.c = VectorXd(0);
  p.lb = VectorXd::Constant(7, -kInf);
  p.ub = VectorXd::Constant(7, kInf);
  const QpResult r = solve(ws, p);
  ASSERT_EQ(r.status, QpStatus::Solved);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LE(inf_norm(ws.x() - p.H.llt().solve(p.g)), 1e-12);
  EXPECT_TRUE(r.kkt_ok);
}

TEST(QpKnownSolution, EqualBoundsFixVariable) {
  QpWorkspace ws(3, 1);
  Qp p;
  p.H = MatrixXd::Identity(3, 3);
  p.g = VectorXd::Constant(3, 2.0);
  p.C = MatrixXd(0, 3);
  p.c = VectorXd(0);
  p.lb = VectorXd::Constant(3, -kInf);
  p.ub = VectorXd::Constant(3, kInf);
  p.lb(1) = p.ub(1) = 0.5;  // x_1 = 0.5, pulled up by g: upper multiplier 1.5
  const QpResult r = solve(ws, p);
  ASSERT_EQ(r.status, QpStatus::Solved);
  EXPECT_NEAR(ws.x()(1), 0.5, 1e-14);
  EXPECT_NEAR(ws.x()(0), 2.0, 1e-14);
  EXPECT_NEAR(ws.mu_upper()(1), 1.5, 1e-14);
  EXPECT_EQ(ws.mu_lower()(1), 0.0);
  EXPECT_TRUE(r.kkt_ok);
}

// ---- brute force on tiny problems ----------------------------------------------------------

struct BruteForce {
  bool feasible = false;
  VectorXd x;
  double f = kInf;
};

// Enumerates every set of ≤ n constraints, solves its equality-constrained QP by the KKT
// system, and keeps the primal-feasible one with multipliers ≥ 0 (lowest objective).
BruteForce brute_force(const Qp& p) {
  const int n = p.n();
  std::vector<VectorXd> normals;
  std::vector<double> rhs;
  for (int i = 0; i < p.m(); ++i) {
    normals.push_back(p.C.row(i).transpose());
    rhs.push_back(p.c(i));
  }
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(p.lb(i))) {
      normals.push_back(VectorXd::Unit(n, i));
      rhs.push_back(p.lb(i));
    }
    if (std::isfinite(p.ub(i))) {
      normals.push_back(-VectorXd::Unit(n, i));
      rhs.push_back(-p.ub(i));
    }
  }
  const int K = static_cast<int>(normals.size());
  BruteForce best;
  for (unsigned mask = 0; mask < (1u << K); ++mask) {
    std::vector<int> S;
    for (int k = 0; k < K; ++k)
      if (mask & (1u << k)) S.push_back(k);
    const int q = static_cast<int>(S.size());
    if (q > n) continue;
    MatrixXd K_(n + q, n + q);
    K_.setZero();
    VectorXd b(n + q);
    K_.topLeftCorner(n, n) = p.H;
    b.head(n) = p.g;
    for (int j = 0; j < q; ++j) {
      K_.block(0, n + j, n, 1) = -normals[S[j]];
      K_.block(n + j, 0, 1, n) = normals[S[j]].transpose();
      b(n + j) = rhs[S[j]];
    }
    Eigen::FullPivLU<MatrixXd> lu(K_);
    if (lu.rank() < n + q) continue;
    const VectorXd sol = lu.solve(b);
    const VectorXd x = sol.head(n);
    if ((sol.tail(q).array() < -1e-10).any()) continue;
    bool ok = true;
    for (int k = 0; k < K && ok; ++k) ok = normals[k].dot(x) - rhs[k] >= -1e-10;
    if (!ok) continue;
    const double f = 0.5 * x.dot(p.H * x) - p.g.dot(x);
    if (f < best.f) {
      best.feasible = true;
      best.f = f;
      best.x = x;
    }
  }
  return best;
}

TEST(QpBruteForce, TinyProblemsMatchEnumeration) {
  QpWorkspace ws(4, 6);
  int solved = 0, infeasible = 0;
  for (unsigned seed = 0; seed < 400; ++seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    std::normal_distribution<double> N(0.0, 1.0);
    const int n = 1 + seed % 4;
    const int m = (seed / 4) % 7;
    Qp p;
    p.H = random_spd(rng, n, 0.2);
    p.g = 2.0 * random_matrix(rng, n, 1);
    p.C = random_matrix(rng, m, n);
    p.c.resize(m);
    for (int i = 0; i < m; ++i) p.c(i) = 0.3 + N(rng);
    p.lb = VectorXd::Constant(n, -kInf);
    p.ub = VectorXd::Constant(n, kInf);
    int nb = 0;
    for (int i = 0; i < n && nb < 4; ++i) {
      if (U(rng) < 0.4) { p.lb(i) = -1.5 * U(rng); ++nb; }
      if (U(rng) < 0.4) { p.ub(i) = 1.5 * U(rng); ++nb; }
    }
    SCOPED_TRACE(testing::Message() << "seed=" << seed << " n=" << n << " m=" << m);
    const BruteForce bf = brute_force(p);
    const QpResult r = solve(ws, p);
    if (bf.feasible) {
      ++solved;
      ASSERT_EQ(r.status, QpStatus::Solved) << to_string(r.status);
      EXPECT_TRUE(r.kkt_ok);
      EXPECT_LE(inf_norm(ws.x() - bf.x), 1e-8 * (1.0 + inf_norm(bf.x)));
      EXPECT_NEAR(r.objective, bf.f, 1e-9 * (1.0 + std::abs(bf.f)));
      expect_kkt(ws, p, 1e-9);
    } else {
      ++infeasible;
      EXPECT_EQ(r.status, QpStatus::Infeasible) << to_string(r.status);
      EXPECT_FALSE(r.kkt_ok);
    }
  }
  EXPECT_GT(solved, 200);
  EXPECT_GT(infeasible, 10);  // the sample exercises both outcomes
}

// ---- infeasibility ---------------------------------------------------------------------------

TEST(QpInfeasible, OppositeHalfLines) {
  QpWorkspace ws(3, 2);
  Qp p;
  p.H = MatrixXd::Identity(1, 1);
  p.g = VectorXd::Zero(1);
  p.C = MatrixXd(2, 1);
  p.C << 1.0, -1.0;  // x ≥ 1 and −x ≥ 0
  p.c = Eigen::Vector2d(1.0, 0.0);
  p.lb = VectorXd::Constant(1, -kInf);
  p.ub = VectorXd::Constant(1, kInf);
  QpResult r = solve(ws, p);
  EXPECT_EQ(r.status, QpStatus::Infeasible);
  EXPECT_FALSE(r.kkt_ok);
  EXPECT_GT(r.primal_infeasibility, 0.0);  // residuals are reported for every answer

  // The same with a general row against a bound in 3-D: x_0 ≥ 1, x_0 ≤ 0.
  p.H = MatrixXd::Identity(3, 3);
  p.g = VectorXd::Zero(3);
  p.C = MatrixXd::Zero(1, 3);
  p.C(0, 0) = 1.0;
  p.c = VectorXd::Ones(1);
  p.lb = VectorXd::Constant(3, -kInf);
  p.ub = VectorXd::Constant(3, kInf);
  p.ub(0) = 0.0;
  EXPECT_EQ(solve(ws, p).status, QpStatus::Infeasible);

  // A zero row of C: 0 ≥ 1 is infeasible, 0 ≥ −1 always holds.
  p.ub(0) = kInf;
  p.C = MatrixXd::Zero(2, 3);
  p.C(1, 2) = 1.0;
  p.c = Eigen::Vector2d(1.0, 0.5);
  EXPECT_EQ(solve(ws, p).status, QpStatus::Infeasible);
  p.c(0) = -1.0;
  const QpResult ok = solve(ws, p);
  EXPECT_EQ(ok.status, QpStatus::Solved);
  EXPECT_TRUE(ok.kkt_ok);
  EXPECT_NEAR(ws.x()(2), 0.5, 1e-14);
  EXPECT_EQ(ws.lambda()(0), 0.0);

  // Crossed bounds.
  p.C = MatrixXd(0, 3);
  p.c = VectorXd(0);
  p.lb(2) = 1.0;
  p.ub(2) = 0.5;
  EXPECT_EQ(solve(ws, p).status, QpStatus::Infeasible);
}

TEST(QpInfeasible, RandomInfeasibleSystems) {
  // Rows 0..m-2 are random and feasible; the last row is −Σ y_i C_i with a right-hand side
  // that makes Σ y_i (C_i x − c_i) ≥ 0 impossible (Farkas certificate y > 0).
  QpWorkspace ws(30, 45);
  for (unsigned seed = 0; seed < 10; ++seed) {
    std::mt19937 rng(seed + 40);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    const int n = 10 + 2 * static_cast<int>(seed), m = n + 15;
    Qp p;
    p.H = random_spd(rng, n);
    p.g = random_matrix(rng, n, 1);
    p.C = random_matrix(rng, m, n);
    const VectorXd x0 = random_matrix(rng, n, 1);
    p.c = p.C * x0;
    for (int i = 0; i < m - 1; ++i) p.c(i) -= U(rng);
    VectorXd y(m - 1);
    for (int i = 0; i < m - 1; ++i) y(i) = 0.1 + U(rng);
    p.C.row(m - 1) = -(y.transpose() * p.C.topRows(m - 1));
    p.c(m - 1) = -y.dot(p.c.head(m - 1)) + 0.5;
    p.lb = VectorXd::Constant(n, -kInf);
    p.ub = VectorXd::Constant(n, kInf);
    const QpResult r = solve(ws, p);
    EXPECT_EQ(r.status, QpStatus::Infeasible) << "seed " << seed << ": " << to_string(r.status);
  }
}

// ---- warm start ------------------------------------------------------------------------------

TEST(QpWarmStart, SameAnswerFewerIterations) {
  for (unsigned seed = 0; seed < 6; ++seed) {
    SCOPED_TRACE(seed);
    const int n = 40, m = 80;
    Qp p = make_known(300 + seed, n, m, 0.15, 0.0);
    QpWorkspace warm(n, m), cold(n, m);
    const QpResult r0 = solve(warm, p);
    ASSERT_EQ(r0.status, QpStatus::Solved);
    ASSERT_GT(r0.active_count, 3);

    std::mt19937 rng(seed);
    std::normal_distribution<double> N(0.0, 1e-3);
    for (int i = 0; i < n; ++i) p.g(i) += N(rng);
    for (int i = 0; i < m; ++i) p.c(i) += N(rng);

    const QpResult rw = solve(warm, p, {}, true);
    const QpResult rc = solve(cold, p);
    ASSERT_EQ(rw.status, QpStatus::Solved);
    ASSERT_EQ(rc.status, QpStatus::Solved);
    EXPECT_TRUE(rw.kkt_ok);
    EXPECT_TRUE(rw.factorization_reused);
    EXPECT_GT(rw.warm_start_active, 0);
    EXPECT_LT(rw.iterations, rc.iterations);
    EXPECT_LE(inf_norm(warm.x() - cold.x()), 1e-9);
    EXPECT_LE(inf_norm(warm.lambda() - cold.lambda()), 1e-9);
    EXPECT_LE(inf_norm(warm.mu_lower() - cold.mu_lower()), 1e-9);
    EXPECT_LE(inf_norm(warm.mu_upper() - cold.mu_upper()), 1e-9);
  }
}

TEST(QpWarmStart, LargeChangeStillCorrect) {
  // A warm start from an unrelated active set (new g, c and H) must still be exact.
  QpWorkspace warm(30, 60), cold(30, 60);
  for (unsigned seed = 0; seed < 8; ++seed) {
    const Qp a = make_known(700 + seed, 30, 60, 0.3, 0.2);
    const Qp b = make_known(800 + seed, 30, 60, 0.3, 0.2);
    ASSERT_EQ(solve(warm, a).status, QpStatus::Solved);
    const QpResult rw = solve(warm, b, {}, true);
    const QpResult rc = solve(cold, b);
    SCOPED_TRACE(seed);
    expect_solved_like(warm, rw, b, 1e-8);
    ASSERT_EQ(rc.status, QpStatus::Solved);
    EXPECT_LE(inf_norm(warm.x() - cold.x()), 1e-9);
  }
}

TEST(QpWarmStart, DimensionChangeFallsBackToCold) {
  QpWorkspace ws(30, 60);
  ASSERT_EQ(solve(ws, make_known(1, 30, 60, 0.2, 0.0)).status, QpStatus::Solved);
  ASSERT_GT(ws.active_set().size(), 0);
  const Qp p = make_known(2, 20, 40, 0.2, 0.0);
  const QpResult r = solve(ws, p, {}, true);
  EXPECT_EQ(r.warm_start_active, 0);
  expect_solved_like(ws, r, p, 1e-8);
}

TEST(QpWarmStart, ActiveSetCodesDecode) {
  QpWorkspace ws(20, 30);
  const Qp p = make_known(5, 20, 30, 0.2, 0.0);
  ASSERT_EQ(solve(ws, p).status, QpStatus::Solved);
  for (int k = 0; k < ws.active_set().size(); ++k) {
    const auto id = ws.decode(ws.active_set()(k));
    switch (id.kind) {
      case biped::control::QpConstraintKind::General: EXPECT_GT(p.lam(id.index), 0.0); break;
      case biped::control::QpConstraintKind::LowerBound: EXPECT_GT(p.mul(id.index), 0.0); break;
      case biped::control::QpConstraintKind::UpperBound: EXPECT_GT(p.muu(id.index), 0.0); break;
    }
  }
}

// ---- statuses --------------------------------------------------------------------------------

TEST(QpStatusTest, IterationCapRespected) {
  const Qp p = make_known(11, 20, 40, 0.2, 0.0);
  QpWorkspace ws(20, 40);
  QpSettings s;
  s.max_iterations = 1;
  const QpResult r = solve(ws, p, s);
  EXPECT_EQ(r.status, QpStatus::IterationLimit);
  EXPECT_EQ(r.iterations, 1);
  EXPECT_FALSE(r.kkt_ok);
  EXPECT_LE(r.stationarity, 1e-12);  // the iterate is dual feasible: stationarity holds
  s.max_iterations = 1000;
  const QpResult r2 = solve(ws, p, s);
  EXPECT_EQ(r2.status, QpStatus::Solved);
  EXPECT_GT(r2.iterations, 1);
  s.max_iterations = r2.iterations;
  EXPECT_EQ(solve(ws, p, s).status, QpStatus::Solved);
  s.max_iterations = r2.iterations - 1;
  EXPECT_EQ(solve(ws, p, s).status, QpStatus::IterationLimit);
}

TEST(QpStatusTest, NonPositiveDefiniteIsNumericalFailure) {
  QpWorkspace ws(2, 1);
  Qp p;
  p.g = VectorXd::Ones(2);
  p.C = MatrixXd(0, 2);
  p.c = VectorXd(0);
  p.lb = VectorXd::Constant(2, -1.0);
  p.ub = VectorXd::Constant(2, 1.0);
  p.H = Eigen::Vector2d(1.0, -1.0).asDiagonal();  // indefinite
  QpResult f = solve(ws, p);
  EXPECT_EQ(f.status, QpStatus::NumericalFailure);
  EXPECT_EQ(f.condition_estimate, std::numeric_limits<double>::infinity());  // numerically singular
  p.H = MatrixXd::Ones(2, 2);  // singular PSD
  f = solve(ws, p);
  EXPECT_EQ(f.status, QpStatus::NumericalFailure);
  EXPECT_EQ(f.condition_estimate, std::numeric_limits<double>::infinity());
  p.H = MatrixXd::Zero(2, 2);
  f = solve(ws, p);
  EXPECT_EQ(f.status, QpStatus::NumericalFailure);
  EXPECT_TRUE(std::isnan(f.condition_estimate));  // no positive diagonal: not factorized
  p.H = MatrixXd::Identity(2, 2);
  f = solve(ws, p);
  EXPECT_EQ(f.status, QpStatus::Solved);
  EXPECT_DOUBLE_EQ(f.condition_estimate, 4.0);  // (‖I‖_F ‖I⁻¹‖_F)² = n² for cond₂ = 1
  p.g(0) = std::numeric_limits<double>::quiet_NaN();
  const QpResult r = solve(ws, p);
  EXPECT_EQ(r.status, QpStatus::NumericalFailure);
  EXPECT_FALSE(r.kkt_ok);
}

TEST(QpStatusTest, InvalidInput) {
  QpWorkspace ws(3, 2);
  const Qp p = make_known(1, 3, 2, 0.5, 0.0);
  Qp big = make_known(1, 4, 2, 0.5, 0.0);
  EXPECT_EQ(solve(ws, big).status, QpStatus::InvalidInput);  // n > n_max
  Qp bad = p;
  bad.g = VectorXd::Zero(2);
  EXPECT_EQ(solve(ws, bad).status, QpStatus::InvalidInput);
  bad = p;
  bad.c = VectorXd::Zero(3);
  EXPECT_EQ(solve(ws, bad).status, QpStatus::InvalidInput);
  EXPECT_STREQ(to_string(QpStatus::InvalidInput), "invalid_input");
  EXPECT_STREQ(to_string(QpStatus::Solved), "solved");
  EXPECT_EQ(solve(ws, p).status, QpStatus::Solved);  // the workspace is still usable
}

TEST(QpStatusTest, FactorizationReuse) {
  QpWorkspace ws(25, 50), fresh(25, 50);
  Qp p = make_known(21, 25, 50, 0.2, 0.0);
  EXPECT_FALSE(solve(ws, p).factorization_reused);
  p.g *= 1.5;
  const QpResult r = solve(ws, p);
  EXPECT_TRUE(r.factorization_reused);
  ASSERT_EQ(r.status, QpStatus::Solved);
  ASSERT_EQ(solve(fresh, p).status, QpStatus::Solved);
  EXPECT_LE(inf_norm(ws.x() - fresh.x()), 1e-12);
  QpSettings s;
  s.reuse_factorization = false;
  EXPECT_FALSE(solve(ws, p, s).factorization_reused);
  p.H(3, 3) += 1e-3;
  EXPECT_FALSE(solve(ws, p).factorization_reused);
}

// The condition estimate (‖U‖_F ‖U⁻¹‖_F)² lies between cond₂(H) and n² cond₂(H), from a
// well-conditioned H to one at 1e14 (the QDMC Hessians right after a heel contact), and a
// reused factorization reports its H's figure again.
TEST(QpStatusTest, ConditionEstimateBracketsTheConditionNumber) {
  std::mt19937 rng(7);
  const int n = 30;
  QpWorkspace ws(n, 0);
  for (double target : {1.0, 1e3, 1e8, 1e14}) {
    // H = Q diag(λ) Qᵀ with eigenvalues log-spaced from 1 to target
    const MatrixXd Q = Eigen::HouseholderQR<MatrixXd>(random_matrix(rng, n, n)).householderQ();
    VectorXd lam(n);
    for (int i = 0; i < n; ++i) lam(i) = std::pow(target, static_cast<double>(i) / (n - 1));
    MatrixXd H = Q * lam.asDiagonal() * Q.transpose();
    H = 0.5 * (H + H.transpose());
    const Eigen::SelfAdjointEigenSolver<MatrixXd> es(H);
    const double cond = es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
    const VectorXd g = VectorXd::Ones(n);
    const MatrixXd C(0, n);
    const VectorXd c(0), lb = VectorXd::Constant(n, -kInf), ub = VectorXd::Constant(n, kInf);
    const QpResult r = ws.solve(H, g, C, c, lb, ub);
    ASSERT_EQ(r.status, QpStatus::Solved) << target;
    EXPECT_FALSE(r.factorization_reused);
    EXPECT_GE(r.condition_estimate, cond * (1 - 1e-6)) << target;
    EXPECT_LE(r.condition_estimate, n * n * cond * (1 + 1e-6)) << target;
    const QpResult again = ws.solve(H, 2.0 * g, C, c, lb, ub);
    EXPECT_TRUE(again.factorization_reused);
    EXPECT_EQ(again.condition_estimate, r.condition_estimate);
  }
}

// solve_with_factor: the factor R of a QR of M (H = MᵀM) gives the same answer as the
// Cholesky of H on a well-conditioned problem with constraints; on a least-squares problem with
// cond₂(M) = 1e7 (cond₂(H) = 1e14) it stays accurate where the Cholesky of the formed H does not.
TEST(QpKnownSolution, GivenFactorMatchesAndStaysAccurateWhenIllConditioned) {
  {
    Qp p = make_known(31, 20, 30, 0.3, 0.0);
    std::mt19937 rng(5);
    const MatrixXd M = random_matrix(rng, 26, 20);
    const MatrixXd H = M.transpose() * M;  // a different H, the same constraints
    const MatrixXd R = Eigen::HouseholderQR<MatrixXd>(M).matrixQR().topRows(20).triangularView<Eigen::Upper>();
    QpWorkspace a(20, 30), b(20, 30);
    const QpResult ra = a.solve(H, p.g, p.C, p.c, p.lb, p.ub);
    const VectorXd x0 = R.triangularView<Eigen::Upper>().solve(R.transpose().triangularView<Eigen::Lower>().solve(p.g));
    const QpResult rb = b.solve_with_factor(R, x0, H, p.g, p.C, p.c, p.lb, p.ub);
    ASSERT_EQ(ra.status, QpStatus::Solved);
    ASSERT_EQ(rb.status, QpStatus::Solved);
    EXPECT_TRUE(rb.kkt_ok);
    EXPECT_LE(inf_norm(a.x() - b.x()), 1e-9 * (1.0 + inf_norm(a.x())));
    EXPECT_NEAR(rb.condition_estimate, ra.condition_estimate, 1e-6 * ra.condition_estimate);
  }
  {
    const int n = 30, rows = 40;
    std::mt19937 rng(11);
    const MatrixXd Q1 = Eigen::HouseholderQR<MatrixXd>(random_matrix(rng, rows, rows)).householderQ();
    const MatrixXd Q2 = Eigen::HouseholderQR<MatrixXd>(random_matrix(rng, n, n)).householderQ();
    VectorXd sigma(n);
    for (int i = 0; i < n; ++i) sigma(i) = std::pow(1e7, -static_cast<double>(i) / (n - 1));
    const MatrixXd U1 = Q1.leftCols(n);
    const MatrixXd M = U1 * sigma.asDiagonal() * Q2.transpose();
    const VectorXd E = random_matrix(rng, rows, 1).col(0);
    const VectorXd x_ref = Q2 * (U1.transpose() * E).cwiseQuotient(sigma);  // argmin ‖Mx − E‖, to ~ε·1e7
    const MatrixXd H = M.transpose() * M;
    const VectorXd g = M.transpose() * E;
    const Eigen::HouseholderQR<MatrixXd> qrM(M);
    const MatrixXd R = qrM.matrixQR().topRows(n).triangularView<Eigen::Upper>();
    const VectorXd z = (qrM.householderQ().transpose() * E).head(n);
    const VectorXd x0 = R.triangularView<Eigen::Upper>().solve(z);  // R⁻¹Qᵀe, neither H nor g formed
    const MatrixXd C(0, n);
    const VectorXd c(0), lb = VectorXd::Constant(n, -kInf), ub = VectorXd::Constant(n, kInf);
    QpWorkspace chol(n, 0), qr(n, 0);
    const QpResult rc = chol.solve(H, g, C, c, lb, ub);
    const QpResult rq = qr.solve_with_factor(R, x0, H, g, C, c, lb, ub);
    ASSERT_EQ(rq.status, QpStatus::Solved);
    const double err_qr = inf_norm(qr.x() - x_ref) / inf_norm(x_ref);
    EXPECT_LT(err_qr, 1e-6);
    EXPECT_GT(rq.condition_estimate, 1e13);
    if (rc.status == QpStatus::Solved) EXPECT_GT(inf_norm(chol.x() - x_ref) / inf_norm(x_ref), 100.0 * err_qr);
  }
}

TEST(QpKkt, ResidualsReportedAndSmall) {
  QpWorkspace ws(50, 100);
  for (unsigned seed = 0; seed < 10; ++seed) {
    const Qp p = make_known(4000 + seed, 50, 100, 0.15, 0.2);
    const QpResult r = solve(ws, p);
    ASSERT_EQ(r.status, QpStatus::Solved);
    EXPECT_TRUE(r.kkt_ok);
    EXPECT_LE(r.stationarity, 1e-10);
    EXPECT_LE(r.primal_infeasibility, 1e-10);
    EXPECT_EQ(r.dual_infeasibility, 0.0);
    EXPECT_LE(r.complementarity, 1e-10);
    expect_kkt(ws, p, 1e-9);
  }
  QpSettings s;
  s.check_kkt = false;
  const QpResult r = solve(ws, make_known(1, 50, 100, 0.15, 0.2), s);
  EXPECT_EQ(r.status, QpStatus::Solved);
  EXPECT_TRUE(std::isnan(r.stationarity));
  EXPECT_FALSE(r.kkt_ok);
}

// ---- allocation ------------------------------------------------------------------------------

TEST(QpAllocation, CounterDetectsAllocations) {
  AllocationCounter counter;
  int* p = new int(3);
  g_sink = p;
  delete p;
  Eigen::VectorXd v(1000);
  v.setZero();
  g_sink = v.data();
  EXPECT_GE(counter.new_calls(), 1);
#if BIPED_QP_COUNT_MALLOC
  EXPECT_GE(counter.malloc_calls(), 2);
#endif
}

TEST(QpAllocation, SolveNeverAllocates) {
  const Qp a = make_known(61, 50, 100, 0.15, 0.2);
  Qp a2 = a;
  a2.g.array() += 1e-3;
  const Qp b = make_known(62, 60, 120, 0.2, 0.0);  // at the workspace's maximum
  Qp b_inf = b;
  b_inf.lb(0) = 1.0;
  b_inf.ub(0) = 0.0;
  Qp b_nan = b;
  b_nan.H(1, 1) = -1.0;
  Qp b_newH = b;  // same dimensions, different H: warm start with refactorization
  b_newH.H.diagonal().array() += 0.25;
  const Qp other = make_known(63, 60, 120, 0.3, 0.2);  // unrelated: the warm start drops
  QpSettings capped;
  capped.max_iterations = 2;
  QpWorkspace ws(60, 120);
  std::vector<QpStatus> statuses;
  statuses.reserve(16);
  long new_calls = -1, malloc_calls = -1;
  {
    AllocationCounter counter;
    statuses.push_back(solve(ws, a).status);            // cold, right after construction
    statuses.push_back(solve(ws, a2, {}, true).status);  // warm, factorization reused
    statuses.push_back(solve(ws, b, {}, true).status);   // new H, new dimensions
    statuses.push_back(solve(ws, b, capped).status);
    statuses.push_back(solve(ws, b_inf).status);
    statuses.push_back(solve(ws, b_nan).status);
    statuses.push_back(solve(ws, b, {}, true).status);
    statuses.push_back(solve(ws, b_newH, {}, true).status);
    statuses.push_back(solve(ws, other, {}, true).status);
    new_calls = counter.new_calls();
    malloc_calls = counter.malloc_calls();
  }
  EXPECT_EQ(new_calls, 0);
  EXPECT_EQ(malloc_calls, 0);
  ASSERT_EQ(statuses.size(), 9u);
  EXPECT_EQ(statuses[0], QpStatus::Solved);
  EXPECT_EQ(statuses[1], QpStatus::Solved);
  EXPECT_EQ(statuses[2], QpStatus::Solved);
  EXPECT_EQ(statuses[3], QpStatus::IterationLimit);
  EXPECT_EQ(statuses[4], QpStatus::Infeasible);
  EXPECT_EQ(statuses[5], QpStatus::NumericalFailure);
  for (int k = 6; k < 9; ++k) EXPECT_EQ(statuses[k], QpStatus::Solved) << k;
  expect_solved_like(ws, solve(ws, other), other, 1e-8);
}

}  // namespace
