// Benchmarks for the QDMC controller's per-sample stages on the biped's shapes: nx = 18
// states, nu = 6 inputs, ny = 4 outputs (2 continuous, 2 end point), Δt = 10 ms, horizon
// P = 10, 20, 40.  The linear model is synthetic but biped-shaped (A_c = [0 I; K D] with a
// zero column in K: singular, as the floating base makes the biped's).  Fixed seeds.
//
//   BM_ExpAugmented           MatrixExponential of the 24×24 augmented matrix [A_c B_c; 0 0]Δt
//   BM_ExpEigenReference      the same with Eigen's unsupported MatrixFunctions (allocates)
//   BM_Discretize             ZohDiscretizer (augmented matrix + exponential + copy-out)
//   BM_StepResponses/P        W₁ = Γ, W_{i+1} = ΦW_i + Γ, S_i = C W_i
//   BM_Assemble/P/blk/str     H, g, C, c, bounds (QdmcSolver::assemble): str = 1 structured
//                             (block-Toeplitz prefix sums + rank-1 end points), 0 dense ΓA
//                             and (ΓA)ᵀ(ΓA); blk = 1 with move blocking 1,1,2,2,4,4,…
//   BM_Solve/P/blk/abs/warm   one QdmcSolver::solve (assembly + QP + first move) with input
//                             limits active on part of the plan; abs = 1 absolute-input
//                             variables; warm = 1 warm start from the previous active set.
//                             Two neighbouring samples alternate (S and y* perturbed by
//                             0.1 %), so H changes on every call as it does when the plant
//                             is re-linearized, and the QP's Cholesky is never reused.
// Counters: n (variables), m (general rows), active (final active set), iters (dual steps),
// warm (constraints taken over from the previous active set).
#include <benchmark/benchmark.h>

#include <random>
#include <unsupported/Eigen/MatrixFunctions>

#include "control/discretize.hpp"
#include "control/qdmc.hpp"

namespace {

using namespace biped::control;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kNx = 18, kNu = 6, kNy = 4;
constexpr double kDt = 0.01;

MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd A(rows, cols);
  for (int i = 0; i < rows * cols; ++i) A.data()[i] = N(rng);
  return A;
}

struct Model {
  MatrixXd A, B, C, Phi, Gamma;
};

Model biped_like(unsigned seed) {
  std::mt19937 rng(seed);
  const int nq = kNx / 2;
  Model m;
  m.A = MatrixXd::Zero(kNx, kNx);
  m.A.topRightCorner(nq, nq).setIdentity();
  MatrixXd K = -20.0 * random_matrix(rng, nq, nq);
  K.col(0).setZero();
  m.A.bottomLeftCorner(nq, nq) = K;
  m.A.bottomRightCorner(nq, nq) = -2.0 * MatrixXd::Identity(nq, nq) + random_matrix(rng, nq, nq);
  m.B = MatrixXd::Zero(kNx, kNu);
  m.B.bottomRows(nq) = 0.2 * random_matrix(rng, nq, kNu);
  m.C = MatrixXd::Zero(kNy, kNx);
  m.C.leftCols(nq) = random_matrix(rng, kNy, nq);  // angles: outputs of the positions
  m.Phi.resize(kNx, kNx);
  m.Gamma.resize(kNx, kNu);
  ZohDiscretizer zoh(kNx, kNu);
  zoh.discretize(m.A, m.B, kDt, m.Phi, m.Gamma);
  return m;
}

MatrixXd step_responses_of(const Model& m, int P) {
  MatrixXd S(kNy, kNu * P), W(kNx, kNu), Wn(kNx, kNu);
  step_responses(m.Phi, m.Gamma, m.C, P, S, W, Wn);
  return S;
}

// A sample's data: step responses, free response, objectives.
struct Sample {
  MatrixXd S, y_free;
  VectorXd u_prev;
};

Sample make_sample(unsigned seed, int P) {
  std::mt19937 rng(seed + 100);
  Sample s;
  s.S = step_responses_of(biped_like(seed), P);
  s.y_free = 0.05 * random_matrix(rng, kNy, P);
  s.u_prev = VectorXd::Zero(kNu);
  return s;
}

// The next sample of the same run: step and free responses perturbed by 0.1 % (a new
// linearization point), so H changes but the active set mostly does not.
Sample next_sample(const Sample& a, unsigned seed) {
  std::mt19937 rng(seed);
  Sample b = a;
  b.S.array() *= 1.0 + 1e-3 * random_matrix(rng, a.S.rows(), a.S.cols()).array();
  b.y_free += 1e-3 * 0.05 * random_matrix(rng, a.y_free.rows(), a.y_free.cols());
  return b;
}

QdmcObjectives make_objectives(int P) {
  QdmcObjectives o(kNu, kNy, P);
  o.outputs[0] = {OutputKind::Continuous, 200.0, 0};  // e.g. trunk angle (1/rad)
  o.outputs[1] = {OutputKind::Continuous, 60.0, 0};   // stance knee
  o.outputs[2] = {OutputKind::EndPoint, 200.0, 0};    // swing knee at heel contact
  o.outputs[3] = {OutputKind::EndPoint, 2000.0, 0};   // swing femur
  o.set_reference(0, 0.0);
  o.set_reference(1, 0.0);
  o.set_reference(2, 0.3);
  o.set_reference(3, -0.2);
  o.move_suppression.setConstant(0.05);  // 1/(N m)
  return o;
}

QdmcSettings settings(bool blocked, bool structured, bool absolute, bool warm) {
  QdmcSettings s;
  s.min_horizon = 5;
  if (blocked) s.block_lengths = doubling_blocks(10);
  s.structured_hessian = structured;
  s.variables = absolute ? QdmcVariables::AbsoluteInputs : QdmcVariables::Moves;
  s.warm_start = warm;
  s.qp.reuse_factorization = false;
  return s;
}

// Input limits at 60 % of the unconstrained plan's largest |u_s| per input: active somewhere.
void set_active_input_limits(QdmcObjectives& o, const Sample& s, int P, bool blocked) {
  QdmcSolver probe(kNu, kNy, P, settings(blocked, true, true, false));
  const QdmcResult r = probe.solve(o, s.S, s.y_free, s.u_prev, P);
  if (r.status != QpStatus::Solved) return;
  const int nb = r.num_blocks;
  const VectorXd du = probe.moves();
  for (int i = 0; i < kNu; ++i) {
    double u = s.u_prev(i), peak = 0.0;
    for (int b = 0; b < nb; ++b) {
      u += du(i * nb + b);
      peak = std::max(peak, std::abs(u));
    }
    o.u_max(i) = 0.6 * peak + 1e-3;
    o.u_min(i) = -o.u_max(i);
  }
}

void BM_ExpAugmented(benchmark::State& state) {
  const Model m = biped_like(1);
  MatrixXd M = MatrixXd::Zero(kNx + kNu, kNx + kNu), E(kNx + kNu, kNx + kNu);
  M.topLeftCorner(kNx, kNx) = m.A * kDt;
  M.topRightCorner(kNx, kNu) = m.B * kDt;
  MatrixExponential expm(kNx + kNu);
  for (auto _ : state) {
    expm.compute(M, E);
    benchmark::DoNotOptimize(E.data());
  }
  state.counters["degree"] = expm.last_degree();
  state.counters["squarings"] = expm.last_squarings();
}
BENCHMARK(BM_ExpAugmented);

void BM_ExpEigenReference(benchmark::State& state) {
  const Model m = biped_like(1);
  MatrixXd M = MatrixXd::Zero(kNx + kNu, kNx + kNu), E(kNx + kNu, kNx + kNu);
  M.topLeftCorner(kNx, kNx) = m.A * kDt;
  M.topRightCorner(kNx, kNu) = m.B * kDt;
  for (auto _ : state) {
    E = M.exp();
    benchmark::DoNotOptimize(E.data());
  }
}
BENCHMARK(BM_ExpEigenReference);

void BM_Discretize(benchmark::State& state) {
  const Model m = biped_like(1);
  ZohDiscretizer zoh(kNx, kNu);
  MatrixXd Phi(kNx, kNx), Gam(kNx, kNu);
  for (auto _ : state) {
    zoh.discretize(m.A, m.B, kDt, Phi, Gam);
    benchmark::DoNotOptimize(Gam.data());
  }
}
BENCHMARK(BM_Discretize);

void BM_StepResponses(benchmark::State& state) {
  const int P = static_cast<int>(state.range(0));
  const Model m = biped_like(1);
  MatrixXd S(kNy, kNu * P), W(kNx, kNu), Wn(kNx, kNu);
  for (auto _ : state) {
    step_responses(m.Phi, m.Gamma, m.C, P, S, W, Wn);
    benchmark::DoNotOptimize(S.data());
  }
}
BENCHMARK(BM_StepResponses)->Arg(10)->Arg(20)->Arg(40);

void BM_Assemble(benchmark::State& state) {
  const int P = static_cast<int>(state.range(0));
  const bool blocked = state.range(1) != 0, structured = state.range(2) != 0;
  const Sample s = make_sample(1, P);
  QdmcObjectives o = make_objectives(P);
  set_active_input_limits(o, s, P, blocked);
  QdmcSolver solver(kNu, kNy, P, settings(blocked, structured, false, false));
  QdmcResult r;
  for (auto _ : state) {
    solver.assemble(o, s.S, s.y_free, s.u_prev, P, r);
    benchmark::DoNotOptimize(solver.hessian().data());
  }
  state.counters["n"] = r.num_variables;
  state.counters["m"] = r.num_constraints;
}
BENCHMARK(BM_Assemble)->ArgsProduct({{10, 20, 40}, {0, 1}, {1, 0}});

void BM_Solve(benchmark::State& state) {
  const int P = static_cast<int>(state.range(0));
  const bool blocked = state.range(1) != 0, absolute = state.range(2) != 0;
  const bool warm = state.range(3) != 0;
  const Sample s0 = make_sample(1, P);
  const Sample s[2] = {s0, next_sample(s0, 7)};
  QdmcObjectives o = make_objectives(P);
  set_active_input_limits(o, s[0], P, blocked);
  QdmcSolver solver(kNu, kNy, P, settings(blocked, true, absolute, warm));
  QdmcResult r;
  long iters = 0, active = 0, calls = 0, failed = 0, warm_active = 0;
  for (auto _ : state) {
    const Sample& si = s[calls & 1];
    r = solver.solve(o, si.S, si.y_free, si.u_prev, P);
    benchmark::DoNotOptimize(solver.u_next().data());
    iters += r.qp.iterations;
    active += r.qp.active_count;
    warm_active += r.qp.warm_start_active;
    failed += r.status != QpStatus::Solved;
    ++calls;
  }
  state.counters["n"] = r.num_variables;
  state.counters["m"] = r.num_constraints;
  state.counters["active"] = static_cast<double>(active) / calls;
  state.counters["iters"] = static_cast<double>(iters) / calls;
  state.counters["warm"] = static_cast<double>(warm_active) / calls;
  if (failed) state.SkipWithError("a QP was not solved");
}
BENCHMARK(BM_Solve)->ArgsProduct({{10, 20, 40}, {0, 1}, {0, 1}, {0, 1}});

}  // namespace
