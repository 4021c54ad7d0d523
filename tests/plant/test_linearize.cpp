// Tests of the linearization (plant/linearize.hpp): the exact AD Jacobians against central
// finite differences and against AD through the whole forward_dynamics<T>, on states in
// double support (stick), sliding, mixed and in flight; structure (passive joint, the
// kinematic rows, symplectic structure at rest); no heap allocation.
#include "plant/linearize.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <thread>
#include <unsupported/Eigen/AutoDiff>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "model/dynamics.hpp"

using namespace biped;
using model::kNq;
using model::kNx;
using XVec = Eigen::Matrix<double, kNx, 1>;

namespace {

constexpr double kDeg = M_PI / 180.0;

enum class Scenario { kStick, kSlide, kMixed, kAir };

struct Point {
  XVec x;
  model::ContactState cs;
  model::PlantInput in;
};

// A walking-like posture (segment angles within ±25°), the lowest contact point 2–12 mm
// below level ground (5 cm above it in flight), slow motion (so the contact dampers do not
// dominate), random torques. Every penetrating point touches (stick with its anchor a few mm off, or slide in the
// direction it moves); the others are in the air. The state is redrawn until every touching
// point carries F_n > 200 N, so that no finite-difference perturbation (ΔF_n ≤ ~10 N, see
// linearize.cpp) crosses the F_n = 0 clamp, and every joint is ≥ 1° from its stops' corners.
Point make_point(const model::Model& m, std::mt19937& rng, Scenario sc) {
  std::uniform_real_distribution<double> ang(-25.0 * kDeg, 25.0 * kDeg), rate(-0.5, 0.5),
      vel(-0.1, 0.1), off(-0.005, 0.005), tau(-60.0, 60.0), depth(0.002, 0.012);
  for (int attempt = 0; attempt < 1000; ++attempt) {
    model::VecQd q = model::standing_posture(m, 0.0), qd;
    for (int i = model::kPhiTrunk; i < kNq; ++i) q[i] = ang(rng);
    for (int i = 0; i < kNq; ++i) qd[i] = i < 2 ? vel(rng) : rate(rng);
    double lowest = 1e9;
    for (int c = 0; c < model::kNumContacts; ++c)
      lowest = std::fmin(lowest, model::contact_point_position(m, q, c).y());
    q[model::kHipY] += (sc == Scenario::kAir ? 0.05 : -depth(rng)) - lowest;
    Point p;
    p.x << q, qd;
    for (double& u : p.in.torque_Nm) u = tau(rng);
    p.in.stance = {true, false};
    bool ok = true;
    for (int c = 0; c < model::kNumContacts; ++c) {
      const Eigen::Vector2d pos = model::contact_point_position(m, q, c);
      const Eigen::Vector2d v = model::contact_point_velocity(m, q, qd, c);
      p.cs.anchor_x[c] = pos.x() + off(rng);
      p.cs.anchor_y[c] = pos.y();
      if (pos.y() >= 0.0) {
        p.cs.mode[c] = model::ContactMode::kAir;
        continue;
      }
      const bool slide = sc == Scenario::kSlide || (sc == Scenario::kMixed && c % 2 == 1);
      p.cs.mode[c] = !slide ? model::ContactMode::kStick
                            : (v.x() > 0.0 ? model::ContactMode::kSlideForward : model::ContactMode::kSlideBackward);
      const double fn = -m.contact.stiffness_y_N_per_m * pos.y() - m.contact.damping_y_Ns_per_m * v.y();
      ok = ok && fn > 200.0;
    }
    for (int j = 0; j < model::kNumJoints; ++j) {
      const auto& jp = m.joints[j];
      const double th = model::joint_angle(q, j), d = jp.stop_smoothing_rad;
      for (const double c : {jp.min_rad - d, jp.min_rad, jp.max_rad, jp.max_rad + d})
        ok = ok && std::fabs(th - c) > 1.0 * kDeg;
    }
    int touching = 0;
    for (auto mode : p.cs.mode) touching += mode != model::ContactMode::kAir;
    if (sc != Scenario::kAir) ok = ok && touching >= 2;
    if (ok) return p;
  }
  ADD_FAILURE() << "could not draw a state";
  return {};
}

const char* name(Scenario s) {
  switch (s) {
    case Scenario::kStick: return "stick";
    case Scenario::kSlide: return "slide";
    case Scenario::kMixed: return "mixed";
    case Scenario::kAir: return "air";
  }
  return "?";
}

// The rounding term of the bound below, before division by the step: one evaluation of q̈ is
// good to ≈ ε·‖M⁻¹‖₂·‖f‖∞, with 10× headroom.
double fd_rounding(const model::Model& m, const Point& p, const plant::Linearization& ad) {
  const double eps = std::numeric_limits<double>::epsilon();
  const model::MatQd M = model::mass_matrix(m, p.x.head<kNq>());
  const double Minv = 1.0 / Eigen::SelfAdjointEigenSolver<model::MatQd>(M).eigenvalues()[0];
  const double fnorm = (M * ad.f.tail<kNq>()).cwiseAbs().maxCoeff();
  return 10.0 * eps * Minv * fnorm;
}

// A by AD against A by central differences, column by column, within the bound below;
// returns the worst error over its tolerance.
double expect_state_columns_match(const Point& p, const plant::Linearization& ad, const plant::Linearization& fd,
                                  double rounding, Scenario sc, int n) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double h_q = std::cbrt(eps), h_qd = 1e-4;
  double worst = 0.0;
  for (int k = 0; k < kNx; ++k) {
    const double h = (k < kNq ? h_q : h_qd) * std::fmax(1.0, std::fabs(p.x[k]));
    const double err = (ad.A.col(k) - fd.A.col(k)).cwiseAbs().maxCoeff();
    const double tol = 1e-8 * ad.A.col(k).cwiseAbs().maxCoeff() + rounding / h;
    EXPECT_LE(err, tol) << name(sc) << " state " << n << " column " << k << " (" << (k < kNq ? "q " : "q̇ ")
                        << model::kCoordNames[k % kNq] << ")\nAD " << ad.A.col(k).transpose() << "\nFD "
                        << fd.A.col(k).transpose();
    worst = std::fmax(worst, err / tol);
  }
  return worst;
}

}  // namespace

// AD against central differences, column by column. The FD error (steps in linearize.cpp):
//  * truncation h²/6·|F‴|: for a body of rotating segments |∂³F/∂φ³| is of the order of
//    |∂F/∂φ| itself (∂³R/∂φ³ = −∂R/∂φ), so ≈ 6e-12 of the column's scale (none in q̇ and u,
//    where F is quadratic and affine); the relative term 1e-8·‖A(:,k)‖∞ has 1000× headroom;
//  * rounding: one evaluation of q̈ (M q̈ = f solved by a backward-stable Cholesky, f a sum of
//    terms up to ‖f‖∞) is good to ≈ ε·‖M⁻¹‖₂·‖f‖∞, and the central difference divides that
//    by h_k; the absolute term allows 10× that.
//   ‖A_ad(:,k) − A_fd(:,k)‖∞ ≤ 1e-8·‖A_ad(:,k)‖∞ + 10·ε·‖M⁻¹‖₂·‖f‖∞ / h_k
// Measured: at most ~5% of this bound in every scenario (column-relative errors ≤ 1e-7 in
// columns whose entries reach 1e7 s⁻² in contact).
TEST(LinearizeAutodiff, MatchesCentralDifferencesInAllContactModes) {
  const model::Model m = model::default_model();
  std::mt19937 rng(2024);
  const double h_u = 1.0;
  for (Scenario sc : {Scenario::kStick, Scenario::kSlide, Scenario::kMixed, Scenario::kAir}) {
    double worst = 0.0;
    for (int n = 0; n < 10; ++n) {
      const Point p = make_point(m, rng, sc);
      plant::Linearization ad, fd;
      plant::linearize(m, p.x, p.cs, p.in, ad);
      plant::linearize_fd(m, p.x, p.cs, p.in, fd);
      EXPECT_LE((ad.f - fd.f).cwiseAbs().maxCoeff(), 1e-12 * ad.f.cwiseAbs().maxCoeff());
      const double rounding = fd_rounding(m, p, ad);  // divided by the step
      worst = std::fmax(worst, expect_state_columns_match(p, ad, fd, rounding, sc, n));
      for (int j = 0; j < model::kNumJoints; ++j) {
        const double err = (ad.B.col(j) - fd.B.col(j)).cwiseAbs().maxCoeff();
        const double tol = 1e-8 * ad.B.col(j).cwiseAbs().maxCoeff() + rounding / h_u;
        EXPECT_LE(err, tol) << name(sc) << " state " << n << " torque " << model::kJointNames[j];
        worst = std::fmax(worst, err / tol);
      }
    }
    RecordProperty(std::string("worst_error_over_tolerance_") + name(sc), std::to_string(worst));
  }
}

// The same check with Riener & Edrich's passive moments on (physics.riener_edrich): their
// exponentials of the joint angles reach the Jacobian through AD as the rest does.
TEST(LinearizeAutodiff, MatchesCentralDifferencesWithRienerEdrichMoments) {
  model::Model m = model::default_model();
  m.riener_edrich = model::HumanPassiveJoints::kAll;
  std::mt19937 rng(2025);
  for (Scenario sc : {Scenario::kStick, Scenario::kAir}) {
    for (int n = 0; n < 5; ++n) {
      const Point p = make_point(m, rng, sc);
      plant::Linearization ad, fd, off;
      plant::linearize(m, p.x, p.cs, p.in, ad);
      plant::linearize_fd(m, p.x, p.cs, p.in, fd);
      model::Model m_off = m;
      m_off.riener_edrich = model::HumanPassiveJoints::kNone;
      plant::linearize(m_off, p.x, p.cs, p.in, off);
      // the moments do show: their stiffness is tens of N m/rad against Table C1's 5–58
      EXPECT_GT((ad.A.leftCols<kNq>() - off.A.leftCols<kNq>()).cwiseAbs().maxCoeff(), 1.0) << name(sc);
      expect_state_columns_match(p, ad, fd, fd_rounding(m, p, ad), sc, n);
    }
  }
}

// The contact columns are really exercised: in stick, q̈ depends on the hip's horizontal
// position through the tangential springs (∂q̈/∂x_hip of order K_gx / m_foot); in flight it
// does not depend on it at all (translation invariance), exactly.
TEST(LinearizeAutodiff, ContactSpringsShowInTheJacobian) {
  const model::Model m = model::default_model();
  std::mt19937 rng(77);
  const Point stick = make_point(m, rng, Scenario::kStick);
  const Point air = make_point(m, rng, Scenario::kAir);
  plant::Linearization a, b;
  plant::linearize(m, stick.x, stick.cs, stick.in, a);
  plant::linearize(m, air.x, air.cs, air.in, b);
  EXPECT_GT(a.A.col(model::kHipX).cwiseAbs().maxCoeff(), 1e3);
  EXPECT_EQ(b.A.col(model::kHipX).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(b.A.col(model::kHipY).cwiseAbs().maxCoeff(), 0.0);  // gravity is uniform
}

// Both exact: AD of mass_and_forces with the solve differentiated in closed form, and AD
// straight through forward_dynamics<T> (its templated Cholesky included). They differ by
// rounding only: 1e-10 of each column's scale.
TEST(LinearizeAutodiff, MatchesAutodiffThroughForwardDynamics) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNx + model::kNumJoints, 1>>;
  const model::Model m = model::default_model();
  std::mt19937 rng(5);
  for (Scenario sc : {Scenario::kStick, Scenario::kMixed, Scenario::kAir}) {
    const Point p = make_point(m, rng, sc);
    model::VecQ<AD> q, qd;
    for (int i = 0; i < kNq; ++i) {
      q[i] = AD(p.x[i], kNx + model::kNumJoints, i);
      qd[i] = AD(p.x[kNq + i], kNx + model::kNumJoints, kNq + i);
    }
    const model::VecQ<AD> qdd = model::forward_dynamics(m, q, qd, p.cs, p.in);
    plant::Linearization lin;
    plant::linearize(m, p.x, p.cs, p.in, lin);
    for (int r = 0; r < kNq; ++r) EXPECT_NEAR(qdd[r].value(), lin.f[kNq + r], 1e-12 * (1.0 + std::fabs(lin.f[kNq + r])));
    for (int k = 0; k < kNx; ++k) {
      const double scale = lin.A.col(k).cwiseAbs().maxCoeff();
      for (int r = 0; r < kNq; ++r)
        EXPECT_NEAR(qdd[r].derivatives()[k], lin.A(kNq + r, k), 1e-10 * scale + 1e-300) << name(sc) << " " << r << "," << k;
    }
  }
}

// The kinematic rows: ∂q̇/∂x = [0 I], ∂q̇/∂u = 0; and B = [0; M⁻¹S] with S the joint map.
TEST(LinearizeStructure, KinematicRowsAndTorqueMap) {
  const model::Model m = model::default_model();
  std::mt19937 rng(9);
  const Point p = make_point(m, rng, Scenario::kMixed);
  plant::Linearization lin;
  plant::linearize(m, p.x, p.cs, p.in, lin);
  Eigen::Matrix<double, kNq, kNx> top = Eigen::Matrix<double, kNq, kNx>::Zero();
  top.rightCols<kNq>().setIdentity();
  EXPECT_EQ((lin.A.topRows<kNq>() - top).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(lin.B.topRows<kNq>().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((lin.f.head<kNq>() - p.x.tail<kNq>()).cwiseAbs().maxCoeff(), 0.0);
  const model::MatQd M = model::mass_matrix(m, p.x.head<kNq>());
  for (int j = 0; j < model::kNumJoints; ++j) {
    const model::VecQd Q = M * lin.B.col(j).tail<kNq>();  // = S e_j
    model::VecQd S = model::VecQd::Zero();
    S[model::angle_coord(model::kJointDistal[j])] = 1.0;
    S[model::angle_coord(model::kJointProximal[j])] = -1.0;
    EXPECT_LE((Q - S).cwiseAbs().maxCoeff(), 1e-12) << model::kJointNames[j];
  }
}

// A passive joint takes no torque: its column of B is exactly zero, in AD and in FD, and the
// other columns are unchanged.
TEST(LinearizeStructure, PassiveJointHasZeroInputColumn) {
  model::Model m = model::default_model();
  std::mt19937 rng(13);
  const Point p = make_point(m, rng, Scenario::kStick);
  plant::Linearization before;
  plant::linearize(m, p.x, p.cs, p.in, before);
  m.joints[model::kKneeL].actuated = false;
  m.joints[model::kAnkleR].actuated = false;
  plant::Linearization ad, fd;
  plant::linearize(m, p.x, p.cs, p.in, ad);
  plant::linearize_fd(m, p.x, p.cs, p.in, fd);
  for (int j = 0; j < model::kNumJoints; ++j) {
    if (j == model::kKneeL || j == model::kAnkleR) {
      EXPECT_EQ(ad.B.col(j).cwiseAbs().maxCoeff(), 0.0) << model::kJointNames[j];
      EXPECT_EQ(fd.B.col(j).cwiseAbs().maxCoeff(), 0.0) << model::kJointNames[j];
    } else {
      EXPECT_EQ((ad.B.col(j) - before.B.col(j)).cwiseAbs().maxCoeff(), 0.0) << model::kJointNames[j];
    }
  }
  // the torques the two joints were given (non-zero) no longer act: q̈ changes
  EXPECT_GT((ad.f - before.f).cwiseAbs().maxCoeff(), 0.0);
}

// Symplectic structure. The Lagrangian flow preserves ω = dq ∧ dp with p = M(q) q̇; written
// in x = (q, q̇) the form is W(x) = [C − Cᵀ, M; −M, 0] with C = ∂(M q̇)/∂q, and its
// preservation by the linearized flow is AᵀW + WA + Ẇ = 0. At rest (q̇ = 0, no damping,
// no contact) C = 0, Ṁ = 0, A = [0 I; A₂₁ 0], Ċ = D with D(:, k) = (∂M/∂q_k) q̈, and the
// condition reduces to: M A₂₁ + D is symmetric (it is −∂²V/∂q²). Checked on random postures
// with gravity and springs (not in equilibrium: q̈ ≠ 0, so D matters), with D by central
// differences of model::mass_matrix (h = 1e-6: M is smooth trig, error ~h²·‖M‖ + ε‖M‖/h
// ≈ 1e-10·‖q̈‖). Also ∂q̈/∂q̇ = 0 at rest (centripetal terms are quadratic in q̇).
TEST(LinearizeStructure, SymplecticAtRestWithoutDissipation) {
  model::Model m = model::default_model();
  m.contact.enabled = false;
  m.joint_damping = false;
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> ang(-60.0 * kDeg, 60.0 * kDeg);
  for (int n = 0; n < 10; ++n) {
    model::VecQd q = model::standing_posture(m, 0.5);
    for (int i = model::kPhiTrunk; i < kNq; ++i) q[i] = ang(rng);
    XVec x;
    x << q, model::VecQd::Zero();
    model::PlantInput in;
    for (double& u : in.torque_Nm) u = 20.0 * ang(rng);
    plant::Linearization lin;
    plant::linearize(m, x, model::ContactState{}, in, lin);
    const model::VecQd qdd = lin.f.tail<kNq>();
    model::MatQd D;
    const double h = 1e-6;
    for (int k = 0; k < kNq; ++k) {
      model::VecQd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      D.col(k) = (model::mass_matrix(m, qp) - model::mass_matrix(m, qm)) * qdd / (2.0 * h);
    }
    const model::MatQd M = model::mass_matrix(m, q);
    const model::MatQd H = M * lin.A.bottomLeftCorner(kNq, kNq) + D;
    const double scale = H.cwiseAbs().maxCoeff();
    EXPECT_LE((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-7 * scale) << "posture " << n << "\n" << H;
    EXPECT_LE(lin.A.bottomRightCorner(kNq, kNq).cwiseAbs().maxCoeff(), 1e-12) << "posture " << n;
    // and without D the check would fail: the test sees a missing (∂M/∂q) q̈ term
    const model::MatQd H0 = M * lin.A.bottomLeftCorner(kNq, kNq);
    EXPECT_GT((H0 - H0.transpose()).cwiseAbs().maxCoeff(), 1e-3 * scale) << "posture " << n;
  }
}

// ---- no heap allocation ----------------------------------------------------------------------
// The test binary already replaces the global operator new and malloc (tests/control/
// test_qp.cpp counts allocations for the QP solver); a second replacement would not link.
// So allocations are detected without replacing anything: a freshly started thread has no
// malloc thread cache yet, and the first malloc of a thread (operator new and Eigen's heap
// both go through malloc) allocates that cache for good, which shows in glibc's mallinfo2()
// in-use byte count even when the caller frees everything. The probe is checked to see a
// single small allocation.
namespace {
#if defined(__GLIBC__) && (__GLIBC__ > 2 || (__GLIBC__ == 2 && __GLIBC_MINOR__ >= 33))
template <typename F>
long heap_bytes_in_fresh_thread(F&& f) {
  long delta = 0;
  std::thread t([&] {
    const std::size_t before = mallinfo2().uordblks;
    f();
    const std::size_t after = mallinfo2().uordblks;
    delta = static_cast<long>(after) - static_cast<long>(before);
  });
  t.join();
  return delta;
}
constexpr bool kHaveProbe = true;
#else
template <typename F>
long heap_bytes_in_fresh_thread(F&&) { return 0; }
constexpr bool kHaveProbe = false;
#endif
}  // namespace

// AddressSanitizer (GCC: __SANITIZE_ADDRESS__, clang: __has_feature) replaces malloc with its
// own allocator, which glibc's mallinfo2() does not see: the probe would read 0 bytes.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAsan = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAsan = true;
#else
constexpr bool kUnderAsan = false;
#endif
#else
constexpr bool kUnderAsan = false;
#endif

TEST(LinearizeAutodiff, DoesNotAllocate) {
  if (!kHaveProbe) GTEST_SKIP() << "allocation probe needs glibc ≥ 2.33";
  if (kUnderAsan) GTEST_SKIP() << "under AddressSanitizer: mallinfo2() does not see ASan's allocator";
  const model::Model m = model::default_model();
  std::mt19937 rng(1);
  const Point p = make_point(m, rng, Scenario::kMixed);
  plant::Linearization lin;
  // the least of three tries, so that a stray allocation by another thread cannot fail the
  // test (an allocation inside linearize shows in every try)
  auto least = [](auto&& f) {
    long b = heap_bytes_in_fresh_thread(f);
    for (int i = 0; i < 2; ++i) b = std::min(b, heap_bytes_in_fresh_thread(f));
    return b;
  };
  // the probe sees one small allocation (a volatile pointer keeps it from being elided)
  const long probe = least([] {
    int* volatile v = new int(3);
    delete v;
  });
  EXPECT_GT(probe, 0) << "the probe cannot see allocations on this platform";
  const long bytes = least([&] {
    for (int i = 0; i < 10; ++i) plant::linearize(m, p.x, p.cs, p.in, lin);
  });
  EXPECT_EQ(bytes, 0) << "plant::linearize allocated on the heap";
}
