// Plant tests: physics invariants and the contact model of App. A, integrated by CVODE.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/dynamics.hpp"
#include "plant/plant.hpp"

using namespace biped;
using model::kNq;

namespace {

double total_energy(const model::Model& m, const plant::PlantState& s, const model::PlantInput& in) {
  const model::VecQd q = s.x.head<kNq>();
  const model::VecQd qd = s.x.tail<kNq>();
  return model::kinetic_energy_segments(m, q, qd) + model::potential_energy(m, q, in);
}

// A tumbling state: standing posture in the air with random angular velocities.
plant::PlantState tumbling_state(const model::Model& m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), vel(-3.0, 3.0);
  model::VecQd q = model::standing_posture(m, 1.0);
  model::VecQd qd = model::VecQd::Zero();
  for (int i = model::kPhiTrunk; i < kNq; ++i) { q[i] = ang(rng); qd[i] = vel(rng); }
  qd[model::kHipX] = vel(rng);
  qd[model::kHipY] = vel(rng);
  return plant::make_state(m, q, qd);
}

model::Model conservative_model() {
  model::Model m = model::default_model();
  m.contact.enabled = false;
  m.joint_damping = false;
  m.joint_stops = false;
  return m;
}

// Max relative energy drift over `duration` s of tumbling at the given tolerance.
double energy_drift(double rtol, double duration, unsigned seed) {
  const model::Model m = conservative_model();
  plant::IntegratorSettings st;
  st.relative_tolerance = rtol;
  st.absolute_tolerance = rtol * 1e-2;
  plant::Plant p(m, st);
  plant::PlantState s = tumbling_state(m, seed);
  const model::PlantInput in;
  const double e0 = total_energy(m, s, in);
  const double scale = model::kinetic_energy_segments(m, s.x.head<kNq>(), s.x.tail<kNq>());
  double drift = 0.0;
  for (int k = 0; k < static_cast<int>(duration / 0.01); ++k) {
    EXPECT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk) << p.last_error();
    drift = std::fmax(drift, std::fabs(total_energy(m, s, in) - e0) / scale);
  }
  return drift;
}

// Stiff joints about the current posture: the body becomes (nearly) a rigid body.
model::Model stiff_model(double slope, double friction, const model::VecQd& q) {
  model::Model m = model::default_model();
  m.ground.slope = slope;
  m.contact.friction = friction;
  m.joint_stops = false;
  for (int j = 0; j < model::kNumJoints; ++j) {
    m.joints[j].passive = {2e4, 500.0};
    m.joints[j].neutral_rad = model::joint_angle(q, j);
  }
  return m;
}

// Standing posture with both feet flat on the slope (ankles dorsiflexed by atan r), soles
// `clearance` above it.
model::VecQd slope_posture(const model::Model& m, double slope, double penetration) {
  model::VecQd q = model::standing_posture(m, 0.0);
  const double a = std::atan(slope);
  q[model::kPhiFootR] = q[model::kPhiFootL] = a;
  // lift the body so that the lower of heel and ball sits exactly `penetration` in the ground
  double gap_min = 1e9;
  for (int c = 0; c < model::kNumContacts; ++c) {
    const Eigen::Vector2d p = model::contact_point_position(m, q, c);
    const double gap = (p.y() - slope * p.x()) / std::sqrt(1 + slope * slope);
    gap_min = std::fmin(gap_min, gap);
  }
  q[model::kHipY] -= (gap_min + penetration) * std::sqrt(1 + slope * slope);
  return q;
}

}  // namespace

// CVODE keeps each step's local error below rtol·|x| + atol; over 1.5 s (≈ 9000 steps at
// rtol 1e-9) the measured energy error is 10–50 × rtol relative to the initial kinetic
// energy (seeds 1–3: 8e-9, 4.5e-8, 1e-8). The bound 1e-6 leaves a margin of 20. The error
// must be the integrator's, not a modelling loss: at rtol 1e-7 it must be ≥ 10× larger
// (measured ≈ 60–90×), as a convergent integrator's is.
TEST(PlantEnergy, ConservedWhenNothingDissipates) {
  for (unsigned seed : {1u, 2u, 3u}) {
    const double tight = energy_drift(1e-9, 1.5, seed);
    EXPECT_LT(tight, 1e-6) << "seed " << seed;
    const double loose = energy_drift(1e-7, 1.5, seed);
    EXPECT_GT(loose, 10.0 * tight) << "seed " << seed;
  }
}

TEST(PlantMomentum, LinearMomentumConservedWithoutGravity) {
  model::Model m = conservative_model();
  m.gravity_m_per_s2 = 0.0;
  plant::IntegratorSettings st;
  st.relative_tolerance = 1e-10;
  st.absolute_tolerance = 1e-12;
  plant::Plant p(m, st);
  plant::PlantState s = tumbling_state(m, 7);
  const model::PlantInput in;
  const Eigen::Vector2d p0 = model::linear_momentum(m, s.x.head<kNq>(), s.x.tail<kNq>());
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
    const Eigen::Vector2d pk = model::linear_momentum(m, s.x.head<kNq>(), s.x.tail<kNq>());
    EXPECT_LT((pk - p0).norm(), 1e-6 * (1.0 + p0.norm())) << "t = " << s.t_s;
  }
}

// In the air the only external force is gravity, which has no moment about the centre of
// mass: the body's angular momentum about its CoM stays what it was, whatever the joints'
// torques, springs, dampers and stops (all internal) do, while the segments trade theirs.
TEST(PlantMomentum, AngularMomentumAboutTheComConservedInFlight) {
  model::Model m = model::default_model();
  m.contact.enabled = false;
  plant::IntegratorSettings st;
  st.relative_tolerance = 1e-10;
  st.absolute_tolerance = 1e-12;
  plant::Plant p(m, st);
  plant::PlantState s = tumbling_state(m, 11);
  model::PlantInput in;
  for (int j = 0; j < model::kNumJoints; ++j) in.torque_Nm[j] = 20.0 * (j % 3 == 0 ? 1.0 : -0.5) * (j < 3 ? 1 : -1);
  const double L0 = model::angular_momentum_about_com(m, s.x.head<kNq>(), s.x.tail<kNq>());
  const double trunk0 = m.body.segment[model::kTrunk].inertia_kgm2 * s.x[kNq + model::kPhiTrunk];
  double trunk_change = 0.0;
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
    const double Lk = model::angular_momentum_about_com(m, s.x.head<kNq>(), s.x.tail<kNq>());
    EXPECT_NEAR(Lk, L0, 1e-6 * (1.0 + std::fabs(L0))) << "t = " << s.t_s;
    trunk_change = std::fmax(trunk_change, std::fabs(m.body.segment[model::kTrunk].inertia_kgm2 *
                                                         s.x[kNq + model::kPhiTrunk] - trunk0));
  }
  EXPECT_GT(trunk_change, 0.5);  // the trunk's own spin does change: the segments trade
  EXPECT_GT(std::fabs(L0), 1.0);
  // Its sign and size on a rigid rotation: every segment angle at rate ω (counter-clockwise),
  // the hip moving as it likes: L = ω Σ (I_i + m_i |p_i − c|²), whatever the translation.
  const model::VecQd q = model::standing_posture(m, 0.0);
  model::VecQd qd = model::VecQd::Zero();
  for (int i = model::kPhiTrunk; i < kNq; ++i) qd[i] = 2.0;
  qd[model::kHipX] = 1.3;
  qd[model::kHipY] = -0.4;
  const Eigen::Vector2d c = model::com_position(m, q);
  double inertia = 0.0;
  const auto k = model::kinematics(m.body, q);
  for (int i = 0; i < model::kNumSegments; ++i) {
    const auto& sp = m.body.segment[i];
    const Eigen::Vector2d pi = model::point_jacobian(m.body, k, model::VecQd::Zero().eval(), i, sp.com_local_m).p;
    inertia += sp.inertia_kgm2 + sp.mass_kg * (pi - c).squaredNorm();
  }
  EXPECT_NEAR(model::angular_momentum_about_com(m, q, qd), 2.0 * inertia, 1e-9 * inertia);
  EXPECT_GT(inertia, 10.0);  // about 80 kg × (0.5 m)²: the standing body about its CoM
}

// Quiet standing with the joints held stiff: after settling, the vertical ground reaction
// forces carry body weight and each point's penetration follows the spring law F = K_gy d.
TEST(PlantStanding, GroundReactionCarriesBodyWeight) {
  const model::VecQd q0 = model::standing_posture(model::default_model(), 0.01);
  const model::Model m = stiff_model(0.0, 0.5, q0);
  plant::Plant p(m, plant::IntegratorSettings{});
  plant::PlantState s = plant::make_state(m, q0, model::VecQd::Zero());
  const model::PlantInput in;
  for (int k = 0; k < 150; ++k) ASSERT_EQ(p.advance(s, in, 0.01).status, plant::AdvanceStatus::kOk);
  const auto terms = plant::evaluate_terms(m, s, in);
  const double weight = m.body.total_mass_kg() * m.gravity_m_per_s2;
  double fy = 0.0;
  for (int c = 0; c < model::kNumContacts; ++c) {
    ASSERT_NE(s.contact.mode[c], model::ContactMode::kAir) << c;
    fy += terms.contact[c].fy;
    EXPECT_NEAR(terms.contact[c].normal, -m.contact.stiffness_y_N_per_m * terms.contact[c].gap,
                1e-3 * terms.contact[c].normal) << model::kContactNames[c];
  }
  EXPECT_NEAR(fy, weight, 0.005 * weight);
  // the heel and ball share the load by the lever rule about the centre of mass
  const Eigen::Vector2d com = model::com_position(m, s.x.head<kNq>());
  const double xh = model::contact_point_position(m, s.x.head<kNq>(), model::kHeelR).x();
  const double xb = model::contact_point_position(m, s.x.head<kNq>(), model::kBallR).x();
  const double heel_share = (terms.contact[model::kHeelR].normal + terms.contact[model::kHeelL].normal) / fy;
  EXPECT_NEAR(heel_share, (xb - com.x()) / (xb - xh), 0.01);
}

// On a slope of direction coefficient r a resting foot sticks when r < μ and slides when
// r > μ (Coulomb). We keep r = 0.2 and vary μ around it. A rigid foot may micro-slip at its
// lightly loaded ball while the load redistributes; what must hold is that, once settled,
// the foot does not move (r < μ) or keeps sliding (r > μ).
namespace {
struct SlopeOutcome {
  double late_motion_m = 0.0;  // heel displacement between t = 0.4 s and t = 0.8 s
  bool all_stick_at_end = false;
  int stick_to_slide = 0;
};
SlopeOutcome rest_on_slope(double slope, double friction) {
  const model::Model base = model::default_model();
  const model::VecQd q0 = slope_posture(base, slope, 2.5e-4);
  const model::Model m = stiff_model(slope, friction, q0);
  plant::Plant p(m, plant::IntegratorSettings{});
  plant::PlantState s = plant::make_state(m, q0, model::VecQd::Zero());
  const model::PlantInput in;
  plant::EventBuffer ev;
  SlopeOutcome out;
  Eigen::Vector2d heel_mid = Eigen::Vector2d::Zero();
  for (int k = 0; k < 80; ++k) {
    ev.clear();
    EXPECT_EQ(p.advance(s, in, 0.01, &ev).status, plant::AdvanceStatus::kOk) << p.last_error();
    for (int e = 0; e < ev.count; ++e)
      if (ev.events[e].from == model::ContactMode::kStick && ev.events[e].to != model::ContactMode::kAir)
        ++out.stick_to_slide;
    if (k == 39) heel_mid = model::contact_point_position(m, s.x.head<kNq>(), model::kHeelR);
  }
  out.late_motion_m = (model::contact_point_position(m, s.x.head<kNq>(), model::kHeelR) - heel_mid).norm();
  out.all_stick_at_end = true;
  for (int c = 0; c < model::kNumContacts; ++c)
    out.all_stick_at_end = out.all_stick_at_end && s.contact.mode[c] == model::ContactMode::kStick;
  return out;
}
}  // namespace

TEST(PlantFriction, FootSticksOnSlopeBelowFrictionCoefficient) {
  const SlopeOutcome o = rest_on_slope(0.2, 0.3);
  EXPECT_TRUE(o.all_stick_at_end);
  // settled: the heel spring holds F_t ≈ 75 N, a 0.75 mm deflection that no longer changes
  EXPECT_LT(o.late_motion_m, 1e-4) << "heel moved " << o.late_motion_m << " m after settling with r < mu";
}

TEST(PlantFriction, FootSlidesOnSlopeAboveFrictionCoefficient) {
  const SlopeOutcome o = rest_on_slope(0.2, 0.1);
  EXPECT_GT(o.stick_to_slide, 0);
  EXPECT_FALSE(o.all_stick_at_end);
  // Coulomb sliding down the slope: a = g (sin α − μ cos α) ≈ 0.96 m/s², so ≈ 0.23 m between
  // 0.4 and 0.8 s from rest at 0.4 s already moving; require several centimetres
  EXPECT_GT(o.late_motion_m, 0.05) << "heel moved only " << o.late_motion_m << " m with r > mu";
}

// A standing body sliding forward on level ground decelerates at μ g and each point sticks
// where its velocity crosses zero; the anchor is set there. (The body is compliant, so it
// pitches a little and the heels stop before the balls.) μ = 0.05 keeps the friction
// torque about the centre of mass (μ m g h ≈ 39 N m) below the gravity torque that keeps the
// feet flat (≈ m g × half a foot ≈ 78 N m), so the body translates instead of tipping.
TEST(PlantFriction, SlideToStickWhereVelocityCrossesZero) {
  const model::Model base = model::default_model();
  const model::VecQd q0 = slope_posture(base, 0.0, 2.5e-4);
  const model::Model m = stiff_model(0.0, 0.05, q0);
  plant::Plant p(m, plant::IntegratorSettings{});
  model::VecQd qd = model::VecQd::Zero();
  const double v0 = 0.05;
  qd[model::kHipX] = v0;
  plant::PlantState s = plant::make_state(m, q0, qd);
  for (int c = 0; c < model::kNumContacts; ++c) {
    ASSERT_EQ(s.contact.mode[c], model::ContactMode::kStick);
    s.contact.mode[c] = model::ContactMode::kSlideForward;
  }
  const model::PlantInput in;
  plant::EventBuffer ev;
  int sticks = 0;
  while (s.t_s < 0.3 && sticks < 4) {
    ev.clear();
    const auto r = p.advance(s, in, 0.3 - s.t_s, &ev, /*stop_at_event=*/true);
    ASSERT_EQ(r.status, plant::AdvanceStatus::kOk) << p.last_error();
    if (!r.stopped_at_event) break;
    for (int i = 0; i < ev.count; ++i) {
      const auto& e = ev.events[i];
      if (e.to != model::ContactMode::kStick) continue;
      ++sticks;
      const model::VecQd q = s.x.head<kNq>();
      const model::VecQd qdv = s.x.tail<kNq>();
      const Eigen::Vector2d v = model::contact_point_velocity(m, q, qdv, e.point);
      const Eigen::Vector2d pos = model::contact_point_position(m, q, e.point);
      EXPECT_LT(std::fabs(v.x()), 1e-4 * v0) << "point " << e.point << " at t = " << e.t_s;
      EXPECT_DOUBLE_EQ(s.contact.anchor_x[e.point], pos.x());
      if (sticks == 1) {
        // until the first point stops, all four slide: the centre of mass decelerates by
        // Σ F_t / m = μ Σ F_n / m ≈ μ g (within 3 %: the normal forces oscillate a little)
        const double v_com = model::com_velocity(m, q, qdv).x();
        EXPECT_NEAR(v0 - v_com, 0.05 * 9.81 * e.t_s, 0.03 * 0.05 * 9.81 * e.t_s);
      }
    }
  }
  EXPECT_EQ(sticks, 4);
}

// set_no_touch_down: points in the air pass through the ground (no touch-down, no force);
// without it the same drop lands. The prediction's swing foot (controller option
// swing_foot_predicted_in_air) relies on it.
TEST(PlantNoTouchDown, MaskedPointsPassThroughTheGround) {
  const model::VecQd q0 = model::standing_posture(model::default_model(), 0.01);
  const model::Model m = stiff_model(0.0, 0.5, q0);
  const model::PlantInput in;
  for (const bool masked : {false, true}) {
    plant::Plant p(m, plant::IntegratorSettings{});
    if (masked) p.set_no_touch_down({true, true, true, true});
    plant::PlantState s = plant::make_state(m, q0, model::VecQd::Zero());
    plant::EventBuffer ev;
    for (int k = 0; k < 20; ++k) ASSERT_EQ(p.advance(s, in, 0.01, &ev).status, plant::AdvanceStatus::kOk);
    const double heel_y = model::contact_point_position(m, s.x.head<kNq>(), model::kHeelR).y();
    if (masked) {
      EXPECT_EQ(ev.count, 0);
      for (int c = 0; c < model::kNumContacts; ++c) EXPECT_EQ(s.contact.mode[c], model::ContactMode::kAir) << c;
      EXPECT_LT(heel_y, -0.05);  // 0.2 s of free fall from 1 cm: ~0.19 m down
    } else {
      EXPECT_GT(ev.count, 0);
      EXPECT_GT(heel_y, -0.01);
    }
  }
}

// contact.normal_damper_pulls (Eq. A1 unclamped): a stiff body standing 0.25 mm deep, thrown
// upward at 0.3 m/s, leaves the ground. The damper's D_gy v = 3000 N exceeds the springs'
// K_gy d = 250 N per point at once, so the unclamped law pulls every point until it is out
// (an impulse of about (D_gy v − K_gy d / 2) · d / v per point), and the body leaves slower;
// the clamped law never pulls, and the body leaves at the speed the springs give it. Both
// run without stick–slide chattering (friction on |F_n|: the few events are the lift-offs).
namespace {
struct LiftOff {
  double min_normal_N = 1e9;
  double com_vy_m_per_s = 0.0;  // once every point is in the air
  int events = 0;
};
LiftOff throw_up(bool pulls) {
  const model::Model base = model::default_model();
  const model::VecQd q0 = slope_posture(base, 0.0, 2.5e-4);
  model::Model m = stiff_model(0.0, 0.5, q0);
  m.contact.normal_damper_pulls = pulls;
  plant::Plant p(m, plant::IntegratorSettings{});
  model::VecQd qd = model::VecQd::Zero();
  qd[model::kHipY] = 0.3;
  plant::PlantState s = plant::make_state(m, q0, qd);
  const model::PlantInput in;
  LiftOff out;
  for (int k = 0; k < 200; ++k) {
    const auto r = p.advance(s, in, 1e-5);
    EXPECT_EQ(r.status, plant::AdvanceStatus::kOk) << p.last_error();
    out.events += r.events;
    const auto terms = plant::evaluate_terms(m, s, in);
    bool airborne = true;
    for (int c = 0; c < model::kNumContacts; ++c) {
      if (s.contact.mode[c] == model::ContactMode::kAir) continue;
      airborne = false;
      out.min_normal_N = std::fmin(out.min_normal_N, terms.contact[c].normal);
    }
    if (airborne) {
      out.com_vy_m_per_s = model::com_velocity(m, s.x.head<kNq>(), s.x.tail<kNq>()).y();
      return out;
    }
  }
  ADD_FAILURE() << "still on the ground after 2 ms";
  return out;
}
}  // namespace

TEST(PlantContact, UnclampedNormalDamperPullsAtLiftOff) {
  const LiftOff clamped = throw_up(false), pulls = throw_up(true);
  EXPECT_GE(clamped.min_normal_N, 0.0);
  EXPECT_LT(pulls.min_normal_N, -1000.0);  // −D_gy v + K_gy d ≈ −2750 N at the start
  EXPECT_GT(clamped.com_vy_m_per_s, 0.2);
  // the suction's impulse, estimated at the initial speed (the speed falls while it pulls, so
  // the estimate is low): 4 points × (D_gy v − K_gy d / 2) · d / v over the body's mass
  const model::Model m = model::default_model();
  const double d = 2.5e-4, v = 0.3;
  const double dv = 4.0 * (m.contact.damping_y_Ns_per_m * v - m.contact.stiffness_y_N_per_m * d / 2.0) * d / v /
                    m.body.total_mass_kg();
  EXPECT_NEAR(clamped.com_vy_m_per_s - pulls.com_vy_m_per_s, dv, 0.2 * dv);
  EXPECT_LE(clamped.events, 8);
  EXPECT_LE(pulls.events, 8);
}
