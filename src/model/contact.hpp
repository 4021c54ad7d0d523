#pragma once
// Foot–floor contact (App. A, Eqs. A1–A5; constants from App. C).
//
// Each contact point (heel and ball of each foot) is a soft constraint:
//
//   gap d = (p − p_ground(x))·n       (n the ground normal; d < 0 is penetration)
//   F_n = max(0, −K_gy d − D_gy v_n)                                     (A1, A4)
//   stick: F_t = −K_gx (p − p_anchor)·t − D_gx v_t                        (A2)
//   slide: F_t = −μ |F_n| σ,  σ = +1 sliding forward (v_t > 0), −1 backward (A3, A5)
//   F = F_n n + F_t t
//
// K_gx = 1e5 N/m, K_gy = 1e6 N/m, D_gx = 1e3 N s/m, D_gy = 1e4 N s/m, μ = 0.5.
// The normal force never pulls (the clamp at zero). On level ground n = (0, 1), t = (1, 0)
// and these are exactly the paper's vertical and horizontal forces.
//
// Option (`normal_damper_pulls`, off by default; DESIGN.md asks for the clamp): Eq. A1 as the
// paper writes it has no clamp, only the switch l(d) of A4, so while a point penetrates and
// moves up faster than K_gy |d| / D_gy its damper pulls it down (a suction at every lift-off,
// up to D_gy v_n). With the option F_n = −K_gy d − D_gy v_n whenever the point touches, and
// friction acts on |F_n|: A2's test, |F_gx / F_gy| ≤ μ, is on magnitudes already; A3's
// μ F_gy m(ẋ) would push a pulled point along its slide, so we take μ |F_gy| against it. A
// pulling point then neither pushes along its slide nor chatters between stick and slide.
// With the clamp |F_n| = F_n and nothing changes.
//
// Deviation (generalization): on a slope the spring acts along the ground normal and the
// friction along the tangent, not vertically and horizontally as written in App. A. With
// purely vertical and horizontal forces a foot could never slip on a slope whatever its
// steepness; with normal and tangent it sticks for r < μ and slides for r > μ.
//
// Discrete state (owned by the plant state, copied with it; never switched inside the
// right-hand side): the mode of each point (air, stick, slide forward, slide backward) and
// the stick anchor, the point where it came to rest. The plant's root functions switch:
//   air → slide (or stick if v_t = 0)   when d crosses 0 downward (touch-down)
//   stick/slide → air                  when d crosses 0 upward (lift-off)
//   stick → slide                      when |F_t| reaches μ F_n
//   slide → stick                      when v_t crosses 0 (anchor set there)
#include <cmath>

#include "model/body.hpp"

namespace biped::model {

enum class ContactMode : std::uint8_t { kAir = 0, kStick = 1, kSlideForward = 2, kSlideBackward = 3 };
const char* to_string(ContactMode m);

struct ContactParams {
  double stiffness_x_N_per_m = 1e5;   // K_gx (tangential)
  double stiffness_y_N_per_m = 1e6;   // K_gy (normal)
  double damping_x_Ns_per_m = 1e3;    // D_gx
  double damping_y_Ns_per_m = 1e4;    // D_gy
  double friction = 0.5;              // μ
  bool normal_damper_pulls = false;   // Eq. A1 unclamped (see above); false: F_n ≥ 0
  bool enabled = true;
};

// Ground profile y = f(x). Level ground and a constant slope r (the "direction coefficient":
// r = 0.1 is atan(0.1) = 5.7°).
struct Ground {
  double slope = 0.0;  // r
  double height_m(double x) const { return slope * x; }
  // Unit tangent (forward, uphill for r > 0) and unit normal (up).
  double tx() const { return 1.0 / std::sqrt(1.0 + slope * slope); }
  double ty() const { return slope / std::sqrt(1.0 + slope * slope); }
  double nx() const { return -ty(); }
  double ny() const { return tx(); }
};

// Forces of one contact point on the body, in world coordinates, and their parts.
template <typename T>
struct ContactForce {
  T fx{0.0}, fy{0.0};  // world
  T normal{0.0};       // F_n ≥ 0
  T tangential{0.0};   // F_t
  T gap{0.0};          // d
  T v_tangential{0.0}; // v_t
};

template <typename T>
inline T value_of(const T& x) { return x; }

// The contact force at world point (px, py) moving at (vx, vy), given its mode and anchor.
template <typename T>
inline ContactForce<T> contact_force(const ContactParams& c, const Ground& g, ContactMode mode,
                                     double anchor_x, double anchor_y, const T& px, const T& py,
                                     const T& vx, const T& vy) {
  ContactForce<T> f;
  const double tx = g.tx(), ty = g.ty(), nx = g.nx(), ny = g.ny();
  // gap along the normal from the ground line through (0, 0): f(x) = r x.
  f.gap = px * nx + py * ny;
  f.v_tangential = vx * tx + vy * ty;
  if (!c.enabled || mode == ContactMode::kAir) return f;
  const T vn = vx * nx + vy * ny;
  T fn = -c.stiffness_y_N_per_m * f.gap - c.damping_y_Ns_per_m * vn;
  if (!c.normal_damper_pulls && fn < 0.0) fn = T(0.0);
  T ft;
  if (mode == ContactMode::kStick) {
    const T s = (px - anchor_x) * tx + (py - anchor_y) * ty;
    ft = -c.stiffness_x_N_per_m * s - c.damping_x_Ns_per_m * f.v_tangential;
  } else {
    const double sigma = (mode == ContactMode::kSlideForward) ? 1.0 : -1.0;
    ft = -c.friction * sigma * (fn < 0.0 ? T(-fn) : fn);
  }
  f.normal = fn;
  f.tangential = ft;
  f.fx = fn * nx + ft * tx;
  f.fy = fn * ny + ft * ty;
  return f;
}

}  // namespace biped::model
