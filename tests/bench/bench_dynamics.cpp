// Benchmarks of the dynamics' hot paths, at one single-support state: the right foot's heel
// and ball in stick ~5 mm below level ground, the left foot in the air (swing).
//   BM_ForwardDynamics   one right-hand side q̈ = M⁻¹ f (model::forward_dynamics<double>)
//   BM_MassMatrix        M(q) alone (model::mass_matrix)
//   BM_LinearizeAD       A_c, B_c by forward-mode AD (plant::linearize)
//   BM_LinearizeFD       A_c, B_c by central differences (plant::linearize_fd: 48 RHS)
// Each reports `allocs_per_call`, heap allocations per call (operator new and malloc are
// replaced below by counting versions, active only inside the timed loops): it should be 0.
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "model/dynamics.hpp"
#include "plant/linearize.hpp"

// ---- allocation counting ------------------------------------------------------------------
// Global operator new/delete are replaced by counting versions. Eigen's heap goes through
// malloc, not operator new, so on glibc malloc/calloc/realloc are interposed as well,
// forwarding to glibc's own allocator (operator new allocates through that directly, so a
// new is counted once). Counting is on only while g_counting is set (inside the timed loops).
#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
#define BIPED_BENCH_COUNT_MALLOC 1
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}
#else
#define BIPED_BENCH_COUNT_MALLOC 0
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocs{0};

inline void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
inline void* raw_malloc(std::size_t size) {
#if BIPED_BENCH_COUNT_MALLOC
  return __libc_malloc(size);
#else
  return std::malloc(size);
#endif
}
void* counted_new(std::size_t size) {
  count();
  void* p = raw_malloc(size ? size : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* counted_new_aligned(std::size_t size, std::align_val_t al) {
  count();
  const std::size_t a = static_cast<std::size_t>(al);
  void* p = std::aligned_alloc(a, ((size ? size : 1) + a - 1) / a * a);
  if (!p) throw std::bad_alloc();
  return p;
}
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

#if BIPED_BENCH_COUNT_MALLOC
extern "C" {
void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
}
#endif

namespace {

using namespace biped;
using model::kNq;

struct Bench {
  model::Model m = model::default_model();
  model::VecQd q, qd;
  model::ContactState cs;
  model::PlantInput in;
  Eigen::Matrix<double, model::kNx, 1> x;
  bool ok = true;  // the right points are below the ground and the left ones above

  Bench() {
    // right leg stands (heel and ball 5 mm deep, stuck 1 mm behind where they are), left
    // leg swings forward with the knee bent
    q = model::standing_posture(m, -0.005);
    q[model::kPhiTrunk] = -0.05;
    q[model::kPhiThighL] = 0.4;
    q[model::kPhiShankL] = -0.1;
    q[model::kPhiFootL] = 0.1;
    qd << 1.2, -0.05, 0.1, -0.8, -0.6, 0.0, 1.5, 2.0, 0.5;
    qd[model::kPhiShankR] = 0.0;
    for (int c = 0; c < model::kNumContacts; ++c) {
      const Eigen::Vector2d p = model::contact_point_position(m, q, c);
      const bool right = c == model::kHeelR || c == model::kBallR;
      cs.mode[c] = right ? model::ContactMode::kStick : model::ContactMode::kAir;
      ok = ok && (right ? p.y() < 0.0 : p.y() > 0.0);
      cs.anchor_x[c] = p.x() - 0.001;
      cs.anchor_y[c] = p.y();
    }
    in.torque_Nm = {10.0, -20.0, 30.0, -5.0, 15.0, -2.0};
    in.stance = {true, false};
    x << q, qd;
  }
};

// Runs the timed loop with allocation counting on and reports allocs_per_call.
template <typename F>
void run(benchmark::State& state, const Bench& b, F&& f) {
  if (!b.ok) {
    state.SkipWithError("the benchmark state is not in single support");
    return;
  }
  g_allocs = 0;
  g_counting = true;
  for (auto _ : state) f();
  g_counting = false;
  state.counters["allocs_per_call"] =
      benchmark::Counter(static_cast<double>(g_allocs.load()), benchmark::Counter::kAvgIterations);
}

void BM_ForwardDynamics(benchmark::State& state) {
  Bench b;
  run(state, b, [&] {
    benchmark::DoNotOptimize(b.q.data());
    model::VecQd qdd = model::forward_dynamics(b.m, b.q, b.qd, b.cs, b.in);
    benchmark::DoNotOptimize(qdd.data());
  });
}
BENCHMARK(BM_ForwardDynamics);

void BM_MassMatrix(benchmark::State& state) {
  Bench b;
  run(state, b, [&] {
    benchmark::DoNotOptimize(b.q.data());
    model::MatQd M = model::mass_matrix(b.m, b.q);
    benchmark::DoNotOptimize(M.data());
  });
}
BENCHMARK(BM_MassMatrix);

void BM_LinearizeAD(benchmark::State& state) {
  Bench b;
  plant::Linearization lin;
  run(state, b, [&] {
    benchmark::DoNotOptimize(b.x.data());
    plant::linearize(b.m, b.x, b.cs, b.in, lin);
    benchmark::DoNotOptimize(lin.A.data());
  });
}
BENCHMARK(BM_LinearizeAD);

void BM_LinearizeFD(benchmark::State& state) {
  Bench b;
  plant::Linearization lin;
  run(state, b, [&] {
    benchmark::DoNotOptimize(b.x.data());
    plant::linearize_fd(b.m, b.x, b.cs, b.in, lin);
    benchmark::DoNotOptimize(lin.A.data());
  });
}
BENCHMARK(BM_LinearizeFD);

}  // namespace
