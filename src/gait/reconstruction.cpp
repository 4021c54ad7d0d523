#include "gait/reconstruction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace biped::gait {

namespace {

using model::VecQd;
using Eigen::Vector2d;

constexpr double kRadToDeg = 180.0 / M_PI;

// Search interval of the stance shank angle α at HC (α < 0: the stance ankle behind the
// hip). −1.2 rad puts the hip about 0.4 m above the ground: no walking step goes further.
constexpr double kAlphaLowest = -1.2;
// Beyond the top of the stance leg's arc, how far the search may go (CoM behind the stance
// ankle at HC: only for very short steps).
constexpr double kAlphaPastTop = 0.5;

// R(φ) r for a leg segment's proximal→distal vector (0, −L): L (sin φ, −cos φ).
Vector2d leg_vector(double phi, double length_m) {
  return {length_m * std::sin(phi), -length_m * std::cos(phi)};
}

Vector2d rotate(double phi, const Vector2d& r) {
  const double c = std::cos(phi), s = std::sin(phi);
  return {c * r.x() - s * r.y(), s * r.x() + c * r.y()};
}

Vector2d to_eigen(const model::Vec2d& v) { return {v.x, v.y}; }

std::string fmt_num(double x, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << x;
  return os.str();
}

// Regula falsi, Illinois variant, on a bracket [a, b] with f(a) f(b) < 0. Returns the root;
// converges superlinearly and never leaves the bracket.
template <typename F>
double illinois_root(F&& f, double a, double fa, double b, double fb, double xtol, double ftol,
                     int max_iter = 200) {
  int side = 0;
  double c = b, fc = fb;
  for (int it = 0; it < max_iter; ++it) {
    c = (a * fb - b * fa) / (fb - fa);
    if (!(c > std::min(a, b) && c < std::max(a, b))) c = 0.5 * (a + b);  // round-off guard
    fc = f(c);
    if (fc == 0.0 || std::fabs(fc) < ftol) return c;
    if ((fc > 0.0) == (fb > 0.0)) {
      b = c;
      fb = fc;
      if (side == -1) fa *= 0.5;
      side = -1;
    } else {
      a = c;
      fa = fc;
      if (side == +1) fb *= 0.5;
      side = +1;
    }
    if (std::fabs(b - a) < xtol) break;
  }
  return std::fabs(fa) < std::fabs(fb) ? a : b;
}

// One classical RK4 step of θ̈ = k sin θ, with the sensitivity (∂θ, ∂θ̇)/∂θ̇₀ carried along
// when `sens` is given: ∂θ̈ = k cos θ ∂θ.
struct PendulumSens {
  double dtheta = 0.0, dtheta_dot = 1.0;
};

PendulumState rk4_step(const PendulumState& s, double k, double h, PendulumSens* sens = nullptr) {
  const double th = s.theta_rad, w = s.theta_dot_rad_per_s;
  const double k1t = w, k1w = k * std::sin(th);
  const double k2t = w + 0.5 * h * k1w, k2w = k * std::sin(th + 0.5 * h * k1t);
  const double k3t = w + 0.5 * h * k2w, k3w = k * std::sin(th + 0.5 * h * k2t);
  const double k4t = w + h * k3w, k4w = k * std::sin(th + h * k3t);
  if (sens) {
    // the variational equation, integrated with the same stages (exact derivative of the
    // discrete map)
    const double d = sens->dtheta, dw = sens->dtheta_dot;
    const double l1t = dw, l1w = k * std::cos(th) * d;
    const double l2t = dw + 0.5 * h * l1w, l2w = k * std::cos(th + 0.5 * h * k1t) * (d + 0.5 * h * l1t);
    const double l3t = dw + 0.5 * h * l2w, l3w = k * std::cos(th + 0.5 * h * k2t) * (d + 0.5 * h * l2t);
    const double l4t = dw + h * l3w, l4w = k * std::cos(th + h * k3t) * (d + h * l3t);
    sens->dtheta = d + h / 6.0 * (l1t + 2.0 * l2t + 2.0 * l3t + l4t);
    sens->dtheta_dot = dw + h / 6.0 * (l1w + 2.0 * l2w + 2.0 * l3w + l4w);
  }
  return {th + h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t),
          w + h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w)};
}

// integrate_pendulum with the sensitivity to θ̇₀.
PendulumState integrate_with_sens(const PendulumState& initial, double k, double duration_s,
                                  double step_s, PendulumSens* sens) {
  PendulumState s = initial;
  const long n = static_cast<long>(std::floor(duration_s / step_s));
  for (long i = 0; i < n; ++i) s = rk4_step(s, k, step_s, sens);
  const double rest = duration_s - static_cast<double>(n) * step_s;
  if (rest > 0.0) s = rk4_step(s, k, rest, sens);
  return s;
}

// The fixed part of the HC geometry.
struct ContactGeometry {
  const model::Model* model = nullptr;
  SwingStart start;
  ContactPosture posture;
  int stance = model::kRight, swing = model::kLeft;
  double flat_rad = 0.0;          // stance foot on the ground: φ_foot = atan r
  Vector2d n, t;                  // ground normal and tangent
  Vector2d w;                     // swing hip → swing heel in the swing thigh's frame (φ = 0)
  double L_thigh = 0.0, L_shank = 0.0;
};

ContactGeometry make_geometry(const model::Model& m, const SwingStart& start,
                              const ContactPosture& posture) {
  ContactGeometry g;
  g.model = &m;
  g.start = start;
  g.posture = posture;
  g.stance = start.stance_side;
  g.swing = 1 - start.stance_side;
  g.flat_rad = std::atan(m.ground.slope);
  g.n = {m.ground.nx(), m.ground.ny()};
  g.t = {m.ground.tx(), m.ground.ty()};
  const auto& b = m.body;
  g.L_thigh = b.segment[model::thigh_of(g.swing)].length_m;
  g.L_shank = b.segment[model::shank_of(g.swing)].length_m;
  const double phi_shank = -posture.swing_knee_flexion_rad;          // relative to the thigh
  const double phi_foot = phi_shank + posture.swing_ankle_rad;
  g.w = leg_vector(0.0, g.L_thigh) + leg_vector(phi_shank, g.L_shank) +
        rotate(phi_foot, to_eigen(b.foot.heel_local_m));
  return g;
}

// Stance hip for a stance shank angle α (stance ankle fixed, stance knee at its flexion).
Vector2d stance_hip(const ContactGeometry& g, double alpha) {
  const auto& b = g.model->body;
  const double phi_thigh = alpha + g.posture.stance_knee_flexion_rad;
  return g.start.ankle_m - leg_vector(phi_thigh, b.segment[model::thigh_of(g.stance)].length_m) -
         leg_vector(alpha, b.segment[model::shank_of(g.stance)].length_m);
}

// The HC pose for one stance shank angle α: the swing thigh angle from condition (b) in
// closed form, then the CoM.
struct Pose {
  bool reach = false;             // the swing heel can reach the ground
  VecQd q = VecQd::Zero();
  Vector2d com = Vector2d::Zero();
  double theta = 0.0;             // CoM angle from the stance ankle
  double step = 0.0;              // S
  double phi_swing = 0.0;
};

Pose pose_at(const ContactGeometry& g, double alpha) {
  Pose p;
  const Vector2d hip = stance_hip(g, alpha);
  // heel = hip + R(φ) w = hip + cos φ w + sin φ ⊥w on the ground: A cos φ + B sin φ = c
  const Vector2d w_perp(-g.w.y(), g.w.x());
  const double A = g.n.dot(g.w), B = g.n.dot(w_perp), c = -g.n.dot(hip);
  const double rho = std::hypot(A, B);
  double ratio = c / rho;
  if (std::fabs(ratio) > 1.0 + 1e-12) return p;
  ratio = std::clamp(ratio, -1.0, 1.0);
  const double delta = std::atan2(B, A), spread = std::acos(ratio);
  const double phi1 = std::remainder(delta + spread, 2.0 * M_PI);
  const double phi2 = std::remainder(delta - spread, 2.0 * M_PI);
  // of the two roots, the one with the heel further forward along the ground
  const double fwd1 = g.t.dot(rotate(phi1, g.w)), fwd2 = g.t.dot(rotate(phi2, g.w));
  p.phi_swing = fwd1 >= fwd2 ? phi1 : phi2;
  p.reach = true;

  using namespace model;
  const ContactPosture& ps = g.posture;
  VecQd& q = p.q;
  q[kHipX] = hip.x();
  q[kHipY] = hip.y();
  q[kPhiTrunk] = ps.trunk_phi_rad;
  q[angle_coord(thigh_of(g.stance))] = alpha + ps.stance_knee_flexion_rad;
  q[angle_coord(shank_of(g.stance))] = alpha;
  q[angle_coord(foot_of(g.stance))] = g.flat_rad;
  q[angle_coord(thigh_of(g.swing))] = p.phi_swing;
  q[angle_coord(shank_of(g.swing))] = p.phi_swing - ps.swing_knee_flexion_rad;
  q[angle_coord(foot_of(g.swing))] = p.phi_swing - ps.swing_knee_flexion_rad + ps.swing_ankle_rad;

  p.com = com_position(*g.model, q);
  const Vector2d r = p.com - g.start.ankle_m;
  p.theta = std::atan2(r.x(), r.y());
  p.step = contact_point_position(*g.model, q, heel_of(g.swing)).x() -
           contact_point_position(*g.model, q, heel_of(g.stance)).x();
  return p;
}

// The interval of α searched: from kAlphaLowest up to where the swing heel stops reaching
// the ground (or a little past the top of the stance leg's arc when it always reaches).
struct AlphaRange {
  double lo = kAlphaLowest, hi = 0.0;
};

AlphaRange alpha_range(const ContactGeometry& g) {
  AlphaRange r;
  const double rho = g.w.norm();
  // the hip's height along the normal peaks at α_top (thigh and shank at their mean angle)
  const auto& b = g.model->body;
  const double Lt = b.segment[model::thigh_of(g.stance)].length_m;
  const double Ls = b.segment[model::shank_of(g.stance)].length_m;
  const double f = g.posture.stance_knee_flexion_rad;
  const double alpha_top = g.flat_rad - std::atan2(Lt * std::sin(f), Lt * std::cos(f) + Ls);
  const auto excess = [&](double a) { return g.n.dot(stance_hip(g, a)) - rho; };
  const double e_top = excess(alpha_top);
  if (e_top <= 0.0) {
    r.hi = alpha_top + kAlphaPastTop;
    return r;
  }
  // bisect for the last α below the top at which the heel still reaches (excess ≤ 0)
  double lo = r.lo, hi = alpha_top;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) <= 0.0 ? lo : hi) = mid;
  }
  r.hi = lo;
  return r;
}

void fill_from_pose(const ContactGeometry& g, const Pose& p, Reconstruction& out) {
  using namespace model;
  out.ok = true;
  out.message.clear();
  out.step_length_m = p.step;
  out.swing_thigh_rad = p.phi_swing;
  out.stance_thigh_rad = p.q[angle_coord(thigh_of(g.stance))];
  out.q_contact = p.q;
  out.com_contact_m = p.com;
  out.theta_contact_rad = p.theta;
  const Vector2d r0 = g.start.com_m - g.start.ankle_m;
  out.pendulum_length_m = r0.norm();
  out.theta0_rad = std::atan2(r0.x(), r0.y());
  out.com_distance_mismatch_m = (p.com - g.start.ankle_m).norm() - out.pendulum_length_m;
  out.swing_ball_gap_m = g.n.dot(contact_point_position(*g.model, p.q, ball_of(g.swing)));
}

Reconstruction failure(const std::string& where, const std::string& why) {
  Reconstruction r;
  r.ok = false;
  r.message = where + ": " + why;
  return r;
}

// Validation of what every entry point shares; empty when fine.
std::string check_start(const model::Model& m, const SwingStart& s) {
  if (s.stance_side != model::kRight && s.stance_side != model::kLeft)
    return "stance_side " + std::to_string(s.stance_side) + " is neither kRight (0) nor kLeft (1)";
  if (!s.ankle_m.allFinite() || !s.com_m.allFinite())
    return "swing start has a non-finite ankle or CoM position";
  const Vector2d r = s.com_m - s.ankle_m;
  if (!(r.y() > 0.0)) return "the CoM (y " + fmt_num(s.com_m.y()) + " m) is not above the stance ankle (y " +
                             fmt_num(s.ankle_m.y()) + " m): no inverted pendulum";
  if (!(m.gravity_m_per_s2 > 0.0)) return "gravity must be positive";
  return {};
}

struct PendulumSetup {
  double theta0 = 0.0, length = 0.0, k = 0.0;  // k = g/l
};

PendulumSetup pendulum_setup(const model::Model& m, const SwingStart& s) {
  PendulumSetup p;
  const Vector2d r = s.com_m - s.ankle_m;
  p.length = r.norm();
  p.theta0 = std::atan2(r.x(), r.y());
  p.k = m.gravity_m_per_s2 / p.length;
  return p;
}

}  // namespace

// --- building blocks ---------------------------------------------------------------------------

PendulumState integrate_pendulum(const PendulumState& initial, double g_over_l_per_s2,
                                 double duration_s, double step_s) {
  return integrate_with_sens(initial, g_over_l_per_s2, duration_s, step_s, nullptr);
}

Reconstruction solve_contact_for_angle(const model::Model& model, const SwingStart& start,
                                       const ContactPosture& posture, double theta_contact_rad) {
  static const std::string kWhere = "gait::solve_contact_for_angle";
  if (const std::string e = check_start(model, start); !e.empty()) return failure(kWhere, e);
  if (!std::isfinite(theta_contact_rad)) return failure(kWhere, "non-finite CoM angle");
  const ContactGeometry g = make_geometry(model, start, posture);
  const AlphaRange ar = alpha_range(g);
  const Pose plo = pose_at(g, ar.lo), phi = pose_at(g, ar.hi);
  if (!plo.reach || !phi.reach)
    return failure(kWhere, "the swing heel cannot reach the ground in any stance-leg posture");
  // Θ(α) decreases with α (a stance leg further behind carries the body forward)
  const double flo = plo.theta - theta_contact_rad, fhi = phi.theta - theta_contact_rad;
  if (fhi > 0.0)
    return failure(kWhere, "CoM angle " + fmt_num(theta_contact_rad * kRadToDeg) +
                               " deg at heel contact is too far back: with the swing heel on the ground "
                               "the CoM is at least " + fmt_num(phi.theta * kRadToDeg) +
                               " deg ahead of the stance ankle");
  if (flo < 0.0)
    return failure(kWhere, "CoM angle " + fmt_num(theta_contact_rad * kRadToDeg) +
                               " deg at heel contact is out of reach (at most " +
                               fmt_num(plo.theta * kRadToDeg) + " deg with the legs spread fully)");
  Pose p;
  const double alpha = illinois_root(
      [&](double a) {
        p = pose_at(g, a);
        return p.reach ? p.theta - theta_contact_rad : -1.0;
      },
      ar.lo, flo, ar.hi, fhi, 1e-15, 1e-15);
  p = pose_at(g, alpha);
  if (!p.reach || std::fabs(p.theta - theta_contact_rad) > 1e-10)
    return failure(kWhere, "no heel-contact configuration found for CoM angle " +
                               fmt_num(theta_contact_rad * kRadToDeg) + " deg");
  Reconstruction out;
  fill_from_pose(g, p, out);
  return out;
}

Reconstruction solve_contact_for_step_length(const model::Model& model, const SwingStart& start,
                                             const ContactPosture& posture, double step_length_m) {
  static const std::string kWhere = "gait::solve_contact_for_step_length";
  if (const std::string e = check_start(model, start); !e.empty()) return failure(kWhere, e);
  if (!std::isfinite(step_length_m)) return failure(kWhere, "non-finite step length");
  const ContactGeometry g = make_geometry(model, start, posture);
  const AlphaRange ar = alpha_range(g);
  const Pose plo = pose_at(g, ar.lo), phi = pose_at(g, ar.hi);
  if (!plo.reach || !phi.reach)
    return failure(kWhere, "the swing heel cannot reach the ground in any stance-leg posture");
  // S(α) decreases with α
  const double flo = plo.step - step_length_m, fhi = phi.step - step_length_m;
  if (fhi > 0.0)
    return failure(kWhere, "step length " + fmt_num(step_length_m) +
                               " m is too short: with this posture the swing heel lands at least " +
                               fmt_num(phi.step) + " m ahead of the stance heel");
  if (flo < 0.0)
    return failure(kWhere, "step length " + fmt_num(step_length_m) +
                               " m is out of reach: at most " + fmt_num(plo.step) +
                               " m with this heel-contact posture");
  Pose p;
  const double alpha = illinois_root(
      [&](double a) {
        p = pose_at(g, a);
        return p.reach ? p.step - step_length_m : -1.0;
      },
      ar.lo, flo, ar.hi, fhi, 1e-15, 1e-15);
  p = pose_at(g, alpha);
  if (!p.reach || std::fabs(p.step - step_length_m) > 1e-10)
    return failure(kWhere, "no heel-contact configuration found for step length " +
                               fmt_num(step_length_m) + " m");
  Reconstruction out;
  fill_from_pose(g, p, out);
  return out;
}

// --- swing starts ------------------------------------------------------------------------------

SwingStart swing_start_from_state(const model::Model& model, const model::VecQd& q,
                                  const model::VecQd& qd, int stance_side) {
  SwingStart s;
  s.stance_side = stance_side;
  const auto k = model::kinematics(model.body, q);
  s.ankle_m = k.origin[model::foot_of(stance_side)];
  s.com_m = model::com_position(model, q);
  s.com_vx_m_per_s = model::com_velocity(model, q, qd).x();
  return s;
}

SwingStart swing_start_predicted_at_toe_off(const model::Model& model, const model::VecQd& q,
                                            const model::VecQd& qd, int front_side,
                                            double double_support_time_s) {
  SwingStart s;
  s.stance_side = front_side;
  // the front foot rotates down about its heel: its ankle once flat
  const Vector2d heel = model::contact_point_position(model, q, model::heel_of(front_side));
  s.ankle_m = heel - rotate(std::atan(model.ground.slope), to_eigen(model.body.foot.heel_local_m));
  // the CoM carried on at its current horizontal velocity, same height
  const Vector2d v = model::com_velocity(model, q, qd);
  s.com_m = model::com_position(model, q) + Vector2d(v.x() * double_support_time_s, 0.0);
  s.com_vx_m_per_s = v.x();
  return s;
}

// --- the three pairings ------------------------------------------------------------------------

Reconstruction reconstruct_step_length(const model::Model& model, const SwingStart& start,
                                       const ContactPosture& posture, double step_time_s,
                                       double push_off_speed_m_per_s,
                                       const ReconstructionSettings& settings) {
  static const std::string kWhere = "gait::reconstruct_step_length";
  if (const std::string e = check_start(model, start); !e.empty()) return failure(kWhere, e);
  if (!(step_time_s > 0.0) || !std::isfinite(step_time_s))
    return failure(kWhere, "step time " + fmt_num(step_time_s) + " s must be positive");
  if (!std::isfinite(push_off_speed_m_per_s)) return failure(kWhere, "non-finite push-off speed");
  const PendulumSetup ps = pendulum_setup(model, start);
  const PendulumState s0{ps.theta0, push_off_speed_m_per_s / (ps.length * std::cos(ps.theta0))};
  const PendulumState sT = integrate_pendulum(s0, ps.k, step_time_s, settings.pendulum_step_s);
  if (!(std::fabs(sT.theta_rad) < 0.5 * M_PI))
    return failure(kWhere, "the pendulum falls to the ground within T = " + fmt_num(step_time_s) +
                               " s (CoM angle " + fmt_num(sT.theta_rad * kRadToDeg) + " deg)");
  Reconstruction out = solve_contact_for_angle(model, start, posture, sT.theta_rad);
  out.step_time_s = step_time_s;
  out.push_off_speed_m_per_s = push_off_speed_m_per_s;
  if (!out.ok) out.message = kWhere + " (T " + fmt_num(step_time_s) + " s, V " +
                             fmt_num(push_off_speed_m_per_s) + " m/s): " + out.message;
  return out;
}

Reconstruction reconstruct_step_time(const model::Model& model, const SwingStart& start,
                                     const ContactPosture& posture, double step_length_m,
                                     double push_off_speed_m_per_s,
                                     const ReconstructionSettings& settings) {
  static const std::string kWhere = "gait::reconstruct_step_time";
  if (const std::string e = check_start(model, start); !e.empty()) return failure(kWhere, e);
  if (!std::isfinite(push_off_speed_m_per_s)) return failure(kWhere, "non-finite push-off speed");
  // the request, for messages: built only on failure (App. B runs at every swing sample)
  const auto req = [&] { return " (S " + fmt_num(step_length_m) + " m, V " + fmt_num(push_off_speed_m_per_s) + " m/s)"; };
  Reconstruction out = solve_contact_for_step_length(model, start, posture, step_length_m);
  out.push_off_speed_m_per_s = push_off_speed_m_per_s;
  if (!out.ok) {
    if (settings.describe_failures) out.message = kWhere + req() + ": " + out.message;
    return out;
  }
  out.contact_posture_found = true;
  const double target = out.theta_contact_rad;
  const PendulumSetup ps = pendulum_setup(model, start);
  const double k = ps.k, h = settings.pendulum_step_s;
  PendulumState s{ps.theta0, push_off_speed_m_per_s / (ps.length * std::cos(ps.theta0))};
  double f = s.theta_rad - target;
  // step until θ − θ_HC changes sign, then find the crossing inside that step on the same
  // partial RK4 step integrate_pendulum takes
  double T = -1.0;
  for (long n = 0; static_cast<double>(n) * h < settings.max_step_time_s; ++n) {
    const PendulumState s1 = rk4_step(s, k, h);
    const double f1 = s1.theta_rad - target;
    if (f1 == 0.0 || (f1 > 0.0) != (f > 0.0)) {
      const double tau = (f == 0.0) ? 0.0
                         : (f1 == 0.0)
                             ? h
                             : illinois_root([&](double x) { return rk4_step(s, k, x).theta_rad - target; },
                                             0.0, f, h, f1, 1e-17, 1e-16);
      T = static_cast<double>(n) * h + tau;
      break;
    }
    // once moving away from the target on its own side of the top, it never returns
    if ((f1 < 0.0 && s1.theta_dot_rad_per_s <= 0.0 && s1.theta_rad <= 0.0) ||
        (f1 > 0.0 && s1.theta_dot_rad_per_s >= 0.0 && s1.theta_rad >= 0.0))
      break;
    s = s1;
    f = f1;
  }
  if (T < 0.0 || T > settings.max_step_time_s) {
    out.ok = false;
    if (!settings.describe_failures) return out;
    const bool past = ps.theta0 > target;
    out.message = kWhere + req() + ": the CoM does not reach its heel-contact angle " +
                  fmt_num(target * kRadToDeg) + " deg within " + fmt_num(settings.max_step_time_s) +
                  " s (" + (past ? "it is already past it at push-off, at " + fmt_num(ps.theta0 * kRadToDeg) +
                                       " deg: step length too short"
                                 : std::string("push-off speed too low for this step length")) + ")";
    return out;
  }
  out.step_time_s = T;
  if (T < settings.min_step_time_s) {
    out.ok = false;
    if (settings.describe_failures)
      out.message = kWhere + req() + ": step time " + fmt_num(T) + " s is below the minimum " +
                    fmt_num(settings.min_step_time_s) + " s (push-off speed too high for this step length)";
  }
  return out;
}

Reconstruction reconstruct_push_off_speed(const model::Model& model, const SwingStart& start,
                                          const ContactPosture& posture, double step_length_m,
                                          double step_time_s,
                                          const ReconstructionSettings& settings) {
  static const std::string kWhere = "gait::reconstruct_push_off_speed";
  if (const std::string e = check_start(model, start); !e.empty()) return failure(kWhere, e);
  if (!(step_time_s > 0.0) || !std::isfinite(step_time_s))
    return failure(kWhere, "step time " + fmt_num(step_time_s) + " s must be positive");
  const auto req = [&] { return " (S " + fmt_num(step_length_m) + " m, T " + fmt_num(step_time_s) + " s)"; };
  Reconstruction out = solve_contact_for_step_length(model, start, posture, step_length_m);
  out.step_time_s = step_time_s;
  if (!out.ok) {
    out.message = kWhere + req() + ": " + out.message;
    return out;
  }
  const double target = out.theta_contact_rad;
  const PendulumSetup ps = pendulum_setup(model, start);
  const double k = ps.k, h = settings.pendulum_step_s, T = step_time_s;
  // F(θ̇₀) = θ(T; θ̇₀) − θ_HC, increasing while |θ| < π/2
  const auto F = [&](double w0, double* dF) {
    PendulumSens sens;
    const PendulumState sT = integrate_with_sens({ps.theta0, w0}, k, T, h, dF ? &sens : nullptr);
    if (dF) *dF = sens.dtheta;
    return sT.theta_rad - target;
  };
  // Newton from the linearized pendulum's answer, θ(T) = θ₀ cosh ωT + (θ̇₀/ω) sinh ωT, on the
  // exact sensitivity of the discrete integrator; safeguarded by the bracket the iterates
  // build (bisection inside it, doubling steps until it closes)
  const double om = std::sqrt(k);
  double x = om * (target - ps.theta0 * std::cosh(om * T)) / std::sinh(om * T);
  constexpr double kMaxRate = 50.0;  // rad/s: far beyond any walking push-off
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double lo = -kInf, hi = kInf, expand = 0.25;
  bool converged = false;
  for (int it = 0; it < 100 && std::fabs(x) <= kMaxRate; ++it) {
    double dF = 0.0;
    const double fx = F(x, &dF);
    if (std::fabs(fx) <= 1e-14) {
      converged = true;
      break;
    }
    (fx < 0.0 ? lo : hi) = x;
    double xn = x - fx / dF;
    if (!(dF > 0.0) || !(xn > lo && xn < hi)) {
      if (std::isfinite(lo) && std::isfinite(hi)) {
        xn = 0.5 * (lo + hi);
      } else {
        xn = fx < 0.0 ? x + expand : x - expand;
        expand *= 2.0;
      }
    }
    const double dx = std::fabs(xn - x);
    x = xn;
    if (dx <= 1e-14 * std::max(1.0, std::fabs(x))) {
      converged = std::fabs(F(x, nullptr)) <= 1e-10;
      break;
    }
  }
  if (!converged) {
    out.ok = false;
    out.message = kWhere + req() + ": no push-off speed brings the CoM to its heel-contact angle " +
                  fmt_num(target * kRadToDeg) + " deg in T (Newton on the pendulum did not converge)";
    return out;
  }
  out.push_off_speed_m_per_s = x * ps.length * std::cos(ps.theta0);
  return out;
}

}  // namespace biped::gait
