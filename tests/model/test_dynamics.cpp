// Tests of the equations of motion (model/dynamics.hpp) by invariants and by an independent
// formulation, and of the contact (contact.hpp) and joint (joints.hpp) force laws.
//
//   * M(q): symmetric, positive definite, ½q̇ᵀMq̇ = kinetic energy summed segment by segment.
//   * An independent Lagrangian L = T − V written here from scratch with sin/cos (no
//     model::point_jacobian), its equations of motion obtained by central finite differences,
//     d/dt ∂L/∂q̇ − ∂L/∂q = Q, compared with model::forward_dynamics.
//   * Contact forces enter through the contact points (virtual work against the written-out
//     kinematics), and the whole right-hand side with contact matches the reference too.
//   * Linear momentum: its rate is Σ external forces (zero without gravity and contact).
//   * Energy conservation of the conservative system, integrated by RK4 written here, with the
//     drift's h⁴ convergence checked.
//   * Contact and joint force laws at hand-picked points.
//
// Random states use fixed seeds: angles uniform within ±60°, angular rates within ±3 rad/s,
// hip velocity within ±1 m/s.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

#include "model/dynamics.hpp"

using namespace biped;
using model::kNq;
using model::MatQd;
using model::VecQd;

namespace {

constexpr double kDeg = M_PI / 180.0;

struct RandomState {
  VecQd q, qd;
  model::PlantInput in;
};

RandomState random_state(std::mt19937& rng, double torque_Nm = 0.0) {
  std::uniform_real_distribution<double> ang(-60.0 * kDeg, 60.0 * kDeg), rate(-3.0, 3.0),
      vel(-1.0, 1.0), pos(-1.0, 1.0), height(0.5, 1.5), tau(-torque_Nm, torque_Nm);
  RandomState s;
  s.q[model::kHipX] = pos(rng);
  s.q[model::kHipY] = height(rng);
  s.qd[model::kHipX] = vel(rng);
  s.qd[model::kHipY] = vel(rng);
  for (int i = model::kPhiTrunk; i < kNq; ++i) {
    s.q[i] = ang(rng);
    s.qd[i] = rate(rng);
  }
  for (double& u : s.in.torque_Nm) u = torque_Nm > 0.0 ? tau(rng) : 0.0;
  return s;
}

// Gravity and joint springs only: no contact, joint damping or stops.
model::Model conservative_model() {
  model::Model m = model::default_model();
  m.contact.enabled = false;
  m.joint_damping = false;
  m.joint_stops = false;
  return m;
}

double max_abs(const MatQd& a) { return a.cwiseAbs().maxCoeff(); }

// ---- an independent Lagrangian ---------------------------------------------------------------
// Written from the conventions of types.hpp and body.hpp only: absolute angles from the
// vertical, counter-clockwise positive; a vector r fixed in a segment at angle φ is, in the
// world, R(φ) r = (r_x cos φ − r_y sin φ, r_x sin φ + r_y cos φ), with rate
// φ̇ (−r_x sin φ − r_y cos φ, r_x cos φ − r_y sin φ); a leg segment of length L hangs from
// its proximal joint to its distal joint at L (sin φ, −cos φ).
struct RefPoint {
  double x, y, vx, vy;
};

RefPoint offset(const RefPoint& base, double phi, double phid, double rx, double ry) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {base.x + rx * c - ry * s, base.y + rx * s + ry * c,
          base.vx + phid * (-rx * s - ry * c), base.vy + phid * (rx * c - ry * s)};
}

RefPoint hang(const RefPoint& base, double phi, double phid, double length) {
  return {base.x + length * std::sin(phi), base.y - length * std::cos(phi),
          base.vx + length * std::cos(phi) * phid, base.vy + length * std::sin(phi) * phid};
}

// Centres of mass of the seven segments, in the order trunk, thigh_r, shank_r, foot_r,
// thigh_l, shank_l, foot_l.
std::array<RefPoint, 7> ref_coms(const model::BodyParams& b, const VecQd& q, const VecQd& qd) {
  std::array<RefPoint, 7> com{};
  const RefPoint hip{q[0], q[1], qd[0], qd[1]};
  const auto& tr = b.segment[0];
  com[0] = offset(hip, q[2], qd[2], tr.com_local_m.x, tr.com_local_m.y);
  for (int side = 0; side < 2; ++side) {
    const int th = 1 + 3 * side, sh = th + 1, ft = th + 2;  // segment index = coordinate − 2
    const RefPoint knee = hang(hip, q[2 + th], qd[2 + th], b.segment[th].length_m);
    const RefPoint ankle = hang(knee, q[2 + sh], qd[2 + sh], b.segment[sh].length_m);
    com[th] = offset(hip, q[2 + th], qd[2 + th], b.segment[th].com_local_m.x, b.segment[th].com_local_m.y);
    com[sh] = offset(knee, q[2 + sh], qd[2 + sh], b.segment[sh].com_local_m.x, b.segment[sh].com_local_m.y);
    com[ft] = offset(ankle, q[2 + ft], qd[2 + ft], b.segment[ft].com_local_m.x, b.segment[ft].com_local_m.y);
  }
  return com;
}

// Joint angles written out: θ = φ_distal − φ_proximal for right hip, knee, ankle, then left.
std::array<double, 6> ref_joint_angles(const VecQd& q) {
  return {q[3] - q[2], q[4] - q[3], q[5] - q[4], q[6] - q[2], q[7] - q[6], q[8] - q[7]};
}

double ref_kinetic(const model::Model& m, const VecQd& q, const VecQd& qd) {
  const auto com = ref_coms(m.body, q, qd);
  double t = 0.0;
  for (int i = 0; i < 7; ++i) {
    const auto& sp = m.body.segment[i];
    t += 0.5 * sp.mass_kg * (com[i].vx * com[i].vx + com[i].vy * com[i].vy) +
         0.5 * sp.inertia_kgm2 * qd[2 + i] * qd[2 + i];
  }
  return t;
}

double ref_potential(const model::Model& m, const VecQd& q) {
  const auto com = ref_coms(m.body, q, VecQd::Zero());
  double v = 0.0;
  for (int i = 0; i < 7; ++i) v += m.body.segment[i].mass_kg * m.gravity_m_per_s2 * com[i].y;
  const auto th = ref_joint_angles(q);
  for (int j = 0; j < 6; ++j) {
    const auto& jp = m.joints[j];
    v += 0.5 * jp.passive.stiffness_Nm_per_rad * (th[j] - jp.neutral_rad) * (th[j] - jp.neutral_rad);
  }
  return v;
}

double ref_lagrangian(const model::Model& m, const VecQd& q, const VecQd& qd) {
  return ref_kinetic(m, q, qd) - ref_potential(m, q);
}

// Contact points (heel, ball of each foot) from the same written-out kinematics: the ankle
// plus R(φ_foot) r. With q̇ := δq the "velocity" is the virtual displacement J δq.
std::array<RefPoint, 4> ref_contact_points(const model::BodyParams& b, const VecQd& q, const VecQd& qd) {
  std::array<RefPoint, 4> pts{};
  const RefPoint hip{q[0], q[1], qd[0], qd[1]};
  for (int side = 0; side < 2; ++side) {
    const int th = 1 + 3 * side, sh = th + 1, ft = th + 2;
    const RefPoint knee = hang(hip, q[2 + th], qd[2 + th], b.segment[th].length_m);
    const RefPoint ankle = hang(knee, q[2 + sh], qd[2 + sh], b.segment[sh].length_m);
    pts[2 * side] = offset(ankle, q[2 + ft], qd[2 + ft], b.foot.heel_local_m.x, b.foot.heel_local_m.y);
    pts[2 * side + 1] = offset(ankle, q[2 + ft], qd[2 + ft], b.foot.ball_local_m.x, b.foot.ball_local_m.y);
  }
  return pts;
}

// Generalized force of the contact forces F_c by virtual work: Q_k = Σ_c F_c·∂p_c/∂q_k, with
// ∂p_c/∂q_k the reference velocity of p_c for q̇ = e_k (exact, no differencing).
VecQd ref_contact_force(const model::BodyParams& b, const VecQd& q,
                        const std::array<model::ContactForce<double>, 4>& F) {
  VecQd Q;
  for (int k = 0; k < kNq; ++k) {
    const auto pts = ref_contact_points(b, q, VecQd::Unit(k));
    Q[k] = 0.0;
    for (int c = 0; c < 4; ++c) Q[k] += F[c].fx * pts[c].vx + F[c].fy * pts[c].vy;
  }
  return Q;
}

// Generalized force of joint torques by virtual work: Q·δq = Σ_j u_j δθ_j for every δq, so
// Q_k = Σ_j u_j ∂θ_j/∂q_k (θ is linear in q: the central difference is exact).
VecQd ref_torque_force(const std::array<double, 6>& u) {
  VecQd Q = VecQd::Zero();
  for (int k = 0; k < kNq; ++k) {
    VecQd qp = VecQd::Zero(), qm = VecQd::Zero();
    qp[k] = 0.5;
    qm[k] = -0.5;
    const auto tp = ref_joint_angles(qp), tm = ref_joint_angles(qm);
    for (int j = 0; j < 6; ++j) Q[k] += u[j] * (tp[j] - tm[j]);
  }
  return Q;
}

// Steps of the finite differences (each justified where it is used).
constexpr double kStepRate = 1.0;  // in q̇ (m/s, rad/s)
constexpr double kStepTime = 1e-5;  // s, along the flow q → q ± s q̇
constexpr double kStepCoord = 1e-5;  // in q (m, rad)

// ∂²L/∂q̇² = ∂²T/∂q̇²: T is exactly quadratic in q̇, so this four-point central difference has
// no truncation error at any step; with h = 1 its rounding error is a few ε·T ≈ 1e-13.
MatQd ref_mass_matrix(const model::Model& m, const VecQd& q, const VecQd& qd) {
  const double h = kStepRate;
  MatQd M;
  for (int i = 0; i < kNq; ++i) {
    for (int j = 0; j < kNq; ++j) {
      auto T = [&](double si, double sj) {
        VecQd v = qd;
        v[i] += si * h;
        v[j] += sj * h;
        return ref_kinetic(m, q, v);
      };
      M(i, j) = (T(1, 1) - T(1, -1) - T(-1, 1) + T(-1, -1)) / (4.0 * h * h);
    }
  }
  return M;
}

// p = ∂L/∂q̇ = ∂T/∂q̇: exact central difference of a quadratic (rounding ε·T/h ≈ 1e-13).
VecQd ref_momentum(const model::Model& m, const VecQd& q, const VecQd& qd) {
  VecQd p;
  for (int i = 0; i < kNq; ++i) {
    VecQd vp = qd, vm = qd;
    vp[i] += kStepRate;
    vm[i] -= kStepRate;
    p[i] = (ref_kinetic(m, q, vp) - ref_kinetic(m, q, vm)) / (2.0 * kStepRate);
  }
  return p;
}

// The right-hand side of M q̈ = Q + ∂L/∂q − (∂p/∂q) q̇, from d/dt ∂L/∂q̇ − ∂L/∂q = Q with
// d/dt p = M q̈ + (∂p/∂q) q̇.
//  * (∂p/∂q) q̇ is the derivative of p along the flow, a central difference in time with
//    s = 1e-5 s: truncation s²/6·|d³p/dt³| ≈ 1e-11·|p|·|ω|³ ≈ 1e-8, rounding of p (1e-13)
//    over 2s ≈ 1e-8.
//  * ∂L/∂q: central differences with h = 1e-5 (m, rad): truncation h²/6·|L'''| ≈ 2e-8 for
//    |L'''| ~ 1e3, rounding ε·|L|/h ≈ 2e-8 for |L| ~ 1e3 J.
// So the right-hand side is good to about 1e-7 N (N m) against entries of 1e2–1e3.
VecQd ref_generalized_rhs(const model::Model& m, const VecQd& q, const VecQd& qd,
                          const std::array<double, 6>& u) {
  const VecQd flow = (ref_momentum(m, q + kStepTime * qd, qd) - ref_momentum(m, q - kStepTime * qd, qd)) /
                     (2.0 * kStepTime);
  VecQd dLdq;
  for (int k = 0; k < kNq; ++k) {
    VecQd qp = q, qm = q;
    qp[k] += kStepCoord;
    qm[k] -= kStepCoord;
    dLdq[k] = (ref_lagrangian(m, qp, qd) - ref_lagrangian(m, qm, qd)) / (qp[k] - qm[k]);
  }
  return ref_torque_force(u) + dLdq - flow;
}

}  // namespace

// ---- mass matrix ------------------------------------------------------------------------------

TEST(DynamicsMassMatrix, SymmetricPositiveDefiniteAndGivesKineticEnergy) {
  const model::Model m = model::default_model();
  std::mt19937 rng(20240601);
  double min_eig = 1e300, max_eig = 0.0;
  for (int n = 0; n < 100; ++n) {
    const RandomState s = random_state(rng);
    const MatQd M = model::mass_matrix(m, s.q);
    EXPECT_LE(max_abs(M - M.transpose()), 1e-14 * max_abs(M)) << "state " << n;
    const Eigen::SelfAdjointEigenSolver<MatQd> eig(M);
    ASSERT_EQ(eig.info(), Eigen::Success);
    EXPECT_GT(eig.eigenvalues()[0], 0.0) << "state " << n;
    min_eig = std::fmin(min_eig, eig.eigenvalues()[0]);
    max_eig = std::fmax(max_eig, eig.eigenvalues()[kNq - 1]);
    // ½ q̇ᵀ M q̇ against Σ ½ m|v|² + ½ I φ̇² (both sums of O(10) positive terms: 1e-12 is
    // ~100 ε of rounding headroom)
    const double t_m = 0.5 * s.qd.dot(M * s.qd);
    const double t_s = model::kinetic_energy_segments(m, s.q, s.qd);
    EXPECT_NEAR(t_m, t_s, 1e-12 * t_s) << "state " << n;
  }
  // the spread of M's spectrum (a physical sanity check: the smallest mode is a foot's
  // rotation, ~1e-2 kg m², the largest the body's translation, ~1e2 kg)
  EXPECT_GT(min_eig, 1e-3);
  EXPECT_LT(max_eig, 1e3);
}

// The test's own Lagrangian gives the same M: its four-point difference is exact for the
// quadratic T up to rounding (~1e-13 on entries up to 80 kg).
TEST(DynamicsLagrangian, MassMatrixMatchesIndependentKineticEnergy) {
  const model::Model m = model::default_model();
  std::mt19937 rng(7);
  for (int n = 0; n < 20; ++n) {
    const RandomState s = random_state(rng);
    const MatQd M = model::mass_matrix(m, s.q);
    const MatQd M_ref = ref_mass_matrix(m, s.q, s.qd);
    EXPECT_LE(max_abs(M_ref - M), 1e-12 * max_abs(M)) << "state " << n << "\nM_ref − M =\n" << M_ref - M;
    // the two kinetic energies agree directly as well
    EXPECT_NEAR(ref_kinetic(m, s.q, s.qd), model::kinetic_energy_segments(m, s.q, s.qd),
                1e-12 * ref_kinetic(m, s.q, s.qd));
    // and the potential energies (gravity + springs; the reference has no stops, so they
    // are switched off in the model too)
    model::Model m_nostops = m;
    m_nostops.joint_stops = false;
    EXPECT_NEAR(ref_potential(m_nostops, s.q), model::potential_energy(m_nostops, s.q, s.in),
                1e-12 * (1.0 + std::fabs(ref_potential(m_nostops, s.q))));
  }
}

// A joint torque u_j enters as +u_j on φ_distal and −u_j on φ_proximal: check the model's
// generalized force of each torque (f(u) − f(0)) by virtual work, Q·δq = u_j δθ_j for random
// virtual displacements δq, with θ_j written out in this test.
TEST(DynamicsLagrangian, JointTorqueDoesVirtualWorkOnItsJointAngle) {
  const model::Model m = conservative_model();
  std::mt19937 rng(11);
  std::normal_distribution<double> N(0.0, 1.0);
  const RandomState s = random_state(rng);
  MatQd M;
  VecQd f0, f1;
  model::mass_and_forces(m, s.q, s.qd, model::ContactState{}, model::PlantInput{}, M, f0);
  for (int j = 0; j < model::kNumJoints; ++j) {
    model::PlantInput in;
    const double u = 37.5;  // N m
    in.torque_Nm[j] = u;
    model::mass_and_forces(m, s.q, s.qd, model::ContactState{}, in, M, f1);
    const VecQd Q = f1 - f0;
    EXPECT_NEAR(Q[model::angle_coord(model::kJointDistal[j])], u, 1e-12 * u) << model::kJointNames[j];
    EXPECT_NEAR(Q[model::angle_coord(model::kJointProximal[j])], -u, 1e-12 * u) << model::kJointNames[j];
    for (int trial = 0; trial < 5; ++trial) {
      VecQd dq;
      for (int k = 0; k < kNq; ++k) dq[k] = N(rng);
      const auto th1 = ref_joint_angles(s.q + dq), th0 = ref_joint_angles(s.q);
      EXPECT_NEAR(Q.dot(dq), u * (th1[j] - th0[j]), 1e-11 * u * dq.norm()) << model::kJointNames[j];
    }
  }
  // the test's own virtual-work force agrees with the model's for all torques together
  model::PlantInput in;
  std::uniform_real_distribution<double> U(-50.0, 50.0);
  for (double& u : in.torque_Nm) u = U(rng);
  model::mass_and_forces(m, s.q, s.qd, model::ContactState{}, in, M, f1);
  EXPECT_LE((f1 - f0 - ref_torque_force(in.torque_Nm)).cwiseAbs().maxCoeff(), 1e-11 * 50.0);
}

// forward_dynamics against the equations of motion of the independent Lagrangian, with
// gravity, joint springs (at non-zero rest angles) and joint torques; contact, damping and
// stops off. The reference right-hand side is good to ~1e-7 N (see ref_generalized_rhs);
// the comparison is made both in force space (M q̈_model against it: tolerance 1e-6 N, 10×
// the estimate; measured ~1e-8 N) and in q̈, where the error is amplified by at most
// ‖M⁻¹‖ = 1/λ_min(M) ≈ 70 kg⁻¹ (tolerance 1e-6 N · 1/λ_min; measured ~3e-7 against q̈ of
// 1e3–1e4).
TEST(DynamicsLagrangian, ForwardDynamicsMatchesFiniteDifferencedLagrangian) {
  model::Model m = conservative_model();
  const std::array<double, 6> neutral = {0.1, -0.2, 0.05, -0.15, -0.3, 0.1};
  for (int j = 0; j < 6; ++j) m.joints[j].neutral_rad = neutral[j];
  std::mt19937 rng(42);
  double worst_force = 0.0, worst_acc = 0.0;
  for (int n = 0; n < 25; ++n) {
    const RandomState s = random_state(rng, 50.0);
    const VecQd qdd = model::forward_dynamics(m, s.q, s.qd, model::ContactState{}, s.in);
    const MatQd M_ref = ref_mass_matrix(m, s.q, s.qd);
    const VecQd rhs_ref = ref_generalized_rhs(m, s.q, s.qd, s.in.torque_Nm);
    const double force_err = (M_ref * qdd - rhs_ref).cwiseAbs().maxCoeff();
    EXPECT_LE(force_err, 1e-6) << "state " << n;
    const VecQd qdd_ref = M_ref.llt().solve(rhs_ref);
    const double lmin = Eigen::SelfAdjointEigenSolver<MatQd>(M_ref).eigenvalues()[0];
    const double acc_err = (qdd_ref - qdd).cwiseAbs().maxCoeff();
    EXPECT_LE(acc_err, 1e-6 / lmin) << "state " << n << "\nq̈_model " << qdd.transpose()
                                    << "\nq̈_ref   " << qdd_ref.transpose();
    worst_force = std::fmax(worst_force, force_err);
    worst_acc = std::fmax(worst_acc, acc_err / (1.0 + qdd.cwiseAbs().maxCoeff()));
  }
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << worst_force << " N, relative q̈ " << worst_acc;
  RecordProperty("worst_residual", os.str());
}

// The reference can fail for the right reason: a wrong sign of one torque's reaction in the
// model would be seen. (Flip the reference instead, by feeding it the negated torque.)
TEST(DynamicsLagrangian, ReferenceDetectsAWrongTorqueSign) {
  const model::Model m = conservative_model();
  std::mt19937 rng(5);
  const RandomState s = random_state(rng, 50.0);
  const VecQd qdd = model::forward_dynamics(m, s.q, s.qd, model::ContactState{}, s.in);
  auto u = s.in.torque_Nm;
  u[model::kKneeL] = -u[model::kKneeL];
  const VecQd rhs_wrong = ref_generalized_rhs(m, s.q, s.qd, u);
  EXPECT_GT((ref_mass_matrix(m, s.q, s.qd) * qdd - rhs_wrong).cwiseAbs().maxCoeff(), 1.0);
}

namespace {
// A state with the feet ~2 cm below level ground (walking-like angles, slow motion) and the
// four points in stick (anchors a few mm off) or slide, cycling through the modes with n.
RandomState contact_state(const model::Model& m, std::mt19937& rng, int n, model::ContactState& cs) {
  std::uniform_real_distribution<double> off(-0.01, 0.01);
  RandomState s = random_state(rng, 50.0);
  for (int i = model::kPhiTrunk; i < kNq; ++i) s.q[i] *= 0.3;
  s.q[model::kHipY] = model::standing_posture(m, -0.02)[model::kHipY];
  s.qd *= 0.1;
  for (int c = 0; c < model::kNumContacts; ++c) {
    const Eigen::Vector2d p = model::contact_point_position(m, s.q, c);
    cs.mode[c] = static_cast<model::ContactMode>(1 + (n + c) % 3);  // stick, slide fwd, slide back
    cs.anchor_x[c] = p.x() + off(rng);
    cs.anchor_y[c] = p.y();
  }
  return s;
}
}  // namespace

// The contact points where the model puts them, and their forces entering as J_cᵀ F: the
// model's generalized contact force (f with contact minus f with all points in the air) does
// the virtual work Σ F_c·δp_c, with δp_c from the written-out kinematics. Both are exact
// up to rounding of sums of forces of ~1e4 N: tolerance 1e-10 of Σ|F|.
TEST(DynamicsContact, ForcesEnterThroughTheContactPointsByVirtualWork) {
  const model::Model m = model::default_model();
  std::mt19937 rng(17);
  for (int n = 0; n < 20; ++n) {
    model::ContactState cs;
    const RandomState s = contact_state(m, rng, n, cs);
    const auto pts = ref_contact_points(m.body, s.q, s.qd);
    for (int c = 0; c < model::kNumContacts; ++c) {
      const Eigen::Vector2d p = model::contact_point_position(m, s.q, c);
      const Eigen::Vector2d v = model::contact_point_velocity(m, s.q, s.qd, c);
      EXPECT_NEAR(p.x(), pts[c].x, 1e-14);
      EXPECT_NEAR(p.y(), pts[c].y, 1e-14);
      EXPECT_NEAR(v.x(), pts[c].vx, 1e-14);
      EXPECT_NEAR(v.y(), pts[c].vy, 1e-14);
    }
    model::DynamicsTerms<double> terms;
    MatQd M;
    VecQd f_contact, f_air;
    model::mass_and_forces(m, s.q, s.qd, cs, s.in, M, f_contact, &terms);
    model::mass_and_forces(m, s.q, s.qd, model::ContactState{}, s.in, M, f_air);
    double total = 0.0;
    for (const auto& cf : terms.contact) total += std::fabs(cf.fx) + std::fabs(cf.fy);
    EXPECT_GT(total, 1e3);  // the springs act
    EXPECT_LE((f_contact - f_air - ref_contact_force(m.body, s.q, terms.contact)).cwiseAbs().maxCoeff(),
              1e-10 * total)
        << "state " << n;
  }
}

// The whole right-hand side with contact: the Lagrangian reference plus the contact forces'
// virtual work (forces as the model reports them; the force law itself is tested below).
// Tolerances as in the contact-free comparison.
TEST(DynamicsLagrangian, ForwardDynamicsWithContactMatchesLagrangianPlusContactForces) {
  model::Model m = conservative_model();
  m.contact.enabled = true;
  std::mt19937 rng(23);
  for (int n = 0; n < 15; ++n) {
    model::ContactState cs;
    const RandomState s = contact_state(m, rng, n, cs);
    model::DynamicsTerms<double> terms;
    const VecQd qdd = model::forward_dynamics(m, s.q, s.qd, cs, s.in, &terms);
    const MatQd M_ref = ref_mass_matrix(m, s.q, s.qd);
    const VecQd rhs_ref =
        ref_generalized_rhs(m, s.q, s.qd, s.in.torque_Nm) + ref_contact_force(m.body, s.q, terms.contact);
    EXPECT_LE((M_ref * qdd - rhs_ref).cwiseAbs().maxCoeff(), 1e-6) << "state " << n;
    const double lmin = Eigen::SelfAdjointEigenSolver<MatQd>(M_ref).eigenvalues()[0];
    EXPECT_LE((M_ref.llt().solve(rhs_ref) - qdd).cwiseAbs().maxCoeff(), 1e-6 / lmin) << "state " << n;
  }
}

// At rest with relaxed springs, in free fall: every point falls with g, so q̈ = (0, −g, 0…).
TEST(DynamicsFreeFall, BodyAtRestFallsWithGravity) {
  const model::Model m = conservative_model();
  VecQd q = model::standing_posture(m, 0.5);
  q[model::kPhiTrunk] = 0.3;  // all joint angles stay zero: the whole body leans rigidly
  for (int i = model::kPhiThighR; i < kNq; ++i) q[i] = 0.3;
  const VecQd qdd = model::forward_dynamics(m, q, VecQd::Zero().eval(), model::ContactState{}, model::PlantInput{});
  VecQd expected = VecQd::Zero();
  expected[model::kHipY] = -m.gravity_m_per_s2;
  EXPECT_LE((qdd - expected).cwiseAbs().maxCoeff(), 1e-12) << qdd.transpose();
}

// ---- linear momentum -------------------------------------------------------------------------

namespace {
// d/dt Σ m v_com = Σ m (J q̈ + J̇ q̇), from the model's point Jacobians and a given q̈.
Eigen::Vector2d momentum_rate(const model::Model& m, const VecQd& q, const VecQd& qd, const VecQd& qdd,
                              double* scale) {
  const auto k = model::kinematics(m.body, q);
  Eigen::Vector2d rate = Eigen::Vector2d::Zero();
  *scale = 0.0;
  for (int i = 0; i < model::kNumSegments; ++i) {
    const auto& sp = m.body.segment[i];
    const auto pj = model::point_jacobian(m.body, k, qd, i, sp.com_local_m);
    Eigen::Vector2d a(qdd[model::kHipX], qdd[model::kHipY]);
    for (int c = 0; c < pj.n; ++c) a += pj.dp[c] * qdd[pj.col[c]];
    a += pj.bias;
    rate += sp.mass_kg * a;
    *scale += sp.mass_kg * a.norm();
  }
  return rate;
}
}  // namespace

// Without gravity and contact every force is internal (joint springs, dampers, stops and
// torques all act in action–reaction pairs), so the momentum rate vanishes. It equals the
// hip rows of the residual M q̈ − f, which a backward-stable Cholesky solve leaves at
// O(ε·‖M‖·‖q̈‖): tolerance 1e-12 relative to Σ m|a| (~100 ε).
TEST(DynamicsMomentum, RateIsZeroWithoutGravityAndTotalWeightWithIt) {
  for (const bool dissipative : {false, true}) {
    model::Model m = conservative_model();
    m.joint_damping = dissipative;
    m.joint_stops = dissipative;
    std::mt19937 rng(99);
    for (int n = 0; n < 50; ++n) {
      const RandomState s = random_state(rng, 100.0);
      double scale = 0.0;
      m.gravity_m_per_s2 = 0.0;
      VecQd qdd = model::forward_dynamics(m, s.q, s.qd, model::ContactState{}, s.in);
      const Eigen::Vector2d r0 = momentum_rate(m, s.q, s.qd, qdd, &scale);
      EXPECT_LE(r0.norm(), 1e-12 * scale) << "state " << n << " rate " << r0.transpose();
      m.gravity_m_per_s2 = 9.81;
      qdd = model::forward_dynamics(m, s.q, s.qd, model::ContactState{}, s.in);
      const Eigen::Vector2d r1 = momentum_rate(m, s.q, s.qd, qdd, &scale);
      const double W = m.body.total_mass_kg() * 9.81;
      EXPECT_LE(std::fabs(r1.x()), 1e-12 * (scale + W)) << "state " << n;
      EXPECT_NEAR(r1.y(), -W, 1e-12 * (scale + W)) << "state " << n;
    }
  }
}

// With contact the momentum rate is the weight plus the sum of the contact forces that the
// model reports (a check of the contact points' Jacobians J_cᵀ F). Feet below the ground,
// points in stick (anchors off their positions) and slide.
TEST(DynamicsMomentum, RateEqualsWeightPlusContactForces) {
  const model::Model m = model::default_model();
  std::mt19937 rng(3);
  for (int n = 0; n < 20; ++n) {
    model::ContactState cs;
    const RandomState s = contact_state(m, rng, n, cs);
    model::DynamicsTerms<double> terms;
    const VecQd qdd = model::forward_dynamics(m, s.q, s.qd, cs, s.in, &terms);
    double scale = 0.0;
    const Eigen::Vector2d rate = momentum_rate(m, s.q, s.qd, qdd, &scale);
    Eigen::Vector2d external(0.0, -m.body.total_mass_kg() * m.gravity_m_per_s2);
    for (const auto& cf : terms.contact) external += Eigen::Vector2d(cf.fx, cf.fy);
    EXPECT_LE((rate - external).norm(), 1e-12 * (scale + external.norm())) << "state " << n;
  }
}

// ---- energy -----------------------------------------------------------------------------------

namespace {
using X = Eigen::Matrix<double, 2 * kNq, 1>;

X rhs(const model::Model& m, const X& x) {
  X dx;
  dx.head<kNq>() = x.tail<kNq>();
  dx.tail<kNq>() = model::forward_dynamics(m, VecQd(x.head<kNq>()), VecQd(x.tail<kNq>()),
                                           model::ContactState{}, model::PlantInput{});
  return dx;
}

double energy(const model::Model& m, const X& x) {
  return model::kinetic_energy_segments(m, x.head<kNq>(), x.tail<kNq>()) +
         model::potential_energy(m, x.head<kNq>(), model::PlantInput{});
}

// Classical RK4 over `duration` with step h; returns max |E(t) − E(0)|.
double rk4_energy_drift(const model::Model& m, X x, double h, double duration) {
  const double e0 = energy(m, x);
  double drift = 0.0;
  const int steps = static_cast<int>(std::lround(duration / h));
  for (int k = 0; k < steps; ++k) {
    const X k1 = rhs(m, x);
    const X k2 = rhs(m, x + 0.5 * h * k1);
    const X k3 = rhs(m, x + 0.5 * h * k2);
    const X k4 = rhs(m, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    drift = std::fmax(drift, std::fabs(energy(m, x) - e0));
  }
  return drift;
}
}  // namespace

// Gravity and joint springs conserve T + V. RK4's global error is O(h⁴). The fastest mode
// is a foot on its ankle spring (ω_max ≈ 60–75 rad/s from the generalized eigenvalues of the
// spring stiffness against M on these states), so at h = 0.25 ms ωh ≤ 0.02 and the error is
// in its asymptotic regime: measured, the drift over 1 s is 1e-9–1e-7 of the kinetic energy
// and halving h divides it by 14–16 (at h = 1 ms, ωh ≈ 0.075, the ratio still wanders
// between 8 and 40 because the O(h⁵) and higher terms compete). Checked: drift < 1e-6 T₀ and
// a ratio within [12, 20] (order 3.6–4.3). An error in the equations (a force that is not
// −∂V/∂q, a wrong M) makes a drift that does not fall with h: the convergence ratio is what
// makes the test fail for the right reason. Stops are off: they are only C¹ and would cut
// RK4's order.
TEST(DynamicsEnergy, ConservedWhileTumblingWithFourthOrderConvergence) {
  const model::Model m = conservative_model();
  for (unsigned seed : {1u, 2u, 4u}) {
    std::mt19937 rng(seed);
    const RandomState s = random_state(rng);
    X x;
    x << s.q, s.qd;
    const double t0 = model::kinetic_energy_segments(m, s.q, s.qd);
    const double d1 = rk4_energy_drift(m, x, 2.5e-4, 1.0);
    const double d2 = rk4_energy_drift(m, x, 1.25e-4, 1.0);
    EXPECT_LT(d1, 1e-6 * t0) << "seed " << seed;
    const double ratio = d1 / d2;
    EXPECT_GT(ratio, 12.0) << "seed " << seed << " drift " << d1 << " → " << d2;
    EXPECT_LT(ratio, 20.0) << "seed " << seed << " drift " << d1 << " → " << d2;
  }
}

// A non-conservative force is seen: with the joint dampers on, energy is lost.
TEST(DynamicsEnergy, DampingDissipates) {
  model::Model m = conservative_model();
  m.joint_damping = true;
  std::mt19937 rng(1);
  const RandomState s = random_state(rng);
  X x;
  x << s.q, s.qd;
  const double e0 = energy(m, x);
  const double h = 1e-3;
  for (int k = 0; k < 500; ++k) {
    const X k1 = rhs(m, x);
    const X k2 = rhs(m, x + 0.5 * h * k1);
    const X k3 = rhs(m, x + 0.5 * h * k2);
    const X k4 = rhs(m, x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  EXPECT_LT(energy(m, x), e0 - 1.0);
}

// ---- contact ----------------------------------------------------------------------------------

namespace {
const model::ContactParams kContact{};
}

TEST(DynamicsContact, StickAtAnchorGivesPureNormalSpring) {
  const model::Ground level{};
  const double depth = 0.004;
  const auto f = model::contact_force(kContact, level, model::ContactMode::kStick, 0.3, -depth, 0.3,
                                      -depth, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(f.gap, -depth);
  EXPECT_NEAR(f.normal, kContact.stiffness_y_N_per_m * depth, 1e-9);
  EXPECT_EQ(f.tangential, 0.0);
  EXPECT_EQ(f.fx, 0.0);
  EXPECT_NEAR(f.fy, kContact.stiffness_y_N_per_m * depth, 1e-9);
}

TEST(DynamicsContact, StickSpringAndDamperPullTowardsAnchor) {
  const model::Ground level{};
  // 2 mm ahead of the anchor, moving forward at 0.01 m/s
  const auto f = model::contact_force(kContact, level, model::ContactMode::kStick, 0.0, -0.001, 0.002,
                                      -0.001, 0.01, 0.0);
  EXPECT_NEAR(f.tangential, -kContact.stiffness_x_N_per_m * 0.002 - kContact.damping_x_Ns_per_m * 0.01, 1e-9);
  EXPECT_NEAR(f.fx, f.tangential, 1e-12);
  // normal damping: moving down adds, moving up subtracts
  const auto fd = model::contact_force(kContact, level, model::ContactMode::kStick, 0.0, -0.001, 0.0, -0.001,
                                       0.0, -0.02);
  EXPECT_NEAR(fd.normal, 1e6 * 0.001 + 1e4 * 0.02, 1e-9);
}

TEST(DynamicsContact, NormalForceNeverPulls) {
  const model::Ground level{};
  // barely penetrating, moving up fast: the spring-damper would pull, the clamp gives zero
  const auto f = model::contact_force(kContact, level, model::ContactMode::kStick, 0.0, 0.0, 0.0, -1e-4,
                                      0.0, 1.0);
  EXPECT_EQ(f.normal, 0.0);
  EXPECT_EQ(f.fy, 0.0);
  // sweep: never negative, in any touching mode, on level ground and on slopes
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> y(-0.01, 0.01), v(-2.0, 2.0);
  for (const double r : {0.0, 0.1, -0.3}) {
    model::Ground g;
    g.slope = r;
    for (auto mode : {model::ContactMode::kStick, model::ContactMode::kSlideForward,
                      model::ContactMode::kSlideBackward}) {
      for (int n = 0; n < 1000; ++n) {
        const auto fc = model::contact_force(kContact, g, mode, 0.0, 0.0, 0.0, y(rng), v(rng), v(rng));
        EXPECT_GE(fc.normal, 0.0);
        EXPECT_GE(fc.fx * g.nx() + fc.fy * g.ny(), -1e-9);  // world force along the normal
      }
    }
  }
  // in air there is no force whatever the penetration
  const auto fa = model::contact_force(kContact, level, model::ContactMode::kAir, 0.0, 0.0, 0.0, -0.01, 0.0, 0.0);
  EXPECT_EQ(fa.fx, 0.0);
  EXPECT_EQ(fa.fy, 0.0);
  EXPECT_DOUBLE_EQ(fa.gap, -0.01);  // the gap is still reported (root functions need it)
  // and with contact disabled none either
  model::ContactParams off;
  off.enabled = false;
  const auto fo = model::contact_force(off, level, model::ContactMode::kStick, 0.0, 0.0, 0.0, -0.01, 0.0, 0.0);
  EXPECT_EQ(fo.fy, 0.0);
}

// Eq. A1 as the paper writes it (contact.normal_damper_pulls): no clamp, so a penetrating
// point that moves up faster than K_gy |d| / D_gy is pulled down; friction acts on |F_n| and
// still opposes the slide. The same points as above with the clamp give 0.
TEST(DynamicsContact, NormalDamperPullsOnlyWhenAsked) {
  const model::Ground level{};
  model::ContactParams pulls;
  pulls.normal_damper_pulls = true;
  const double d = 1e-4, v_up = 1.0;
  const double expected = pulls.stiffness_y_N_per_m * d - pulls.damping_y_Ns_per_m * v_up;  // 100 − 10000 N
  ASSERT_LT(expected, 0.0);
  const auto f = model::contact_force(pulls, level, model::ContactMode::kStick, 0.0, -d, 0.0, -d, 0.0, v_up);
  EXPECT_NEAR(f.normal, expected, 1e-9);
  EXPECT_NEAR(f.fy, expected, 1e-9);
  const auto clamped =
      model::contact_force(kContact, level, model::ContactMode::kStick, 0.0, -d, 0.0, -d, 0.0, v_up);
  EXPECT_EQ(clamped.normal, 0.0);
  // sliding while pulled: the friction's magnitude is μ |F_n|, against the slide either way
  for (auto mode : {model::ContactMode::kSlideForward, model::ContactMode::kSlideBackward}) {
    const double vt = mode == model::ContactMode::kSlideForward ? 0.5 : -0.5;
    const auto s = model::contact_force(pulls, level, mode, 0.0, 0.0, 0.0, -d, vt, v_up);
    EXPECT_NEAR(std::fabs(s.tangential), pulls.friction * std::fabs(expected), 1e-9);
    EXPECT_LT(s.tangential * s.v_tangential, 0.0);
  }
  // pushing (moving down) the two laws agree exactly
  const auto a = model::contact_force(pulls, level, model::ContactMode::kStick, 0.0, -d, 0.0, -d, 0.0, -0.1);
  const auto b = model::contact_force(kContact, level, model::ContactMode::kStick, 0.0, -d, 0.0, -d, 0.0, -0.1);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_GT(a.normal, 0.0);
  // in the air neither acts
  const auto air = model::contact_force(pulls, level, model::ContactMode::kAir, 0.0, 0.0, 0.0, -d, 0.0, v_up);
  EXPECT_EQ(air.fy, 0.0);
}

TEST(DynamicsContact, SlideForceIsFrictionOpposingTheSlide) {
  const model::Ground level{};
  const double depth = 0.003;
  const double Fn = kContact.stiffness_y_N_per_m * depth;
  const auto fwd = model::contact_force(kContact, level, model::ContactMode::kSlideForward, 0.0, 0.0, 0.1,
                                        -depth, 0.5, 0.0);
  EXPECT_NEAR(fwd.normal, Fn, 1e-9);
  EXPECT_NEAR(fwd.tangential, -kContact.friction * Fn, 1e-9);
  EXPECT_LT(fwd.tangential * fwd.v_tangential, 0.0);
  EXPECT_NEAR(fwd.fx, -kContact.friction * Fn, 1e-9);
  const auto back = model::contact_force(kContact, level, model::ContactMode::kSlideBackward, 0.0, 0.0, 0.1,
                                         -depth, -0.5, 0.0);
  EXPECT_NEAR(back.tangential, kContact.friction * Fn, 1e-9);
  EXPECT_LT(back.tangential * back.v_tangential, 0.0);
  // the slide force does not depend on the anchor
  const auto other = model::contact_force(kContact, level, model::ContactMode::kSlideForward, 5.0, 5.0, 0.1,
                                          -depth, 0.5, 0.0);
  EXPECT_EQ(other.fx, fwd.fx);
}

// On a slope r the gap is the signed distance to the line y = r x, the spring acts along the
// normal n = (−r, 1)/√(1+r²) and friction along the tangent t = (1, r)/√(1+r²).
TEST(DynamicsContact, SlopeForcesDecomposeAlongNormalAndTangent) {
  for (const double r : {0.1, 0.6, -0.25}) {
    model::Ground g;
    g.slope = r;
    const double s = std::sqrt(1.0 + r * r);
    const Eigen::Vector2d t(1.0 / s, r / s), nrm(-r / s, 1.0 / s);
    EXPECT_NEAR(g.tx(), t.x(), 1e-15);
    EXPECT_NEAR(g.ty(), t.y(), 1e-15);
    EXPECT_NEAR(g.nx(), nrm.x(), 1e-15);
    EXPECT_NEAR(g.ny(), nrm.y(), 1e-15);
    // a point 3 mm below the slope (along the normal), at rest, stuck where it is
    const Eigen::Vector2d p = Eigen::Vector2d(0.7, r * 0.7) - 0.003 * nrm;
    const auto f = model::contact_force(kContact, g, model::ContactMode::kStick, p.x(), p.y(), p.x(), p.y(),
                                        0.0, 0.0);
    EXPECT_NEAR(f.gap, (p.y() - r * p.x()) / s, 1e-15);
    EXPECT_NEAR(f.gap, -0.003, 1e-15);
    EXPECT_NEAR(f.fx, 3000.0 * nrm.x(), 1e-8);
    EXPECT_NEAR(f.fy, 3000.0 * nrm.y(), 1e-8);
    // sliding uphill: the world force's components along n and t are F_n and F_t
    const Eigen::Vector2d v = 0.2 * t;
    const auto fs = model::contact_force(kContact, g, model::ContactMode::kSlideForward, 0.0, 0.0, p.x(),
                                         p.y(), v.x(), v.y());
    const Eigen::Vector2d F(fs.fx, fs.fy);
    EXPECT_NEAR(F.dot(nrm), fs.normal, 1e-9);
    EXPECT_NEAR(F.dot(t), fs.tangential, 1e-9);
    EXPECT_NEAR(fs.v_tangential, 0.2, 1e-15);
    EXPECT_NEAR(fs.tangential, -kContact.friction * fs.normal, 1e-9);
    // stuck 1 mm uphill of its anchor: the tangential spring pulls it back downhill
    const Eigen::Vector2d a = p - 0.001 * t;
    const auto fk = model::contact_force(kContact, g, model::ContactMode::kStick, a.x(), a.y(), p.x(), p.y(),
                                         0.0, 0.0);
    EXPECT_NEAR(Eigen::Vector2d(fk.fx, fk.fy).dot(t), -kContact.stiffness_x_N_per_m * 0.001, 1e-8);
    EXPECT_NEAR(Eigen::Vector2d(fk.fx, fk.fy).dot(nrm), 3000.0, 1e-8);
  }
}

// ---- joints -----------------------------------------------------------------------------------

namespace {
model::JointParams knee() { return model::default_joints()[model::kKneeR]; }
}  // namespace

TEST(DynamicsJoints, SpringRestoresAndDamperOpposesMotion) {
  for (int jj = 0; jj < model::kNumJoints; ++jj) {
    model::JointParams j = model::default_joints()[jj];
    j.neutral_rad = 0.5 * (j.min_rad + j.max_rad);  // inside the range: stops silent
    const double K = j.passive.stiffness_Nm_per_rad, D = j.passive.damping_Nms_per_rad;
    EXPECT_GT(K, 0.0);
    for (const double dth : {-0.2, 0.1}) {
      const double m = model::passive_moment(j, j.neutral_rad + dth, 0.0, false, false, false);
      EXPECT_NEAR(m, -K * dth, 1e-12);
      EXPECT_LT(m * dth, 0.0);  // towards neutral
    }
    const double md = model::passive_moment(j, j.neutral_rad, 2.0, false, true, false);
    EXPECT_NEAR(md, -2.0 * D, 1e-12);
    // the stance variant replaces the spring and damper where the joint has one
    j.has_stance_variant = true;
    j.stance = {1000.0, 50.0};
    EXPECT_NEAR(model::passive_moment(j, j.neutral_rad + 0.1, 1.0, true, true, false), -100.0 - 50.0, 1e-12);
    EXPECT_NEAR(model::passive_moment(j, j.neutral_rad + 0.1, 1.0, false, true, false), -0.1 * K - D, 1e-12);
  }
}

TEST(DynamicsJoints, StopsPushBackInsideTheRangeAndAreSilentWithin) {
  const model::JointParams j = knee();
  const double k = j.stop_stiffness_Nm_per_rad, d = j.stop_smoothing_rad;
  for (double th = j.min_rad; th <= j.max_rad; th += 0.01) EXPECT_EQ(model::stop_moment(j, th), 0.0);
  EXPECT_EQ(model::stop_moment(j, j.max_rad), 0.0);
  EXPECT_EQ(model::stop_moment(j, j.min_rad), 0.0);
  EXPECT_LT(model::stop_moment(j, j.max_rad + 0.01), 0.0);  // above the top: pushes θ down
  EXPECT_GT(model::stop_moment(j, j.min_rad - 0.01), 0.0);  // below the bottom: pushes θ up
  // past the smoothing: a linear spring k_stop with the corner cut by δ/2
  EXPECT_NEAR(model::stop_moment(j, j.max_rad + 0.2), -k * (0.2 - 0.5 * d), 1e-9);
  EXPECT_NEAR(model::stop_moment(j, j.min_rad - 0.2), k * (0.2 - 0.5 * d), 1e-9);
  // within the smoothing: k d²/(2δ)
  EXPECT_NEAR(model::stop_moment(j, j.max_rad + 0.5 * d), -k * 0.125 * d, 1e-9);
}

// The stop damper (joints.*.stop_damping, not in the paper): silent inside the range whatever
// the rate, then c·r'(d)·θ̇ against the motion — growing linearly over the corner δ, the full c
// beyond it — and only with the dampers on (passive_moment's with_damping, off in the
// energy-conservation tests).
TEST(DynamicsJoints, StopDampingActsOnlyInAStopAndOpposesTheMotion) {
  model::JointParams j = knee();
  j.stop_damping_Nms_per_rad = 200.0;
  const double d = j.stop_smoothing_rad, c = j.stop_damping_Nms_per_rad;
  auto damper = [&](double th, double rate) {  // the moment less its undamped part
    return model::passive_moment(j, th, rate, false, true, true) - model::passive_moment(j, th, 0.0, false, true, true);
  };
  const double D = j.passive.damping_Nms_per_rad;
  for (double th = j.min_rad; th <= j.max_rad; th += 0.05) EXPECT_NEAR(damper(th, 3.0), -3.0 * D, 1e-9) << th;
  EXPECT_NEAR(damper(j.max_rad + 0.5 * d, 3.0), -3.0 * (D + 0.5 * c), 1e-9);   // half-way over the corner
  EXPECT_NEAR(damper(j.max_rad + 3.0 * d, -2.0), 2.0 * (D + c), 1e-9);         // past it, either direction
  EXPECT_NEAR(damper(j.min_rad - 3.0 * d, 2.0), -2.0 * (D + c), 1e-9);         // the lower stop alike
  EXPECT_EQ(model::passive_moment(j, j.max_rad + 0.1, 5.0, false, false, true),
            model::passive_moment(j, j.max_rad + 0.1, 0.0, false, false, true));  // dampers off: none
}

// C¹ at both corners of each stop (θ_max, θ_max + δ, θ_min, θ_min − δ): value and slope are
// continuous. One-sided difference slopes over η on either side of a corner differ by at most
// |M''|·η ≤ (k/δ)·η (the second derivative is bounded by k/δ); a kink would make them differ
// by O(k). With η = 1e-7 the bound is 0.014 N m/rad against k = 5000.
TEST(DynamicsJoints, StopsAreContinuouslyDifferentiableAtTheirCorners) {
  const model::JointParams j = knee();
  const double k = j.stop_stiffness_Nm_per_rad, d = j.stop_smoothing_rad;
  const double eta = 1e-7;
  for (const double c : {j.max_rad, j.max_rad + d, j.min_rad, j.min_rad - d}) {
    const double m0 = model::stop_moment(j, c);
    const double left = (m0 - model::stop_moment(j, c - eta)) / eta;
    const double right = (model::stop_moment(j, c + eta) - m0) / eta;
    EXPECT_NEAR(model::stop_moment(j, c + eta), model::stop_moment(j, c - eta), 2.0 * k * eta) << c;
    EXPECT_NEAR(left, right, (k / d) * eta + 1e-9 * k) << "corner at " << c;
  }
  // and the slope reaches k_stop past δ (so it is not trivially flat)
  EXPECT_NEAR((model::stop_moment(j, j.max_rad + 2 * d + eta) - model::stop_moment(j, j.max_rad + 2 * d - eta)) /
                  (2 * eta),
              -k, 1e-4 * k);
}

// passive_energy is the potential of the conservative part: −dE/dθ = −K(θ − θ₀) + stop.
// Central differences with h = 1e-6: truncation h²/6·|E'''| ≤ h²/6·k/δ ≈ 2.4e-8, rounding
// ε·|E|/h ≤ 2e-16·(k·1 rad²)/1e-6 ≈ 1e-6 N m; tolerance 1e-5 N m (points within h of a corner,
// where E''' jumps, are skipped: there the truncation bound does not hold).
TEST(DynamicsJoints, PassiveEnergyIsTheNegativeIntegralOfTheConservativeMoment) {
  for (int jj = 0; jj < model::kNumJoints; ++jj) {
    model::JointParams j = model::default_joints()[jj];
    j.neutral_rad = 0.1;
    const double h = 1e-6, d = j.stop_smoothing_rad;
    for (double th = j.min_rad - 0.5; th <= j.max_rad + 0.5; th += 0.00731) {
      bool near_corner = false;
      for (const double c : {j.max_rad, j.max_rad + d, j.min_rad, j.min_rad - d}) near_corner |= std::fabs(th - c) < 2 * h;
      if (near_corner) continue;
      for (const bool stops : {false, true}) {
        const double dE = (model::passive_energy(j, th + h, false, stops) - model::passive_energy(j, th - h, false, stops)) / (2 * h);
        const double M = model::passive_moment(j, th, 0.0, false, false, stops);
        EXPECT_NEAR(-dE, M, 1e-5) << model::kJointNames[jj] << " θ = " << th << " stops " << stops;
      }
    }
  }
}

// ---- Riener & Edrich's passive moments (physics.riener_edrich) ----------------------------

// At the neutral posture the moments are the ones REFERENCE.md §3 prints for their
// convention (+8.6, +10.4, +6.4 N m: e^1.4655 − e^1.3403 + 8.072 and so on, the
// exponentials evaluated to 7 digits outside this code), with
// types.hpp's signs: + on the hip (flexion), − on the knee and ankle (knee flexion and ankle
// plantarflexion are their + directions and our −).
TEST(DynamicsJoints, RienerEdrichAtNeutralAreThePrintedMomentsInOurSigns) {
  const auto re = model::riener_edrich_moments(0.0, 0.0, 0.0);
  EXPECT_NEAR(re.hip, 4.329708 - 3.820189 + 8.072, 1e-5);                  // 8.5815
  EXPECT_NEAR(re.knee, -(6.049647 - 0.018855 - 4.820 + 9.207331), 1e-5);  // −10.4181
  EXPECT_NEAR(re.ankle, -(8.179246 - 0.000344 - 1.792), 1e-5);            // −6.3869
}

// The directions a physiologist expects: a joint pushed towards the end of its range is
// pushed back, harder the further it goes; and the two-joint muscles couple the joints
// (the gastrocnemius: a dorsiflexed ankle flexes the knee; the hamstrings: a flexed hip
// with a straight knee flexes the knee and extends the hip).
TEST(DynamicsJoints, RienerEdrichPushesBackAtTheEndsOfTheRangeAndCouplesTheJoints) {
  constexpr double d = M_PI / 180.0;
  const auto at = [](double h, double k, double a) { return model::riener_edrich_moments(h * d, k * d, a * d); };
  // hip extended 20°, 30°: flexion moments (+), growing
  EXPECT_GT(at(-20, 0, 0).hip, at(0, 0, 0).hip + 10.0);
  EXPECT_GT(at(-30, 0, 0).hip, at(-20, 0, 0).hip);
  // hip flexed 60° with the knee straight (hamstrings stretched): an extension moment
  EXPECT_LT(at(60, 0, 0).hip, -10.0);
  // knee hyperextended 5° (θ > 0): a flexion moment (our −), larger than at 0°
  EXPECT_LT(at(0, 5, 0).knee, at(0, 0, 0).knee - 5.0);
  // knee flexed 120°: an extension moment (+)
  EXPECT_GT(at(0, -120, 0).knee, 10.0);
  // ankle dorsiflexed 20°: a plantarflexion moment (−) of tens of N m; plantarflexed 40°: +
  EXPECT_LT(at(0, 0, 20).ankle, -30.0);
  EXPECT_GT(at(0, 0, -40).ankle, 0.0);
  // gastrocnemius: dorsiflexion adds knee flexion (−) and knee extension adds plantarflexion
  EXPECT_LT(at(0, -20, 15).knee, at(0, -20, 0).knee);
  EXPECT_LT(at(0, 0, 15).ankle, at(0, -40, 15).ankle);
  // hamstrings: hip flexion adds knee flexion (−) with the knee near straight
  EXPECT_LT(at(60, -5, 0).knee, at(0, -5, 0).knee);
}

// In the equations of motion the moments act as joint torques do (+ on the distal segment,
// − on the proximal one), on every joint, actuated or not, and they are recorded with the
// passive moments; `hips_knees` leaves the ankles to Table C1's spring alone, `ankles` the
// hips and knees.
TEST(DynamicsJoints, RienerEdrichMomentsEnterTheEquationsAsJointTorques) {
  model::Model off = model::default_model();
  off.joints[model::kKneeL].actuated = false;
  using H = model::HumanPassiveJoints;
  for (const H which : {H::kAll, H::kHipsKnees, H::kAnkles}) {
    model::Model on = off;
    on.riener_edrich = which;
    std::mt19937 rng(23);
    for (int trial = 0; trial < 5; ++trial) {
      const RandomState s = random_state(rng, 20.0);
      MatQd M0, M1;
      VecQd f0, f1;
      model::DynamicsTerms<double> t0, t1;
      model::mass_and_forces(off, s.q, s.qd, model::ContactState{}, s.in, M0, f0, &t0);
      model::mass_and_forces(on, s.q, s.qd, model::ContactState{}, s.in, M1, f1, &t1);
      EXPECT_EQ(M0, M1);
      std::array<double, model::kNumJoints> re{};
      for (int side = 0; side < 2; ++side) {
        const auto m = model::riener_edrich_moments(model::joint_angle(s.q, model::joint_of(side, 0)),
                                                    model::joint_angle(s.q, model::joint_of(side, 1)),
                                                    model::joint_angle(s.q, model::joint_of(side, 2)));
        re[model::joint_of(side, 0)] = which != H::kAnkles ? m.hip : 0.0;
        re[model::joint_of(side, 1)] = which != H::kAnkles ? m.knee : 0.0;
        re[model::joint_of(side, 2)] = which != H::kHipsKnees ? m.ankle : 0.0;
        // so that the zeros above are real differences
        EXPECT_GT(std::fmin(std::fabs(m.hip), std::fmin(std::fabs(m.knee), std::fabs(m.ankle))), 0.01);
      }
      // joint angles up to ±120° here: the exponentials reach 1e8 N m, so relative tolerances
      double scale = 1.0;
      for (const double r : re) scale = std::fmax(scale, std::fabs(r));
      for (int j = 0; j < model::kNumJoints; ++j)
        EXPECT_NEAR(t1.passive_moment_Nm[j] - t0.passive_moment_Nm[j], re[j], 1e-12 * scale) << model::kJointNames[j];
      EXPECT_LE((f1 - f0 - ref_torque_force(re)).cwiseAbs().maxCoeff(), 1e-12 * scale);
    }
  }
}
