// QDMC: matrices, QP assembly and solve for one sample; see qdmc.hpp for the equations and
// the formulation choices.
#include "control/qdmc.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace biped::control {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

std::vector<int> doubling_blocks(int count) {
  std::vector<int> lengths;
  lengths.reserve(count > 0 ? count : 0);
  for (int i = 0; i < count; ++i) lengths.push_back(1 << (i / 2));
  return lengths;
}

// ---- objectives ----------------------------------------------------------------------------

QdmcObjectives::QdmcObjectives(int nu, int ny, int P_max)
    : outputs(ny > 0 ? ny : 0),
      y_ref(Eigen::MatrixXd::Zero(ny, P_max)),
      y_min(Eigen::MatrixXd::Constant(ny, P_max, -kInf)),
      y_max(Eigen::MatrixXd::Constant(ny, P_max, kInf)),
      move_suppression(Eigen::VectorXd::Ones(nu)),
      input_weight(Eigen::VectorXd::Zero(nu)),
      u_min(Eigen::VectorXd::Constant(nu, -kInf)),
      u_max(Eigen::VectorXd::Constant(nu, kInf)),
      du_min(Eigen::VectorXd::Constant(nu, -kInf)),
      du_max(Eigen::VectorXd::Constant(nu, kInf)) {}

void QdmcObjectives::set_reference(int r, double value) { y_ref.row(r).setConstant(value); }

void QdmcObjectives::set_output_limits(int r, double lo, double hi) {
  y_min.row(r).setConstant(lo);
  y_max.row(r).setConstant(hi);
}

// ---- solver: construction and layout --------------------------------------------------------

QdmcSolver::QdmcSolver(int nu, int ny, int P_max, QdmcSettings settings)
    : nu_(nu), ny_(ny), P_max_(P_max), settings_(std::move(settings)),
      nb_max_(0), n_max_(0), m_max_(0), qp_(1, 0) {
  if (nu < 1 || ny < 1)
    throw std::invalid_argument("QdmcSolver: nu = " + std::to_string(nu) + ", ny = " +
                                std::to_string(ny) + "; both must be ≥ 1");
  if (settings_.min_horizon < 1)
    throw std::invalid_argument("QdmcSolver: min_horizon = " +
                                std::to_string(settings_.min_horizon) + "; must be ≥ 1");
  if (P_max < settings_.min_horizon)
    throw std::invalid_argument("QdmcSolver: P_max = " + std::to_string(P_max) +
                                "; must be ≥ min_horizon = " +
                                std::to_string(settings_.min_horizon));
  for (int len : settings_.block_lengths)
    if (len < 1)
      throw std::invalid_argument("QdmcSolver: block length " + std::to_string(len) +
                                  "; every block must be ≥ 1 sample");
  block_start_.resize(P_max + 1);
  nb_max_ = layout_blocks(P_max, block_start_.data());
  n_max_ = nu * nb_max_;
  // output-limit rows (2 per output and sample) + input-limit rows (Moves, 2 per input and
  // block) or move-limit rows (AbsoluteInputs, fewer)
  m_max_ = 2 * ny * P_max + 2 * nu * nb_max_;
  qp_ = QpWorkspace(n_max_, m_max_);
  H_.setZero(n_max_, n_max_);
  g_.setZero(n_max_);
  C_.setZero(m_max_, n_max_);
  c_.setZero(m_max_);
  lb_.setZero(n_max_);
  ub_.setZero(n_max_);
  moves_.setZero(n_max_);
  u_next_.setZero(nu);
  y_pred_.setZero(ny, P_max);
  Gc_.setZero(ny, nu * P_max);
  eps_.setZero(ny, P_max);
  cont_rows_.setZero(ny);
  w_.setZero(n_max_);
  h0_.setZero(n_max_);
  Q_.setZero(nu, nu);
  if (!settings_.structured_hessian) {
    A_dense_.setZero(ny * P_max, n_max_);
    e_dense_.setZero(ny * P_max);
  }
  pairs_.resize(static_cast<std::size_t>(nb_max_) * (nb_max_ + 1) / 2);
}

int QdmcSolver::layout_blocks(int P_eff, int* starts) const {
  int nb = 0;
  if (settings_.block_lengths.empty()) {
    for (int j = 0; j < P_eff; ++j) starts[nb++] = j;
  } else {
    int j = 0;
    for (int len : settings_.block_lengths) {
      if (j >= P_eff) break;
      starts[nb++] = j;
      j += len;
    }
  }
  starts[nb] = P_eff;  // sentinel
  return nb;
}

int QdmcSolver::num_blocks(int P_eff) const {
  if (settings_.block_lengths.empty()) return P_eff;
  int nb = 0, j = 0;
  for (int len : settings_.block_lengths) {
    if (j >= P_eff) break;
    ++nb;
    j += len;
  }
  return nb;
}

int QdmcSolver::end_sample(const OutputObjective& o, int P) const {
  const int k = o.end_sample > 0 ? o.end_sample : P;
  return k > settings_.min_horizon ? k : settings_.min_horizon;
}

// ---- validation ------------------------------------------------------------------------------

bool QdmcSolver::validate(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                          const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                          const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P,
                          QdmcResult& res) {
  char* msg = res.message;
  const std::size_t len = sizeof(res.message);
  const int Pe = effective_horizon(P);
  if (Pe > P_max_) {
    std::snprintf(msg, len, "QdmcSolver::solve: effective horizon %d (P = %d) exceeds P_max = %d",
                  Pe, P, P_max_);
    return false;
  }
  if (o.num_inputs() != nu_ || o.num_outputs() != ny_ || o.max_horizon() < Pe ||
      o.move_suppression.size() != nu_ || o.input_weight.size() != nu_ || o.u_max.size() != nu_ ||
      o.du_min.size() != nu_ || o.du_max.size() != nu_ || o.y_min.rows() != ny_ || o.y_max.rows() != ny_ ||
      o.y_min.cols() < Pe || o.y_max.cols() < Pe || o.y_ref.rows() != ny_) {
    std::snprintf(msg, len,
                  "QdmcSolver::solve: objectives sized nu = %d, ny = %d, P_max = %d; required "
                  "nu = %d, ny = %d, P_max ≥ %d",
                  o.num_inputs(), o.num_outputs(), o.max_horizon(), nu_, ny_, Pe);
    return false;
  }
  if (S.rows() != ny_ || S.cols() < nu_ * Pe || y_free.rows() != ny_ || y_free.cols() < Pe ||
      u_prev.size() != nu_) {
    std::snprintf(msg, len,
                  "QdmcSolver::solve: S is %dx%d, y_free %dx%d, u_prev %d; required %dx(≥%d), "
                  "%dx(≥%d), %d",
                  static_cast<int>(S.rows()), static_cast<int>(S.cols()),
                  static_cast<int>(y_free.rows()), static_cast<int>(y_free.cols()),
                  static_cast<int>(u_prev.size()), ny_, nu_ * Pe, ny_, Pe, nu_);
    return false;
  }
  if (!S.leftCols(nu_ * Pe).allFinite() || !y_free.leftCols(Pe).allFinite() ||
      !u_prev.allFinite()) {
    std::snprintf(msg, len, "QdmcSolver::solve: NaN or Inf in the step responses, the free "
                            "response or u(k-1)");
    return false;
  }
  for (int s = 0; s < nu_; ++s) {
    const double l = o.move_suppression(s);
    if (!(l >= 0.0) || !std::isfinite(l)) {
      std::snprintf(msg, len, "QdmcSolver::solve: move_suppression[%d] = %g; must be finite, ≥ 0",
                    s, l);
      return false;
    }
    const double rho = o.input_weight(s);
    if (!(rho >= 0.0) || !std::isfinite(rho)) {
      std::snprintf(msg, len, "QdmcSolver::solve: input_weight[%d] = %g; must be finite, ≥ 0", s, rho);
      return false;
    }
    if (std::isnan(o.u_min(s)) || std::isnan(o.u_max(s)) || std::isnan(o.du_min(s)) ||
        std::isnan(o.du_max(s))) {
      std::snprintf(msg, len, "QdmcSolver::solve: NaN in the limits of input %d", s);
      return false;
    }
  }
  for (int r = 0; r < ny_; ++r) {
    const OutputObjective& out = o.outputs[r];
    if (!(out.weight >= 0.0) || !std::isfinite(out.weight)) {
      std::snprintf(msg, len, "QdmcSolver::solve: output %d weight = %g; must be finite, ≥ 0", r,
                    out.weight);
      return false;
    }
    if (out.kind == OutputKind::EndPoint && (out.end_sample < 0 || out.end_sample > Pe)) {
      std::snprintf(msg, len,
                    "QdmcSolver::solve: output %d end_sample = %d; must be in 0..%d (0 = horizon "
                    "end)",
                    r, out.end_sample, Pe);
      return false;
    }
    if (out.weight > 0.0) {
      const bool ok = out.kind == OutputKind::Continuous
                          ? o.y_ref.row(r).head(Pe).allFinite()
                          : std::isfinite(o.y_ref(r, end_sample(out, P) - 1));
      if (!ok) {
        std::snprintf(msg, len, "QdmcSolver::solve: output %d has a non-finite reference", r);
        return false;
      }
    }
    if (o.y_min.row(r).head(Pe).hasNaN() || o.y_max.row(r).head(Pe).hasNaN()) {
      std::snprintf(msg, len, "QdmcSolver::solve: NaN in the limits of output %d", r);
      return false;
    }
  }
  return true;
}

// ---- objective: structured H and g ---------------------------------------------------------

void QdmcSolver::build_objective_structured(const QdmcObjectives& o,
                                            const Eigen::Ref<const Eigen::MatrixXd>& S,
                                            const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                                            int P) {
  const int nu = nu_, nb = nb_, n = n_, Pe = P_eff_;
  const int* j = block_start_.data();
  auto H = H_.topLeftCorner(n, n);
  g_.head(n).setZero();

  // continuous outputs: G_i = Γ_c S_i and ε(m) = Γ_c e(m), in the first nc rows
  int nc = 0;
  for (int r = 0; r < ny_; ++r)
    if (o.outputs[r].kind == OutputKind::Continuous && o.outputs[r].weight > 0.0)
      cont_rows_(nc++) = r;
  if (nc == 0) H.setZero();  // otherwise the block pairs below write every entry
  if (nc > 0) {
    for (int c = 0; c < nc; ++c) {
      const int r = cont_rows_(c);
      const double gam = o.outputs[r].weight;
      for (int k = 0; k < nu * Pe; ++k) Gc_(c, k) = gam * S(r, k);
      for (int m = 0; m < Pe; ++m) eps_(c, m) = gam * (o.y_ref(r, m) - y_free(r, m));
    }
    // H(j_b, j_b2) = Q_d(L) = Σ_{i=1}^{L} G_{i+d}ᵀ G_i, d = j_b2 − j_b, L = Pe − j_b2 (b ≤ b2):
    // one running prefix sum per block diagonal d, read off at the L's the block starts need.
    int np = 0;
    for (int b2 = 0; b2 < nb; ++b2)
      for (int b = 0; b <= b2; ++b) pairs_[np++] = Pair{j[b2] - j[b], Pe - j[b2], b, b2};
    std::sort(pairs_.begin(), pairs_.begin() + np, [](const Pair& a, const Pair& b) {
      return a.d != b.d ? a.d < b.d : a.L < b.L;
    });
    const int ld = static_cast<int>(Gc_.rows());
    const double* G = Gc_.data();
    double* Q = Q_.data();  // nu×nu column-major
    int idx = 0;
    while (idx < np) {
      const int d = pairs_[idx].d;
      Q_.setZero();
      int l = 0;
      for (; idx < np && pairs_[idx].d == d; ++idx) {
        const Pair& pr = pairs_[idx];
        for (; l < pr.L; ) {
          ++l;  // Q += G_{l+d}ᵀ G_l
          const double* Ga = G + static_cast<std::ptrdiff_t>(l + d - 1) * nu * ld;
          const double* Gb = G + static_cast<std::ptrdiff_t>(l - 1) * nu * ld;
          for (int s2 = 0; s2 < nu; ++s2) {
            const double* gb = Gb + s2 * ld;
            for (int s = 0; s < nu; ++s) {
              const double* ga = Ga + s * ld;
              double acc = 0.0;
              for (int c = 0; c < nc; ++c) acc += ga[c] * gb[c];
              Q[s + s2 * nu] += acc;
            }
          }
        }
        for (int s2 = 0; s2 < nu; ++s2)
          for (int s = 0; s < nu; ++s) {
            H(s * nb + pr.b, s2 * nb + pr.b2) = Q[s + s2 * nu];
            H(s2 * nb + pr.b2, s * nb + pr.b) = Q[s + s2 * nu];
          }
      }
    }
    // g_b = Σ_{i=1}^{Pe−j_b} G_iᵀ ε(i + j_b)
    for (int b = 0; b < nb; ++b)
      for (int i = 1; i <= Pe - j[b]; ++i) {
        const double* Gi = G + static_cast<std::ptrdiff_t>(i - 1) * nu * ld;
        const double* e = eps_.data() + static_cast<std::ptrdiff_t>(i + j[b] - 1) * eps_.rows();
        for (int s = 0; s < nu; ++s) {
          double acc = 0.0;
          for (int c = 0; c < nc; ++c) acc += Gi[s * ld + c] * e[c];
          g_(s * nb + b) += acc;
        }
      }
  }

  // end-point outputs: one row w = γ_r A_row(r, k) each; H += w wᵀ, g += w γ_r e_r(k)
  for (int r = 0; r < ny_; ++r) {
    const OutputObjective& out = o.outputs[r];
    if (out.kind != OutputKind::EndPoint || !(out.weight > 0.0)) continue;
    const int k = end_sample(out, P);
    const double gam = out.weight;
    auto w = w_.head(n);
    w.setZero();
    for (int b = 0; b < nb && j[b] < k; ++b)
      for (int s = 0; s < nu; ++s) w(s * nb + b) = gam * S(r, (k - j[b] - 1) * nu + s);
    for (int col = 0; col < n; ++col)
      if (w(col) != 0.0) H.col(col) += w(col) * w;
    g_.head(n) += (gam * (o.y_ref(r, k - 1) - y_free(r, k - 1))) * w;
  }

  // input-move suppression ΛᵀΛ (Eq. 11b)
  for (int s = 0; s < nu; ++s) {
    const double l2 = o.move_suppression(s) * o.move_suppression(s);
    for (int b = 0; b < nb; ++b) H(s * nb + b, s * nb + b) += l2;
  }
}

// the inputs' own weight over the horizon (the file comment of qdmc.hpp): H += ρ² LᵀL,
// g −= ρ² u(k−1) Lᵀ1, in the move variables, for nb blocks starting at j[0..nb) over Pe samples
void QdmcSolver::input_weight_terms(const Eigen::Ref<const Eigen::VectorXd>& rho,
                                    const Eigen::Ref<const Eigen::VectorXd>& u_prev, const int* j, int nb, int Pe,
                                    Eigen::Ref<Eigen::MatrixXd> H, Eigen::Ref<Eigen::VectorXd> g) {
  for (int s = 0; s < rho.size(); ++s) {
    const double r2 = rho(s) * rho(s);
    if (!(r2 > 0.0)) continue;
    for (int b = 0; b < nb; ++b) {
      g(s * nb + b) -= r2 * u_prev(s) * (Pe - j[b]);
      for (int b2 = 0; b2 < nb; ++b2) H(s * nb + b, s * nb + b2) += r2 * (Pe - std::max(j[b], j[b2]));
    }
  }
}

// this sample's QP (to_absolute, later, carries the terms over to the absolute variables)
void QdmcSolver::add_input_weight(const QdmcObjectives& o, const Eigen::Ref<const Eigen::VectorXd>& u_prev) {
  input_weight_terms(o.input_weight, u_prev, block_start_.data(), nb_, P_eff_, H_.topLeftCorner(n_, n_),
                     g_.head(n_));
}

// ---- objective: dense reference ------------------------------------------------------------

// ΓA and Γe (Eqs. 3b, 4, 8, 12) in rows r·P_eff + m − 1: every sample of a continuous output,
// the end sample of an end point, zero rows for the rest (and for zero weights).
void QdmcSolver::weighted_rows(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                               const Eigen::Ref<const Eigen::MatrixXd>& y_free, int P, Eigen::Ref<Eigen::MatrixXd> A,
                               Eigen::Ref<Eigen::VectorXd> e) const {
  const int nu = nu_, nb = nb_, Pe = P_eff_;
  const int* j = block_start_.data();
  A.setZero();
  e.setZero();
  for (int r = 0; r < ny_; ++r) {
    const OutputObjective& out = o.outputs[r];
    if (!(out.weight > 0.0)) continue;
    const int k_end = out.kind == OutputKind::EndPoint ? end_sample(out, P) : 0;
    for (int m = 1; m <= Pe; ++m) {
      if (out.kind == OutputKind::EndPoint && m != k_end) continue;
      const int row = r * Pe + (m - 1);
      e(row) = out.weight * (o.y_ref(r, m - 1) - y_free(r, m - 1));
      for (int b = 0; b < nb && j[b] < m; ++b)
        for (int s = 0; s < nu; ++s)
          A(row, s * nb + b) = out.weight * S(r, (m - j[b] - 1) * nu + s);
    }
  }
}

void QdmcSolver::build_objective_dense(const QdmcObjectives& o,
                                       const Eigen::Ref<const Eigen::MatrixXd>& S,
                                       const Eigen::Ref<const Eigen::MatrixXd>& y_free, int P) {
  const int nu = nu_, nb = nb_, n = n_, Pe = P_eff_;
  auto A = A_dense_.topLeftCorner(ny_ * Pe, n);  // ΓA (Eqs. 3b, 8, 12)
  auto e = e_dense_.head(ny_ * Pe);              // Γe (Eq. 4)
  weighted_rows(o, S, y_free, P, A, e);
  auto H = H_.topLeftCorner(n, n);
  H.noalias() = A.transpose() * A;
  g_.head(n).noalias() = A.transpose() * e;
  for (int s = 0; s < nu; ++s) {
    const double l2 = o.move_suppression(s) * o.move_suppression(s);
    for (int b = 0; b < nb; ++b) H(s * nb + b, s * nb + b) += l2;
  }
}

Eigen::MatrixXd QdmcSolver::dense_dynamic_matrix(const Eigen::Ref<const Eigen::MatrixXd>& S,
                                                 int P_eff) const {
  std::vector<int> j(P_eff + 1);
  const int nb = layout_blocks(P_eff, j.data());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(ny_ * P_eff, nu_ * nb);
  for (int r = 0; r < ny_; ++r)
    for (int m = 1; m <= P_eff; ++m)
      for (int b = 0; b < nb && j[b] < m; ++b)
        for (int s = 0; s < nu_; ++s)
          A(r * P_eff + m - 1, s * nb + b) = S(r, (m - j[b] - 1) * nu_ + s);
  return A;
}

// ---- the first move split by objective (diagnostic) -----------------------------------------

Eigen::MatrixXd QdmcSolver::first_move_shares(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                                              const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                                              const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P) const {
  const int Pe = effective_horizon(P);
  std::vector<int> j(Pe + 1);
  const int nb = layout_blocks(Pe, j.data());
  const Eigen::MatrixXd A = dense_dynamic_matrix(S, Pe);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(nu_ * nb, nu_ * nb);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(nu_ * nb, ny_ + 1);
  for (int r = 0; r < ny_; ++r) {
    const OutputObjective& out = o.outputs[r];
    const int k_end = end_sample(out, P);
    const double g2 = out.weight * out.weight;
    for (int m = 1; m <= Pe; ++m) {
      if (g2 == 0.0 || (out.kind == OutputKind::EndPoint && m != k_end)) continue;
      const auto row = A.row(r * Pe + m - 1);
      H.noalias() += g2 * row.transpose() * row;
      rhs.col(r) += g2 * (o.y_ref(r, m - 1) - y_free(r, m - 1)) * row.transpose();
    }
  }
  for (int s = 0; s < nu_; ++s)
    for (int b = 0; b < nb; ++b) H(s * nb + b, s * nb + b) += o.move_suppression[s] * o.move_suppression[s];
  input_weight_terms(o.input_weight, u_prev, j.data(), nb, Pe, H, rhs.col(ny_));
  const Eigen::MatrixXd x = H.ldlt().solve(rhs);
  Eigen::MatrixXd shares(nu_, ny_ + 1);
  for (int s = 0; s < nu_; ++s) shares.row(s) = x.row(s * nb);
  return shares;
}

// ---- square-root factor (QdmcSettings::square_root_condition) ---------------------------------

// [M | e] = [ΓA Γe; Λ 0; ρL −ρu(k−1)] in the QP's variables (the dense path's rows of ΓA and
// Γe, then one λ_s row per input and block, then P_eff rows ρ_s L per input with an input
// weight; for AbsoluteInputs, Δu = D v − d₀: e gains M d₀ and M's columns are differenced as
// to_absolute differences H's), so that MᵀM and Mᵀe are the H and g that solve() formed
// (Eqs. 11a, 13); then Householder reflections in place turn it into [R z; 0 ·] (R upper
// triangular in M's top n rows, z = Qᵀe in its last column) and x0 = R⁻¹ z, the least-squares
// minimizer, by back substitution. Neither H nor g enters: R's condition is H's square root.
void QdmcSolver::square_root_factor(const QdmcObjectives& o, const Eigen::Ref<const Eigen::MatrixXd>& S,
                                    const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                                    const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P) {
  const int nu = nu_, nb = nb_, n = n_, Pe = P_eff_;
  int weighted_inputs = 0;
  for (int s = 0; s < nu; ++s) weighted_inputs += o.input_weight(s) > 0.0 ? 1 : 0;
  const int rows = ny_ * Pe + n + weighted_inputs * Pe;
  if (M_.rows() < rows || M_.cols() < n + 1)  // allocates (first use, or a larger problem)
    M_.resize(std::max<Eigen::Index>(rows, M_.rows()), std::max<Eigen::Index>(n + 1, M_.cols()));
  if (x0_.size() < n) x0_.resize(n_max_);
  auto M = M_.topLeftCorner(rows, n + 1);  // column n: e
  weighted_rows(o, S, y_free, P, M.topLeftCorner(ny_ * Pe, n), M.col(n).head(ny_ * Pe));
  M.bottomRows(rows - ny_ * Pe).setZero();
  int row = ny_ * Pe;
  for (int s = 0; s < nu; ++s)
    for (int b = 0; b < nb; ++b) M(row++, s * nb + b) = o.move_suppression(s);
  const int* j = block_start_.data();
  for (int s = 0; s < nu; ++s) {  // ρ_s u_s(k+i): rows ρ L(i, ·), right-hand side −ρ u_s(k−1)
    const double rho = o.input_weight(s);
    if (!(rho > 0.0)) continue;
    for (int i = 0; i < Pe; ++i, ++row) {
      for (int b = 0; b < nb && j[b] <= i; ++b) M(row, s * nb + b) = rho;
      M(row, n) = -rho * u_prev(s);
    }
  }
  if (settings_.variables == QdmcVariables::AbsoluteInputs) {
    for (int s = 0; s < nu; ++s) M.col(n) += u_prev(s) * M.col(s * nb);  // e + M d₀
    for (int s = 0; s < nu; ++s)
      for (int b = 0; b + 1 < nb; ++b) M.col(s * nb + b) -= M.col(s * nb + b + 1);
  }
  for (int c = 0; c < n; ++c) {
    auto x = M.col(c).segment(c, rows - c);
    const double norm = x.norm();
    if (!(norm > 0.0)) continue;
    const double alpha = x(0) > 0.0 ? -norm : norm;
    x(0) -= alpha;  // v = x − α e₁; (I − 2vvᵀ/vᵀv) x = α e₁
    const double v2 = x.squaredNorm();
    for (int cc = c + 1; cc <= n; ++cc) {  // the later columns and e
      auto y = M.col(cc).segment(c, rows - c);
      y -= (2.0 * x.dot(y) / v2) * x;
    }
    x.setZero();
    x(0) = alpha;
  }
  auto x0 = x0_.head(n);
  x0 = M.col(n).head(n);
  M.topLeftCorner(n, n).triangularView<Eigen::Upper>().solveInPlace(x0);
}

// ---- constraints -----------------------------------------------------------------------------

void QdmcSolver::build_constraints(const QdmcObjectives& o,
                                   const Eigen::Ref<const Eigen::MatrixXd>& S,
                                   const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                                   const Eigen::Ref<const Eigen::VectorXd>& u_prev) {
  const int nu = nu_, nb = nb_, n = n_, Pe = P_eff_;
  const int* j = block_start_.data();
  const bool moves = settings_.variables == QdmcVariables::Moves;
  // count the rows (only finite limits make rows), then zero C once, column by column
  int m_total = 0;
  for (int r = 0; r < ny_; ++r)
    for (int k = 0; k < Pe; ++k)
      m_total += (o.y_max(r, k) < kInf) + (o.y_min(r, k) > -kInf);
  for (int s = 0; s < nu; ++s)
    m_total += moves ? nb * ((o.u_max(s) < kInf) + (o.u_min(s) > -kInf))
                     : (nb - 1) * ((o.du_max(s) < kInf) + (o.du_min(s) > -kInf));
  C_.topLeftCorner(m_total, n).setZero();

  int m = 0;
  // output limits (Eq. 16), in moves:  −A_row Δu ≥ y* − y_max,  A_row Δu ≥ y_min − y*
  for (int r = 0; r < ny_; ++r)
    for (int k = 1; k <= Pe; ++k) {
      const double hi = o.y_max(r, k - 1), lo = o.y_min(r, k - 1);
      for (int side = 0; side < 2; ++side) {
        const bool upper = side == 0;
        if (upper ? !(hi < kInf) : !(lo > -kInf)) continue;
        const double sign = upper ? -1.0 : 1.0;
        for (int b = 0; b < nb && j[b] < k; ++b)
          for (int s = 0; s < nu; ++s) C_(m, s * nb + b) = sign * S(r, (k - j[b] - 1) * nu + s);
        c_(m++) = upper ? y_free(r, k - 1) - hi : lo - y_free(r, k - 1);
      }
    }
  m_output_rows_ = m;

  if (moves) {
    // input limits (Eq. 15): u(k−1) + Σ_{b'≤b} Δu_{s,b'} within [u_min, u_max] for every block
    for (int s = 0; s < nu; ++s)
      for (int b = 0; b < nb; ++b) {
        if (o.u_max(s) < kInf) {
          for (int b2 = 0; b2 <= b; ++b2) C_(m, s * nb + b2) = -1.0;
          c_(m++) = u_prev(s) - o.u_max(s);
        }
        if (o.u_min(s) > -kInf) {
          for (int b2 = 0; b2 <= b; ++b2) C_(m, s * nb + b2) = 1.0;
          c_(m++) = o.u_min(s) - u_prev(s);
        }
      }
    // move limits (Eq. 18): simple bounds
    for (int s = 0; s < nu; ++s) {
      lb_.segment(s * nb, nb).setConstant(o.du_min(s));
      ub_.segment(s * nb, nb).setConstant(o.du_max(s));
    }
    m_ = m;
  } else {
    to_absolute(o, u_prev);  // sets m_
  }
}

void QdmcSolver::to_absolute(const QdmcObjectives& o,
                             const Eigen::Ref<const Eigen::VectorXd>& u_prev) {
  // Δu = D v − d₀ (D: per-input first difference, d₀ = u(k−1) at block 0).
  const int nu = nu_, nb = nb_, n = n_;
  auto H = H_.topLeftCorner(n, n);
  auto g = g_.head(n);
  // g_v = Dᵀ (g + H d₀)
  auto h0 = h0_.head(n);
  h0.setZero();
  for (int s = 0; s < nu; ++s) h0 += u_prev(s) * H.col(s * nb);
  g += h0;
  for (int s = 0; s < nu; ++s)
    for (int b = 0; b + 1 < nb; ++b) g(s * nb + b) -= g(s * nb + b + 1);
  // H_v = Dᵀ H D: difference the columns, then the rows (ascending b reads b+1 unchanged)
  for (int s = 0; s < nu; ++s)
    for (int b = 0; b + 1 < nb; ++b) H.col(s * nb + b) -= H.col(s * nb + b + 1);
  for (int s = 0; s < nu; ++s)
    for (int b = 0; b + 1 < nb; ++b) H.row(s * nb + b) -= H.row(s * nb + b + 1);
  for (int col = 0; col < n; ++col)  // exact symmetry (the two differences round differently)
    for (int row = col + 1; row < n; ++row) H(row, col) = H(col, row);
  // output rows r Δu ≥ c  →  (r D) v ≥ c + r·d₀
  const int mo = m_output_rows_;
  if (mo > 0) {
    auto C = C_.topLeftCorner(mo, n);
    for (int s = 0; s < nu; ++s) c_.head(mo) += u_prev(s) * C.col(s * nb);
    for (int s = 0; s < nu; ++s)
      for (int b = 0; b + 1 < nb; ++b) C.col(s * nb + b) -= C.col(s * nb + b + 1);
  }
  // input limits (Eq. 15) are bounds; the first block's move limit folds into its bound
  for (int s = 0; s < nu; ++s) {
    lb_.segment(s * nb, nb).setConstant(o.u_min(s));
    ub_.segment(s * nb, nb).setConstant(o.u_max(s));
    lb_(s * nb) = std::max(o.u_min(s), u_prev(s) + o.du_min(s));
    ub_(s * nb) = std::min(o.u_max(s), u_prev(s) + o.du_max(s));
  }
  // move limits (Eq. 18) of the later blocks: v_b − v_{b−1} within [du_min, du_max]
  int m = mo;
  for (int s = 0; s < nu; ++s)
    for (int b = 1; b < nb; ++b) {
      if (o.du_max(s) < kInf) {
        C_(m, s * nb + b) = -1.0;
        C_(m, s * nb + b - 1) = 1.0;
        c_(m++) = -o.du_max(s);
      }
      if (o.du_min(s) > -kInf) {
        C_(m, s * nb + b) = 1.0;
        C_(m, s * nb + b - 1) = -1.0;
        c_(m++) = o.du_min(s);
      }
    }
  m_ = m;
}

// ---- solve -----------------------------------------------------------------------------------

void QdmcSolver::finish(const Eigen::Ref<const Eigen::MatrixXd>& S,
                        const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                        const Eigen::Ref<const Eigen::VectorXd>& u_prev, bool solved) {
  const int nu = nu_, nb = nb_, n = n_, Pe = P_eff_;
  const int* j = block_start_.data();
  if (qp_.n() != n) {  // the QP rejected the problem before iterating: no iterate
    moves_.head(n).setZero();
  } else if (settings_.variables == QdmcVariables::Moves) {
    moves_.head(n) = qp_.x();
  } else {
    const auto x = qp_.x();
    for (int s = 0; s < nu; ++s) {
      moves_(s * nb) = x(s * nb) - u_prev(s);
      for (int b = 1; b < nb; ++b) moves_(s * nb + b) = x(s * nb + b) - x(s * nb + b - 1);
    }
  }
  for (int s = 0; s < nu; ++s) u_next_(s) = u_prev(s) + (solved ? moves_(s * nb) : 0.0);
  // predicted outputs y* + A Δu
  for (int k = 1; k <= Pe; ++k) {
    auto y = y_pred_.col(k - 1);
    y = y_free.col(k - 1);
    for (int b = 0; b < nb && j[b] < k; ++b)
      for (int s = 0; s < nu; ++s) {
        const double dz = moves_(s * nb + b);
        if (dz != 0.0) y += dz * S.col((k - j[b] - 1) * nu + s);
      }
  }
}

bool QdmcSolver::assemble(const QdmcObjectives& objectives,
                          const Eigen::Ref<const Eigen::MatrixXd>& S,
                          const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                          const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P,
                          QdmcResult& res) {
  const auto t0 = std::chrono::steady_clock::now();
  res.horizon = P;
  res.effective_horizon = effective_horizon(P);
  if (!validate(objectives, S, y_free, u_prev, P, res)) {
    res.status = QpStatus::InvalidInput;
    if (u_prev.size() == nu_) u_next_ = u_prev;
    P_eff_ = 0;
    n_ = m_ = 0;
    prev_n_ = prev_m_ = -1;
    return false;
  }
  // 1. block layout and objective (H, g: Eqs. 20, 21)
  P_eff_ = res.effective_horizon;
  nb_ = layout_blocks(P_eff_, block_start_.data());
  n_ = nu_ * nb_;
  if (settings_.structured_hessian) build_objective_structured(objectives, S, y_free, P);
  else build_objective_dense(objectives, S, y_free, P);
  add_input_weight(objectives, u_prev);
  // 2. constraints (Eqs. 15–18), and the change of variables for absolute inputs
  build_constraints(objectives, S, y_free, u_prev);
  res.num_blocks = nb_;
  res.num_variables = n_;
  res.num_constraints = m_;
  res.matrices_s = seconds_since(t0);
  return true;
}

QdmcResult QdmcSolver::solve(const QdmcObjectives& objectives,
                             const Eigen::Ref<const Eigen::MatrixXd>& S,
                             const Eigen::Ref<const Eigen::MatrixXd>& y_free,
                             const Eigen::Ref<const Eigen::VectorXd>& u_prev, int P) {
  QdmcResult res;
  if (!assemble(objectives, S, y_free, u_prev, P, res)) return res;
  const auto t1 = std::chrono::steady_clock::now();

  // 3. the QP (Eq. 20), warm-started when its dimensions are unchanged
  res.warm_start = settings_.warm_start && n_ == prev_n_ && m_ == prev_m_;
  res.qp = qp_.solve(H_.topLeftCorner(n_, n_), g_.head(n_), C_.topLeftCorner(m_, n_),
                     c_.head(m_), lb_.head(n_), ub_.head(n_), settings_.qp, res.warm_start);
  // above the threshold, or +∞ (a failed Cholesky); NaN (not factorized) compares false
  if (settings_.square_root_condition < kInf && res.qp.condition_estimate > settings_.square_root_condition) {
    square_root_factor(objectives, S, y_free, u_prev, P);
    res.qp = qp_.solve_with_factor(M_.topLeftCorner(n_, n_), x0_.head(n_), H_.topLeftCorner(n_, n_), g_.head(n_),
                                   C_.topLeftCorner(m_, n_), c_.head(m_), lb_.head(n_), ub_.head(n_), settings_.qp,
                                   false);
    res.square_root = true;
  }
  res.qp_s = seconds_since(t1);
  res.status = res.qp.status;
  prev_n_ = n_;
  prev_m_ = m_;

  // 4. first move, predicted outputs
  const bool solved = res.status == QpStatus::Solved;
  finish(S, y_free, u_prev, solved);
  if (!solved)
    std::snprintf(res.message, sizeof(res.message),
                  "QdmcSolver::solve: QP status %s after %d iterations (n = %d, m = %d); inputs "
                  "held at u(k-1)",
                  to_string(res.status), res.qp.iterations, n_, m_);
  return res;
}

}  // namespace biped::control
