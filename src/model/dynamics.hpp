#pragma once
// Equations of motion of the seven-link planar biped (Sect. 2.1, Eq. 1):
//
//   M(q) q̈ = f(q, q̇, u) = Σ_i J_iᵀ m_i (g − J̇_i q̇)  +  Σ_c J_cᵀ F_c  +  S (u + M_passive)
//
// q = (x_hip, y_hip, φ_1 … φ_7) with absolute segment angles (types.hpp). Every point P of
// segment i with local offset r is  P = p_hip + Σ_{k ∈ chain(i) \ i} R(φ_k) d_k + R(φ_i) r,
// d_k the local vector from segment k's proximal to its distal joint. Hence
//   ∂P/∂(x_hip, y_hip) = I,   ∂P/∂φ_k = ⊥(R(φ_k) d_k) (or ⊥(R(φ_i) r) for k = i),  ⊥(v) = (−v_y, v_x)
//   J̇ q̇ = −Σ_k φ̇_k² R(φ_k) d_k − φ̇_i² R(φ_i) r        (the centripetal terms)
// and the Lagrangian L = Σ_i ½ m_i |v_i|² + ½ I_i φ̇_i² − m_i g y_i gives Eq. 1 with
//   M = Σ_i m_i J_iᵀ J_i + I_i e_{φ_i} e_{φ_i}ᵀ   (symmetric positive definite).
// A joint moment M_j (θ_j = φ_distal − φ_proximal) enters as +M_j on φ_distal and −M_j on
// φ_proximal; contact forces (contact.hpp) through the contact points' Jacobians.
//
// The functions are templates on the scalar type so that the same code yields exact
// derivatives with forward-mode automatic differentiation (plant/linearize.hpp); the
// double instantiation is the hot path: fixed-size Eigen types, no allocation, no virtual
// calls. Contact modes and anchors are inputs: nothing is switched inside.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <cmath>
#include <type_traits>

#include "model/model.hpp"
#include "model/small_dense.hpp"

namespace biped::model {

template <typename T>
using VecQ = Eigen::Matrix<T, kNq, 1>;
template <typename T>
using MatQ = Eigen::Matrix<T, kNq, kNq>;
template <typename T>
using V2 = Eigen::Matrix<T, 2, 1>;

// Positions of the joints and trig of the segment angles: computed once per evaluation.
template <typename T>
struct Kinematics {
  std::array<T, kNumSegments> cos_phi, sin_phi;
  std::array<V2<T>, kNumSegments> origin;  // proximal joint of each segment, world
};

// A point on a segment: position, velocity and its Jacobian (at most three angle columns).
template <typename T>
struct PointJacobian {
  V2<T> p, v, bias;            // position, velocity, J̇ q̇
  int n = 0;                   // number of angle columns
  std::array<int, 3> col{};    // their coordinate indices
  std::array<V2<T>, 3> dp{};   // ∂p/∂q_col
};

template <typename T>
inline V2<T> rotate(const T& c, const T& s, const Vec2d& r) {
  return V2<T>(c * r.x - s * r.y, s * r.x + c * r.y);
}
template <typename T>
inline V2<T> perp(const V2<T>& v) { return V2<T>(-v.y(), v.x()); }

// The local vector from a segment's proximal to its distal joint.
inline Vec2d distal_local(const BodyParams& b, int seg) {
  return {0.0, -b.segment[seg].length_m};
}

template <typename T>
inline Kinematics<T> kinematics(const BodyParams& b, const VecQ<T>& q) {
  using std::cos;
  using std::sin;
  Kinematics<T> k;
  for (int i = 0; i < kNumSegments; ++i) {
    k.cos_phi[i] = cos(q[angle_coord(i)]);
    k.sin_phi[i] = sin(q[angle_coord(i)]);
  }
  const V2<T> hip(q[kHipX], q[kHipY]);
  for (int i = 0; i < kNumSegments; ++i) {
    const int parent = kParent[i];
    if (parent < 0) {
      k.origin[i] = hip;
    } else {
      k.origin[i] = k.origin[parent] + rotate(k.cos_phi[parent], k.sin_phi[parent], distal_local(b, parent));
    }
  }
  return k;
}

// Position, velocity, Jacobian and J̇q̇ of the point with local offset r on segment seg.
template <typename T>
inline PointJacobian<T> point_jacobian(const BodyParams& b, const Kinematics<T>& k,
                                       const VecQ<T>& qd, int seg, const Vec2d& r) {
  PointJacobian<T> pj;
  // chain from the root to seg
  std::array<int, 3> chain{};
  int len = 0;
  for (int s = seg; s >= 0; s = kParent[s]) chain[len++] = s;
  pj.n = len;
  pj.p = k.origin[seg] + rotate(k.cos_phi[seg], k.sin_phi[seg], r);
  pj.v = V2<T>(qd[kHipX], qd[kHipY]);
  pj.bias.setZero();
  for (int a = 0; a < len; ++a) {
    const int s = chain[len - 1 - a];  // root first
    const V2<T> arm = (s == seg) ? rotate(k.cos_phi[s], k.sin_phi[s], r)
                                 : rotate(k.cos_phi[s], k.sin_phi[s], distal_local(b, s));
    const int c = angle_coord(s);
    pj.col[a] = c;
    pj.dp[a] = perp(arm);
    pj.v += pj.dp[a] * qd[c];
    pj.bias -= arm * (qd[c] * qd[c]);
  }
  return pj;
}

// Joint angles θ_j = φ_distal − φ_proximal and their rates.
template <typename T>
inline T joint_angle(const VecQ<T>& q, int j) {
  return q[angle_coord(kJointDistal[j])] - q[angle_coord(kJointProximal[j])];
}

// What one right-hand-side evaluation produces besides q̈: the forces, for recording.
template <typename T>
struct DynamicsTerms {
  std::array<ContactForce<T>, kNumContacts> contact;
  std::array<T, kNumJoints> passive_moment_Nm;
};

// Adds J_pᵀ F to the generalized force vector.
template <typename T>
inline void add_point_force(const PointJacobian<T>& pj, const V2<T>& F, VecQ<T>& Q) {
  Q[kHipX] += F.x();
  Q[kHipY] += F.y();
  for (int a = 0; a < pj.n; ++a) Q[pj.col[a]] += pj.dp[a].dot(F);
}

// Adds m J_pᵀ J_p to M.
template <typename T>
inline void add_point_mass(const PointJacobian<T>& pj, double m, MatQ<T>& M) {
  M(kHipX, kHipX) += m;
  M(kHipY, kHipY) += m;
  for (int a = 0; a < pj.n; ++a) {
    const int ca = pj.col[a];
    M(kHipX, ca) += m * pj.dp[a].x();
    M(kHipY, ca) += m * pj.dp[a].y();
    M(ca, kHipX) += m * pj.dp[a].x();
    M(ca, kHipY) += m * pj.dp[a].y();
    for (int bb = 0; bb < pj.n; ++bb) M(ca, pj.col[bb]) += m * pj.dp[a].dot(pj.dp[bb]);
  }
}

// Mass matrix M(q) and the generalized forces f(q, q̇, u) of Eq. 1.
template <typename T>
inline void mass_and_forces(const Model& model, const VecQ<T>& q, const VecQ<T>& qd,
                            const ContactState& cs, const PlantInput& in, MatQ<T>& M, VecQ<T>& f,
                            DynamicsTerms<T>* terms = nullptr) {
  const BodyParams& b = model.body;
  const Kinematics<T> k = kinematics(b, q);
  M.setZero();
  f.setZero();
  const double g = model.gravity_m_per_s2;
  // segments: inertia, gravity and the centripetal terms
  for (int i = 0; i < kNumSegments; ++i) {
    const SegmentParams& sp = b.segment[i];
    const PointJacobian<T> pj = point_jacobian(b, k, qd, i, sp.com_local_m);
    add_point_mass(pj, sp.mass_kg, M);
    M(angle_coord(i), angle_coord(i)) += sp.inertia_kgm2;
    const V2<T> F(-sp.mass_kg * pj.bias.x(), -sp.mass_kg * (g + pj.bias.y()));
    add_point_force(pj, F, f);
  }
  // contact points
  if (model.contact.enabled) {
    for (int c = 0; c < kNumContacts; ++c) {
      // a point in the air adds no force: its kinematics are needed only when recorded
      if (cs.mode[c] == ContactMode::kAir && !terms) continue;
      const PointJacobian<T> pj = point_jacobian(b, k, qd, kContactSegment[c], b.foot.contact_local_m(c));
      const ContactForce<T> cf = contact_force(model.contact, model.ground, cs.mode[c], cs.anchor_x[c],
                                               cs.anchor_y[c], pj.p.x(), pj.p.y(), pj.v.x(), pj.v.y());
      if (terms) terms->contact[c] = cf;
      if (cs.mode[c] != ContactMode::kAir) add_point_force(pj, V2<T>(cf.fx, cf.fy), f);
    }
  }
  // joints: active torque plus passive structures
  std::array<T, kNumJoints> coupled{};
  const bool human_passive = model.riener_edrich != HumanPassiveJoints::kNone;
  if (human_passive) {
    const bool hips_knees = model.riener_edrich != HumanPassiveJoints::kAnkles;
    const bool ankles = model.riener_edrich != HumanPassiveJoints::kHipsKnees;
    for (int side = 0; side < 2; ++side) {
      const LegPassiveMoments<T> re =
          riener_edrich_moments(joint_angle(q, joint_of(side, 0)), joint_angle(q, joint_of(side, 1)),
                                joint_angle(q, joint_of(side, 2)));
      coupled[joint_of(side, 0)] = hips_knees ? re.hip : T(0.0);
      coupled[joint_of(side, 1)] = hips_knees ? re.knee : T(0.0);
      coupled[joint_of(side, 2)] = ankles ? re.ankle : T(0.0);
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const T th = joint_angle(q, j);
    const T thd = joint_angle(qd, j);
    const bool stance = in.stance[j / 3];
    T mp = passive_moment(model.joints[j], th, thd, stance, model.joint_damping, model.joint_stops);
    if (human_passive) mp += coupled[j];
    if (terms) terms->passive_moment_Nm[j] = mp;
    const T mj = mp + (model.joints[j].actuated ? in.torque_Nm[j] : 0.0);
    f[angle_coord(kJointDistal[j])] += mj;
    f[angle_coord(kJointProximal[j])] -= mj;
  }
}

// Forward dynamics q̈ = M⁻¹ f (Cholesky of the fixed-size 9×9 M: no allocation; for doubles
// small_dense.hpp's, NaN when M is not positive definite).
template <typename T>
inline VecQ<T> forward_dynamics(const Model& model, const VecQ<T>& q, const VecQ<T>& qd,
                                const ContactState& cs, const PlantInput& in,
                                DynamicsTerms<T>* terms = nullptr) {
  MatQ<T> M;
  VecQ<T> f;
  mass_and_forces(model, q, qd, cs, in, M, f, terms);
  if constexpr (std::is_same_v<T, double>) {
    const FixedCholesky<kNq> llt(M);
    llt.solve_in_place(f);
    return f;
  } else {
    Eigen::LLT<MatQ<T>> llt(M);
    return llt.solve(f);
  }
}

// --- double helpers (dynamics.cpp) ---------------------------------------------------------
using VecQd = VecQ<double>;
using MatQd = MatQ<double>;

MatQd mass_matrix(const Model& model, const VecQd& q);
// Segment by segment: Σ ½ m |v_com|² + ½ I φ̇² (independent of M, for tests).
double kinetic_energy_segments(const Model& model, const VecQd& q, const VecQd& qd);
// Gravity plus the joints' springs and stops (contact springs and Riener & Edrich's moments,
// which have no potential, excluded).
double potential_energy(const Model& model, const VecQd& q, const PlantInput& in);
// Whole-body centre of mass and its velocity.
Eigen::Vector2d com_position(const Model& model, const VecQd& q);
Eigen::Vector2d com_velocity(const Model& model, const VecQd& q, const VecQd& qd);
// Linear momentum Σ m v_com.
Eigen::Vector2d linear_momentum(const Model& model, const VecQd& q, const VecQd& qd);
// The whole body's angular momentum about its own centre of mass, kg m²/s:
//   L_c = Σ_i [ I_i φ̇_i + m_i (p_i − c) × (v_i − v_c) ],
// p_i, v_i segment i's centre of mass, c, v_c the body's; counter-clockwise + (x forward, y
// up): the sense in which the leg segments' angles grow (a leg swinging forward) and the
// trunk leans back. Its rate is the ground forces' moment about c (gravity has none).
double angular_momentum_about_com(const Model& model, const VecQd& q, const VecQd& qd);
// World position and velocity of a contact point, and of the named landmarks.
Eigen::Vector2d contact_point_position(const Model& model, const VecQd& q, int contact);
Eigen::Vector2d contact_point_velocity(const Model& model, const VecQd& q, const VecQd& qd, int contact);
// The neutral standing posture with the soles `clearance_m` above level ground at x = 0
// (hip x = 0): all angles zero.
VecQd standing_posture(const Model& model, double clearance_m);

}  // namespace biped::model
