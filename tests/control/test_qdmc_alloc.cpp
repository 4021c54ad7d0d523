// No heap allocation in the per-sample path: MatrixExponential, ZohDiscretizer,
// step_responses, QdmcSolver::solve (structured H, both formulations, with and without move
// blocking, constraints active, shrinking horizon) and SuccessiveQdmc::step; and a whole walk
// of the basic gait, which allocates nothing after its start-up (here because the hooks are).
//
// How allocations are detected.  This test binary already replaces the global operator new
// and malloc/calloc/realloc with counting versions (tests/control/test_qp.cpp; their counters
// are private to that file), and a second strong definition would not link.  So this file
// counts the other half: it defines `free` (weak: a strong definition elsewhere wins) and
// reads glibc's mallinfo2() in-use bytes.  A window that calls free() zero times and leaves
// the in-use bytes unchanged allocated nothing that it released (every Eigen temporary and
// std:: container is released at scope end) and kept nothing from the main heap.  A probe
// checks that the hook is live; without it (other libc, sanitizers) the test is skipped.
// Should test_qp.cpp's hooks go away, the weak malloc/calloc/realloc here count directly.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <random>
#include <vector>

#include "control/discretize.hpp"
#include "control/qdmc.hpp"
#include "config/run_config.hpp"
#include "control/successive_qdmc.hpp"
#include "gait/walker.hpp"
#include "test_qdmc_plants.hpp"

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#include <malloc.h>
#define BIPED_QDMC_ALLOC_HOOKS 1
namespace {
std::atomic<bool> g_qdmc_counting{false};
std::atomic<long> g_qdmc_frees{0};
std::atomic<long> g_qdmc_mallocs{0};
}  // namespace
extern "C" {
void __libc_free(void*);
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
__attribute__((weak)) void free(void* p) noexcept {
  if (p && g_qdmc_counting.load(std::memory_order_relaxed))
    g_qdmc_frees.fetch_add(1, std::memory_order_relaxed);
  __libc_free(p);
}
__attribute__((weak)) void* malloc(std::size_t n) noexcept {
  if (g_qdmc_counting.load(std::memory_order_relaxed))
    g_qdmc_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
__attribute__((weak)) void* calloc(std::size_t c, std::size_t n) noexcept {
  if (g_qdmc_counting.load(std::memory_order_relaxed))
    g_qdmc_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(c, n);
}
__attribute__((weak)) void* realloc(void* p, std::size_t n) noexcept {
  if (g_qdmc_counting.load(std::memory_order_relaxed))
    g_qdmc_mallocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
}
#else
#define BIPED_QDMC_ALLOC_HOOKS 0
#endif

namespace {

using biped::control::doubling_blocks;
using biped::control::MatrixExponential;
using biped::control::OutputKind;
using biped::control::QdmcObjectives;
using biped::control::QdmcSettings;
using biped::control::QdmcSolver;
using biped::control::QdmcVariables;
using biped::control::QpStatus;
using biped::control::SampleStatus;
using biped::control::SuccessiveQdmc;
using biped::control::ZohDiscretizer;
using Eigen::MatrixXd;
using Eigen::VectorXd;

volatile double g_sink = 0.0;

struct Window {
  long frees = 0, mallocs = 0;
  long long in_use_delta = 0;
};

#if BIPED_QDMC_ALLOC_HOOKS
long long in_use_bytes() {
  const struct mallinfo2 mi = mallinfo2();
  return static_cast<long long>(mi.uordblks + mi.hblkhd);
}
template <class F>
Window count_allocations(F&& f) {
  Window w;
  const long long before = in_use_bytes();
  g_qdmc_frees = 0;
  g_qdmc_mallocs = 0;
  g_qdmc_counting = true;
  f();
  g_qdmc_counting = false;
  w.frees = g_qdmc_frees.load();
  w.mallocs = g_qdmc_mallocs.load();
  w.in_use_delta = in_use_bytes() - before;
  return w;
}
bool hooks_live() {
  // through volatile pointers, so that the compiler cannot elide the pair
  void* (*volatile alloc)(std::size_t) = &std::malloc;
  void (*volatile release)(void*) = &std::free;
  const Window w = count_allocations([&] { release(alloc(4096)); });
  return w.frees == 1;
}
#define REQUIRE_HOOKS() \
  if (!hooks_live()) GTEST_SKIP() << "free() hook not active in this binary"
#else
template <class F>
Window count_allocations(F&& f) {
  f();
  return {};
}
#define REQUIRE_HOOKS() GTEST_SKIP() << "allocation hooks need glibc without sanitizers"
#endif

#define EXPECT_NO_ALLOCATION(w, what)                   \
  do {                                                  \
    EXPECT_EQ((w).frees, 0) << what;                    \
    EXPECT_EQ((w).mallocs, 0) << what;                  \
    EXPECT_EQ((w).in_use_delta, 0) << what;             \
  } while (0)

MatrixXd random_matrix(std::mt19937& rng, int rows, int cols) {
  std::normal_distribution<double> N(0.0, 1.0);
  MatrixXd A(rows, cols);
  for (int i = 0; i < rows * cols; ++i) A.data()[i] = N(rng);
  return A;
}

TEST(QdmcAllocation, ProbeSeesAllocations) {
  REQUIRE_HOOKS();
  const Window w = count_allocations([] {
    MatrixXd a = MatrixXd::Random(50, 50);
    MatrixXd b = a * a;  // Eigen storage and GEMM
    g_sink = b(0, 0);
  });
  EXPECT_GT(w.frees, 0);
}

TEST(DiscretizeAllocation, ExponentialZohAndStepResponses) {
  REQUIRE_HOOKS();
  std::mt19937 rng(1);
  const int nx = 18, nu = 6, ny = 4, P = 40;
  const MatrixXd A = random_matrix(rng, nx, nx), B = random_matrix(rng, nx, nu);
  const MatrixXd C = random_matrix(rng, ny, nx);
  MatrixExponential expm(nx + nu);
  ZohDiscretizer zoh(nx, nu);
  const MatrixXd M = random_matrix(rng, nx + nu, nx + nu);
  const MatrixXd M1 = 0.01 * M, M2 = 0.1 * M, M3 = 3.0 * M;
  MatrixXd E(nx + nu, nx + nu);
  MatrixXd Phi(nx, nx), Gam(nx, nu), W(nx, nu), Wn(nx, nu), S(ny, nu * P);
  bool ok = true;
  const Window w = count_allocations([&] {
    for (const MatrixXd* Mi : {&M1, &M2, &M3}) ok &= expm.compute(*Mi, E);
    ok &= zoh.discretize(A, B, 0.01, Phi, Gam);
    biped::control::step_responses(Phi, Gam, C, P, S, W, Wn);
  });
  EXPECT_TRUE(ok);
  EXPECT_NO_ALLOCATION(w, "discretize");
}

TEST(QdmcAllocation, SolverPerSample) {
  REQUIRE_HOOKS();
  std::mt19937 rng(2);
  const int nu = 6, ny = 4, P_max = 30;
  for (QdmcVariables vars : {QdmcVariables::Moves, QdmcVariables::AbsoluteInputs}) {
    for (bool blocked : {false, true}) {
      QdmcSettings set;
      set.min_horizon = 4;
      set.variables = vars;
      if (blocked) set.block_lengths = doubling_blocks(8);
      QdmcSolver solver(nu, ny, P_max, set);
      QdmcObjectives o(nu, ny, P_max);
      o.outputs[0] = {OutputKind::Continuous, 5.0, 0};
      o.outputs[1] = {OutputKind::Continuous, 2.0, 0};
      o.outputs[2] = {OutputKind::EndPoint, 20.0, 0};
      o.outputs[3] = {OutputKind::EndPoint, 10.0, 3};  // at max(3, P_min) = 4
      o.y_ref = 3.0 * random_matrix(rng, ny, P_max);
      o.move_suppression.setConstant(0.2);
      o.u_min.setConstant(-1.0);
      o.u_max.setConstant(1.0);
      o.du_min.setConstant(-0.5);
      o.du_max.setConstant(0.5);
      o.y_min.row(1).setConstant(-2.0);
      o.y_max.row(1).setConstant(2.0);
      const MatrixXd S = 0.3 * random_matrix(rng, ny, nu * P_max);
      const MatrixXd y_free = 0.3 * random_matrix(rng, ny, P_max);
      const VectorXd u_prev = 0.1 * random_matrix(rng, nu, 1);
      ASSERT_EQ(solver.solve(o, S, y_free, u_prev, P_max).status, QpStatus::Solved);  // warm-up
      int solved = 0;
      QpStatus last_bad = QpStatus::Solved;
      const Window w = count_allocations([&] {
        for (int P = P_max; P >= -2; P -= 3) {  // shrinking horizon and an overrun
          const QpStatus st = solver.solve(o, S, y_free, u_prev, P).status;
          solved += st == QpStatus::Solved;
          if (st != QpStatus::Solved) last_bad = st;
        }
      });
      EXPECT_EQ(last_bad, QpStatus::Solved) << biped::control::to_string(last_bad);
      EXPECT_EQ(solved, 11);
      EXPECT_NO_ALLOCATION(w, (blocked ? "blocked " : "") << (vars == QdmcVariables::Moves
                                                                 ? "moves"
                                                                 : "absolute"));
    }
  }
}

TEST(QdmcAllocation, SuccessiveQdmcStep) {
  REQUIRE_HOOKS();
  std::mt19937 rng(3);
  MatrixXd A = random_matrix(rng, 8, 8) - 2.0 * MatrixXd::Identity(8, 8);
  biped::control::testing::LinearPlant plant(A, random_matrix(rng, 8, 3),
                                             random_matrix(rng, 2, 8));
  QdmcSettings set;
  set.min_horizon = 3;
  SuccessiveQdmc ctrl(plant, 20, set);
  QdmcObjectives o(3, 2, 20);
  o.outputs[0] = {OutputKind::Continuous, 5.0, 0};
  o.outputs[1] = {OutputKind::EndPoint, 10.0, 0};
  o.set_reference(0, 0.5);
  o.set_reference(1, -0.5);
  o.u_min.setConstant(-0.4);
  o.u_max.setConstant(0.4);
  auto x = plant.make_state(VectorXd::Zero(8));
  VectorXd u = VectorXd::Zero(3);
  ASSERT_EQ(ctrl.step(*x, u, o, 0.05, 20).status, SampleStatus::Ok);  // warm-up (clone, dt)
  plant.advance(*x, ctrl.u_next(), 0.05);
  int ok = 0;
  const Window w = count_allocations([&] {
    for (int k = 1; k < 25; ++k) {
      ok += ctrl.step(*x, u, o, 0.05, 20 - k).status == SampleStatus::Ok;
      u = ctrl.u_next();
      plant.advance(*x, u, 0.05);
    }
  });
  EXPECT_EQ(ok, 24);
  EXPECT_NO_ALLOCATION(w, "SuccessiveQdmc::step");
}

// The whole closed loop — App. B's per-sample re-plan, the phase switches, the controller,
// the free responses and the plant with its recording — allocates nothing after the walk's
// start-up: a walk of the basic gait stopped at 4 s makes exactly the allocations of one
// stopped at 2 s (both past the first cycle's heel contact, double support and toe-off): it
// releases exactly as many blocks, and every block a walk allocates it releases by its end.
// (The result's records are reserved for WalkSettings::max_duration_s.)
TEST(WalkAllocation, NothingAfterStartUp) {
  REQUIRE_HOOKS();
  const biped::config::RunConfig c =
      biped::config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  auto walk_until = [&](double t_s, std::size_t& samples) {
    return count_allocations([&] {
      biped::gait::WalkSettings ws;
      ws.max_duration_s = t_s;
      const biped::gait::WalkResult r =
          biped::gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
      samples = r.samples.size();
      g_sink = r.t_end_s;
    });
  };
  std::size_t n2 = 0, n4 = 0;
  const Window w2 = walk_until(2.0, n2), w4 = walk_until(4.0, n4);
  ASSERT_GT(n4, n2 + 100);  // the longer walk really ran longer (133 more samples)
  // every block of the walk is released by its end: the frees count its allocations (through
  // operator new as well as malloc), and the start-up does allocate, so the probe sees the walk
  EXPECT_GT(w2.frees, 100);
  EXPECT_EQ(w4.frees, w2.frees) << n2 << " vs " << n4 << " samples";
  EXPECT_EQ(w4.mallocs, w2.mallocs);
  // (mallinfo2's in-use bytes are no measure here: the walks free blocks, and glibc counts the
  // ones its thread cache holds as in use, so they vary by a few hundred bytes from walk to
  // walk; heaptrack finds no leak across repeated walks: `biped bench --repeat 1` and `3`.)
}

}  // namespace
