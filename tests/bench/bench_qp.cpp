// Benchmarks for the Goldfarb–Idnani QP solver on MPC-shaped problems: n variables,
// m = 2n general rows (about 10% active at the solution), box bounds on every variable
// (about 5% active).  Fixed seeds.
//   BM_QpCold            cold solve, factorization recomputed every time
//   BM_QpColdReuseH      cold active set, Cholesky reused (constant Hessian)
//   BM_QpWarm            warm start after a small perturbation of g, Cholesky reused
//   BM_QpWarmNoReuse     warm start, factorization recomputed
#include <benchmark/benchmark.h>

#include <random>

#include "control/qp.hpp"

namespace {

using biped::control::QpResult;
using biped::control::QpSettings;
using biped::control::QpStatus;
using biped::control::QpWorkspace;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd H, C;
  VectorXd g, g2, c, lb, ub;
};

Problem make_problem(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int m = 2 * n;
  Problem p;
  MatrixXd M(n, n);
  for (int i = 0; i < n * n; ++i) M.data()[i] = N(rng);
  p.H = M.transpose() * M / n;
  p.H.diagonal().array() += 0.1;
  p.C.resize(m, n);
  for (int i = 0; i < m * n; ++i) p.C.data()[i] = N(rng);
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x(i) = U(rng) - 0.5;
  VectorXd lam = VectorXd::Zero(m), mul = VectorXd::Zero(n), muu = VectorXd::Zero(n);
  p.c = p.C * x;
  for (int i = 0; i < m; ++i) {
    if (U(rng) < 0.10) lam(i) = 0.2 + U(rng);
    else p.c(i) -= 0.05 + U(rng);
  }
  p.lb.resize(n);
  p.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    p.lb(i) = x(i) - 0.05 - U(rng);
    p.ub(i) = x(i) + 0.05 + U(rng);
    const double r = U(rng);
    if (r < 0.025) { p.lb(i) = x(i); mul(i) = 0.2 + U(rng); }
    else if (r < 0.05) { p.ub(i) = x(i); muu(i) = 0.2 + U(rng); }
  }
  p.g = p.H * x - p.C.transpose() * lam - mul + muu;
  p.g2 = p.g;
  for (int i = 0; i < n; ++i) p.g2(i) += 1e-3 * N(rng);
  return p;
}

void report(benchmark::State& state, const QpResult& r, long iters, long runs) {
  if (r.status != QpStatus::Solved || !r.kkt_ok) state.SkipWithError("QP not solved");
  state.counters["iters"] = runs ? static_cast<double>(iters) / runs : 0.0;
  state.counters["active"] = r.active_count;
}

void run(benchmark::State& state, bool warm, bool reuse) {
  const int n = static_cast<int>(state.range(0));
  const Problem p = make_problem(n, 1234 + n);
  QpWorkspace ws(n, 2 * n);
  QpSettings s;
  s.reuse_factorization = reuse;
  QpResult r = ws.solve(p.H, p.g, p.C, p.c, p.lb, p.ub, s);
  long iters = 0, runs = 0;
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    r = ws.solve(p.H, flip ? p.g2 : p.g, p.C, p.c, p.lb, p.ub, s, warm);
    iters += r.iterations;
    ++runs;
    benchmark::DoNotOptimize(ws.x().data());
  }
  report(state, r, iters, runs);
}

void BM_QpCold(benchmark::State& state) { run(state, false, false); }
void BM_QpColdReuseH(benchmark::State& state) { run(state, false, true); }
void BM_QpWarm(benchmark::State& state) { run(state, true, true); }
void BM_QpWarmNoReuse(benchmark::State& state) { run(state, true, false); }

BENCHMARK(BM_QpCold)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpColdReuseH)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpWarm)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpWarmNoReuse)->Arg(50)->Arg(100)->Arg(200)->Arg(300)->Unit(benchmark::kMicrosecond);

}  // namespace
