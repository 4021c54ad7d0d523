// Zero-order-hold discretization and step responses; see discretize.hpp for the equations.
#include "control/discretize.hpp"

#include <cmath>

namespace biped::control {

namespace {

// Padé coefficients b_0..b_m of r_m (Higham 2005, Sect. 2; the same as Eigen's).
constexpr double kB3[] = {120.0, 60.0, 12.0, 1.0};
constexpr double kB5[] = {30240.0, 15120.0, 3360.0, 420.0, 30.0, 1.0};
constexpr double kB7[] = {17297280.0, 8648640.0, 1995840.0, 277200.0, 25200.0, 1512.0, 56.0, 1.0};
constexpr double kB9[] = {17643225600.0, 8821612800.0, 2075673600.0, 302702400.0, 30270240.0,
                          2162160.0, 110880.0, 3960.0, 90.0, 1.0};
constexpr double kB13[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                           1187353796428800.0,  129060195264000.0,   10559470521600.0,
                           670442572800.0,      33522128640.0,       1323241920.0,
                           40840800.0,          960960.0,            16380.0,
                           182.0,               1.0};
// θ_m: the largest ‖A‖₁ for which degree m has backward error ≤ 2^{−53} (Higham's Table 2.3).
constexpr double kTheta3 = 1.495585217958292e-2;
constexpr double kTheta5 = 2.539398330063230e-1;
constexpr double kTheta7 = 9.504178996162932e-1;
constexpr double kTheta9 = 2.097847961257068e0;
constexpr double kTheta13 = 5.371920351148152e0;

}  // namespace

MatrixExponential::MatrixExponential(int n_max)
    : n_max_(n_max < 1 ? 1 : n_max),
      A_(n_max_, n_max_), A2_(n_max_, n_max_), A4_(n_max_, n_max_), A6_(n_max_, n_max_),
      U_(n_max_, n_max_), V_(n_max_, n_max_), T_(n_max_, n_max_), X_(n_max_, n_max_),
      piv_(n_max_) {}

void MatrixExponential::pade(int m, int n) {
  auto A = A_.topLeftCorner(n, n);
  auto A2 = A2_.topLeftCorner(n, n);
  auto A4 = A4_.topLeftCorner(n, n);
  auto A6 = A6_.topLeftCorner(n, n);
  auto U = U_.topLeftCorner(n, n);
  auto V = V_.topLeftCorner(n, n);
  auto T = T_.topLeftCorner(n, n);
  auto X = X_.topLeftCorner(n, n);
  const auto I = Eigen::MatrixXd::Identity(n, n);

  // even powers of A
  A2.noalias() = A * A;
  if (m >= 5) A4.noalias() = A2 * A2;
  if (m >= 7) A6.noalias() = A4 * A2;

  // U = A · (odd part), V = even part
  switch (m) {
    case 3:
      T = kB3[3] * A2 + kB3[1] * I;
      U.noalias() = A * T;
      V = kB3[2] * A2 + kB3[0] * I;
      break;
    case 5:
      T = kB5[5] * A4 + kB5[3] * A2 + kB5[1] * I;
      U.noalias() = A * T;
      V = kB5[4] * A4 + kB5[2] * A2 + kB5[0] * I;
      break;
    case 7:
      T = kB7[7] * A6 + kB7[5] * A4 + kB7[3] * A2 + kB7[1] * I;
      U.noalias() = A * T;
      V = kB7[6] * A6 + kB7[4] * A4 + kB7[2] * A2 + kB7[0] * I;
      break;
    case 9:
      X.noalias() = A6 * A2;  // A⁸
      T = kB9[9] * X + kB9[7] * A6 + kB9[5] * A4 + kB9[3] * A2 + kB9[1] * I;
      U.noalias() = A * T;
      V = kB9[8] * X + kB9[6] * A6 + kB9[4] * A4 + kB9[2] * A2 + kB9[0] * I;
      break;
    default:  // 13
      T = kB13[13] * A6 + kB13[11] * A4 + kB13[9] * A2;
      X.noalias() = A6 * T;
      X += kB13[7] * A6 + kB13[5] * A4 + kB13[3] * A2 + kB13[1] * I;
      U.noalias() = A * X;
      T = kB13[12] * A6 + kB13[10] * A4 + kB13[8] * A2;
      V.noalias() = A6 * T;
      V += kB13[6] * A6 + kB13[4] * A4 + kB13[2] * A2 + kB13[0] * I;
      break;
  }
}

bool MatrixExponential::solve_pade(int n) {
  // X = (V − U)⁻¹ (V + U): in-place right-looking LU with partial pivoting of T = V − U
  // (column-oriented rank-1 updates), the row swaps applied to X as they happen, then the
  // two triangular solves in place.
  auto U = U_.topLeftCorner(n, n);
  auto V = V_.topLeftCorner(n, n);
  auto T = T_.topLeftCorner(n, n);
  auto X = X_.topLeftCorner(n, n);
  T = V - U;
  X = V + U;
  for (int k = 0; k < n; ++k) {
    Eigen::Index p = 0;
    const double best = T.col(k).tail(n - k).cwiseAbs().maxCoeff(&p);
    if (!(best > 0.0)) return false;  // q_m(A) singular: cannot happen for ‖A‖₁ ≤ θ_m
    p += k;
    piv_(k) = static_cast<int>(p);
    if (p != k) {
      T.row(k).swap(T.row(p));
      X.row(k).swap(X.row(p));
    }
    const int r = n - k - 1;
    if (r == 0) break;
    T.col(k).tail(r) /= T(k, k);
    T.bottomRightCorner(r, r).noalias() -= T.col(k).tail(r) * T.row(k).tail(r);
  }
  T.triangularView<Eigen::UnitLower>().solveInPlace(X);
  T.triangularView<Eigen::Upper>().solveInPlace(X);
  return true;
}

bool MatrixExponential::compute(const Eigen::Ref<const Eigen::MatrixXd>& A_in,
                                Eigen::Ref<Eigen::MatrixXd> out) {
  const int n = static_cast<int>(A_in.rows());
  if (n != A_in.cols() || n > n_max_ || out.rows() != n || out.cols() != n) return false;
  if (n == 0) return true;
  if (!A_in.allFinite()) return false;
  auto A = A_.topLeftCorner(n, n);
  A = A_in;  // copy first: out may alias A_in

  // degree and scaling from ‖A‖₁ (Higham 2005, Algorithm 2.3; frexp as in Eigen)
  const double norm1 = A.cwiseAbs().colwise().sum().maxCoeff();
  int m = 13, s = 0;
  if (norm1 < kTheta3) m = 3;
  else if (norm1 < kTheta5) m = 5;
  else if (norm1 < kTheta7) m = 7;
  else if (norm1 < kTheta9) m = 9;
  else {
    std::frexp(norm1 / kTheta13, &s);
    if (s < 0) s = 0;
    A *= std::ldexp(1.0, -s);
  }
  last_degree_ = m;
  last_squarings_ = s;

  pade(m, n);
  if (!solve_pade(n)) return false;

  // undo the scaling: X ← X² s times (ping-pong between X_ and A2_)
  Eigen::MatrixXd* cur = &X_;
  Eigen::MatrixXd* nxt = &A2_;
  for (int i = 0; i < s; ++i) {
    nxt->topLeftCorner(n, n).noalias() = cur->topLeftCorner(n, n) * cur->topLeftCorner(n, n);
    std::swap(cur, nxt);
  }
  out = cur->topLeftCorner(n, n);
  return true;
}

ZohDiscretizer::ZohDiscretizer(int nx_max, int nu_max)
    : nx_max_(nx_max), nu_max_(nu_max), expm_(nx_max + nu_max),
      M_(nx_max + nu_max, nx_max + nu_max) {}

bool ZohDiscretizer::discretize(const Eigen::Ref<const Eigen::MatrixXd>& A_c,
                                const Eigen::Ref<const Eigen::MatrixXd>& B_c, double dt_s,
                                Eigen::Ref<Eigen::MatrixXd> Phi,
                                Eigen::Ref<Eigen::MatrixXd> Gamma) {
  const int nx = static_cast<int>(A_c.rows());
  const int nu = static_cast<int>(B_c.cols());
  if (A_c.cols() != nx || B_c.rows() != nx || nx > nx_max_ || nu > nu_max_) return false;
  if (Phi.rows() != nx || Phi.cols() != nx || Gamma.rows() != nx || Gamma.cols() != nu)
    return false;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return false;
  const int n = nx + nu;
  // augmented matrix [A_c B_c; 0 0]·Δt, then its exponential in place
  auto M = M_.topLeftCorner(n, n);
  M.setZero();
  M.topLeftCorner(nx, nx) = A_c * dt_s;
  M.topRightCorner(nx, nu) = B_c * dt_s;
  if (!expm_.compute(M, M)) return false;
  Phi = M.topLeftCorner(nx, nx);
  Gamma = M.topRightCorner(nx, nu);
  return true;
}

namespace {
// S_i = C_of(i) W_i, i = 1..P, W₁ = Γ, W_{i+1} = Φ W_i + Γ
template <class COf>
void step_response_recursion(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                             const Eigen::Ref<const Eigen::MatrixXd>& Gamma, int P,
                             Eigen::Ref<Eigen::MatrixXd> S, Eigen::Ref<Eigen::MatrixXd> W,
                             Eigen::Ref<Eigen::MatrixXd> W_next, COf&& C_of) {
  const int nu = static_cast<int>(Gamma.cols());
  W = Gamma;  // W₁
  for (int i = 1; i <= P; ++i) {
    S.middleCols((i - 1) * nu, nu).noalias() = C_of(i) * W;  // S_i = C_i W_i
    if (i == P) break;
    W_next.noalias() = Phi * W;  // W_{i+1} = Φ W_i + Γ
    W_next += Gamma;
    W = W_next;
  }
}
}  // namespace

void step_responses(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                    const Eigen::Ref<const Eigen::MatrixXd>& Gamma,
                    const Eigen::Ref<const Eigen::MatrixXd>& C, int P,
                    Eigen::Ref<Eigen::MatrixXd> S, Eigen::Ref<Eigen::MatrixXd> W,
                    Eigen::Ref<Eigen::MatrixXd> W_next) {
  step_response_recursion(Phi, Gamma, P, S, W, W_next, [&](int) -> const Eigen::Ref<const Eigen::MatrixXd>& { return C; });
}

void step_responses_varying_c(const Eigen::Ref<const Eigen::MatrixXd>& Phi,
                              const Eigen::Ref<const Eigen::MatrixXd>& Gamma,
                              const Eigen::Ref<const Eigen::MatrixXd>& C_all, int P,
                              Eigen::Ref<Eigen::MatrixXd> S, Eigen::Ref<Eigen::MatrixXd> W,
                              Eigen::Ref<Eigen::MatrixXd> W_next) {
  const int nx = static_cast<int>(Phi.rows());
  step_response_recursion(Phi, Gamma, P, S, W, W_next, [&](int i) { return C_all.middleCols((i - 1) * nx, nx); });
}

}  // namespace biped::control
