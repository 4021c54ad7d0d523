// Benchmarks of the plant: one simulated second of the passive fall with contact, the
// default body (80 kg, 1.90 m) dropped from its standing posture with the soles 3 cm above
// level ground, the knees starting to flex at 20°/s, and u = 0 (the first second of
// configs/passive_drop.yaml): flight, touch-down of heels and balls (slide, then stick), the
// knees buckling, the heels lifting.
//   BM_PlantOneSecond10ms   Plant::advance in 100 calls of 10 ms, as a controller sampling
//                           at 100 Hz would call it (the CVODE memory is re-initialised at
//                           every call and at every mode switch)
//   BM_PassiveRunOneSecond  plant::run_passive at the default 500 Hz recording rate: what
//                           `biped simulate` does, with the trajectory recorder
// Counters per simulated second (one iteration): cvode_steps; rhs_evals, the integrator's
// own right-hand-side calls (CVodeGetNumRhsEvals: NOT those of its difference-quotient
// Jacobians, 18 more per jac_evals); jac_evals; lin_setups (I − γJ formed and factored);
// events (contact mode switches).
// Arguments (README "Speed"): /J/C/L with J = 0 CVODE's difference-quotient Jacobian, 1 the
// analytic one (IntegratorSettings::jacobian); C = 1 continuation across advance() calls;
// L = 0 SUNLinSol_Dense, 1 Eigen's fixed-size LU, 2 the 9 × 9 Schur complement's LU
// (IntegratorSettings::linear_solver).
#include <benchmark/benchmark.h>

#include <cmath>

#include "model/dynamics.hpp"
#include "plant/passive_run.hpp"
#include "plant/plant.hpp"

namespace {

using namespace biped;

struct Fall {
  model::Model m = model::default_model();
  plant::IntegratorSettings settings;  // rtol 1e-6, atol 1e-8 (the config defaults); /J/C/L below
  plant::PlantState x0 = plant::make_state(m, model::standing_posture(m, 0.03), knees_flexing());

  // thighs +10°/s, shanks −10°/s: the knees flex at 20°/s (passive_drop.yaml's q̇)
  static model::VecQd knees_flexing() {
    const double w = 10.0 * M_PI / 180.0;
    model::VecQd qd = model::VecQd::Zero();
    qd[model::kPhiThighR] = qd[model::kPhiThighL] = w;
    qd[model::kPhiShankR] = qd[model::kPhiShankL] = -w;
    return qd;
  }
};

void report(benchmark::State& state, const plant::PlantStats& a, const plant::PlantStats& b) {
  const auto per_iter = [&](long x) {
    return benchmark::Counter(static_cast<double>(x), benchmark::Counter::kAvgIterations);
  };
  state.counters["cvode_steps"] = per_iter(b.steps - a.steps);
  state.counters["rhs_evals"] = per_iter(b.rhs_evals - a.rhs_evals);
  state.counters["jac_evals"] = per_iter(b.jac_evals - a.jac_evals);
  state.counters["lin_setups"] = per_iter(b.lin_setups - a.lin_setups);
  state.counters["events"] = per_iter(b.events - a.events);
}

plant::IntegratorSettings settings_of(const benchmark::State& state) {
  plant::IntegratorSettings s;
  s.jacobian = state.range(0) ? plant::JacobianMethod::kAnalytic : plant::JacobianMethod::kDifferenceQuotient;
  s.continuation = state.range(1) != 0;
  s.linear_solver = state.range(2) == 2   ? plant::LinearSolverKind::kSchur
                    : state.range(2) == 1 ? plant::LinearSolverKind::kEigenLu
                                          : plant::LinearSolverKind::kSundialsDense;
  return s;
}

void BM_PlantOneSecond10ms(benchmark::State& state) {
  Fall f;
  f.settings = settings_of(state);
  plant::Plant p(f.m, f.settings);
  const model::PlantInput zero;
  const plant::PlantStats before = p.stats();
  for (auto _ : state) {
    plant::PlantState s = f.x0;
    for (int k = 0; k < 100; ++k) {
      if (p.advance(s, zero, 0.01).status != plant::AdvanceStatus::kOk) {
        state.SkipWithError(p.last_error().c_str());
        return;
      }
    }
    benchmark::DoNotOptimize(s.x.data());
  }
  report(state, before, p.stats());
}
BENCHMARK(BM_PlantOneSecond10ms)->ArgsProduct({{0, 1}, {0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

void BM_PassiveRunOneSecond(benchmark::State& state) {
  Fall f;
  f.settings = settings_of(state);
  plant::PassiveRunSettings rs;
  rs.duration_s = 1.0;
  rs.record_rate_Hz = 500.0;
  plant::PlantStats total;
  for (auto _ : state) {
    plant::PassiveRunResult r = plant::run_passive(f.m, f.settings, f.x0, rs);
    if (r.status != plant::RunStatus::kCompleted) {
      state.SkipWithError(r.message.c_str());
      return;
    }
    total.steps += r.stats.steps;
    total.rhs_evals += r.stats.rhs_evals;
    total.jac_evals += r.stats.jac_evals;
    total.lin_setups += r.stats.lin_setups;
    total.events += r.stats.events;
    benchmark::DoNotOptimize(r.trajectory.q.data());
  }
  report(state, plant::PlantStats{}, total);
}
BENCHMARK(BM_PassiveRunOneSecond)->ArgsProduct({{0, 1}, {0, 1}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace
