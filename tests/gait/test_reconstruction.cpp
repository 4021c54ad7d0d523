// Tests of the App. B reconstruction (gait/reconstruction.hpp).
//
//   * The pendulum integrator against the exact energy relation
//     θ̇² = θ̇₀² + (2g/l)(cos θ₀ − cos θ), with its h⁴ convergence, and for small angles
//     against the linear solution θ(t) = θ₀ cosh ωt + (θ̇₀/ω) sinh ωt.
//   * The solved heel-contact configuration: swing heel on the ground, CoM at the pendulum's
//     angle, knees, ankles, trunk and stance foot at their commanded values; level and r = 0.1.
//   * The three pairings invert one another; S grows with T and with V.
//   * Plausibility for the paper's basic gait (S 0.75 m, V_TO 1.25 m/s; the paper: T 0.42 s).
//   * Failures are statuses with messages.
//
// The swing start is built from a full-body configuration written here: stance foot flat on
// the ground, stance leg straight and leaning back by α₀ (its ankle ahead of the hip, so the
// CoM is behind the ankle), trunk upright, the swing leg just after toe-off (thigh −15°,
// knee flexed 35°, ankle plantarflexed 10°). α₀ = 0.1 rad was chosen before any T was
// computed, as "the CoM somewhat behind the stance ankle, hip near its standing height".
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "gait/reconstruction.hpp"

using namespace biped;
using model::VecQd;

namespace {

constexpr double kDeg = M_PI / 180.0;

Eigen::Vector2d leg_vector(double phi, double length_m) {
  return {length_m * std::sin(phi), -length_m * std::cos(phi)};
}

// A swing-start configuration with the stance foot flat on model.ground, the stance heel at
// ground abscissa heel_x.
VecQd swing_start_configuration(const model::Model& m, int stance, double alpha0_rad,
                                double heel_x = 0.0) {
  using namespace model;
  const int swing = 1 - stance;
  const auto& b = m.body;
  const double flat = std::atan(m.ground.slope);
  const Eigen::Vector2d heel(heel_x, m.ground.height_m(heel_x));
  const Eigen::Vector2d hl(b.foot.heel_local_m.x, b.foot.heel_local_m.y);
  const Eigen::Vector2d heel_rot(std::cos(flat) * hl.x() - std::sin(flat) * hl.y(),
                                 std::sin(flat) * hl.x() + std::cos(flat) * hl.y());
  const Eigen::Vector2d ankle = heel - heel_rot;
  const Eigen::Vector2d hip = ankle - leg_vector(alpha0_rad, b.segment[thigh_of(stance)].length_m) -
                              leg_vector(alpha0_rad, b.segment[shank_of(stance)].length_m);
  VecQd q = VecQd::Zero();
  q[kHipX] = hip.x();
  q[kHipY] = hip.y();
  q[kPhiTrunk] = 0.0;
  q[angle_coord(thigh_of(stance))] = alpha0_rad;
  q[angle_coord(shank_of(stance))] = alpha0_rad;
  q[angle_coord(foot_of(stance))] = flat;
  q[angle_coord(thigh_of(swing))] = -15.0 * kDeg;
  q[angle_coord(shank_of(swing))] = -50.0 * kDeg;
  q[angle_coord(foot_of(swing))] = -60.0 * kDeg;
  return q;
}

gait::SwingStart make_start(const model::Model& m, int stance = model::kRight, double alpha0 = 0.1) {
  const VecQd q = swing_start_configuration(m, stance, alpha0);
  return gait::swing_start_from_state(m, q, VecQd::Zero(), stance);
}

double gap(const model::Model& m, const Eigen::Vector2d& p) {
  return p.x() * m.ground.nx() + p.y() * m.ground.ny();
}

double com_angle(const Eigen::Vector2d& com, const Eigen::Vector2d& ankle) {
  return std::atan2(com.x() - ankle.x(), com.y() - ankle.y());
}

}  // namespace

// ---- the pendulum ----------------------------------------------------------------------------

// Energy: θ̇² − θ̇₀² − (2g/l)(cos θ₀ − cos θ) = 0 exactly. RK4's truncation error is
// O((ωh)⁴); at the default h = 1e-3 s over 1 s (ω ≈ 3.1 /s, θ grows to 2.3 rad) the residual
// measures 1e-11 and θ differs from an h = 1e-5 s solution by 3e-12 rad: asserted 1e-10 and
// 1e-10 (an order of magnitude of room for compilers and libm, none for a wrong scheme, whose
// error would be ~(ωh)² ~ 1e-5). The drift at h = 0.02 s and 0.01 s must fall by 2⁴ = 16
// (accepted 12…20: the asymptotic regime is reached only approximately).
TEST(ReconstructionPendulum, MatchesEnergyRelation) {
  const double k = 9.81 / 1.03, h = gait::ReconstructionSettings{}.pendulum_step_s;
  const gait::PendulumState s0{-0.15, 1.2};
  const auto residual = [&](double step) {
    const gait::PendulumState s = gait::integrate_pendulum(s0, k, 1.0, step);
    return s.theta_dot_rad_per_s * s.theta_dot_rad_per_s - s0.theta_dot_rad_per_s * s0.theta_dot_rad_per_s -
           2.0 * k * (std::cos(s0.theta_rad) - std::cos(s.theta_rad));
  };
  EXPECT_LT(std::fabs(residual(h)), 1e-10);
  const double ratio = std::fabs(residual(0.02)) / std::fabs(residual(0.01));
  EXPECT_GT(ratio, 12.0);
  EXPECT_LT(ratio, 20.0);
  // against a fine solution, with a final partial step (1.0005 s = 1000 steps and a half)
  const gait::PendulumState a = gait::integrate_pendulum(s0, k, 1.0005, h);
  const gait::PendulumState b = gait::integrate_pendulum(s0, k, 1.0005, 1e-5);
  EXPECT_NEAR(a.theta_rad, b.theta_rad, 1e-10);
  EXPECT_NEAR(a.theta_dot_rad_per_s, b.theta_dot_rad_per_s, 1e-10);
  RecordProperty("energy_residual_default_step", std::to_string(residual(h)));
}

// Small angles: with θ of order 1e-4…6e-4 rad the neglected sin θ − θ ≈ θ³/6 changes θ by a
// relative ~θ²/6 < 1e-7; RK4's error (relative ~1e-12 at the default step) is far below.
// Tolerance: 1e-7 relative.
TEST(ReconstructionPendulum, MatchesLinearSolutionForSmallAngles) {
  const double k = 9.81 / 1.05, om = std::sqrt(k);
  const gait::PendulumState s0{1e-4, -2e-4};
  for (double t : {0.1, 0.3, 0.5, 0.8}) {
    const gait::PendulumState s = gait::integrate_pendulum(s0, k, t, gait::ReconstructionSettings{}.pendulum_step_s);
    const double lin = s0.theta_rad * std::cosh(om * t) + s0.theta_dot_rad_per_s / om * std::sinh(om * t);
    EXPECT_NEAR(s.theta_rad, lin, 1e-7 * std::fabs(lin) + 1e-15) << "t " << t;
  }
}

// ---- the heel-contact configuration ----------------------------------------------------------

namespace {

// Checks the HC configuration of a reconstruction: heel gap below 1e-9 m (it is solved in
// closed form, so round-off ~1e-16 is expected), CoM angle equal to θ(T) integrated here
// (1e-9 rad: the 1-D root is driven to 1e-15), the commanded angles exactly (1e-12 rad).
void check_contact(const model::Model& m, const gait::SwingStart& st, const gait::ContactPosture& ps,
                   const gait::Reconstruction& r, double T, double V) {
  using namespace model;
  ASSERT_TRUE(r.ok) << r.message;
  const int sw = 1 - st.stance_side, sn = st.stance_side;
  const VecQd& q = r.q_contact;
  const Eigen::Vector2d heel_sw = contact_point_position(m, q, heel_of(sw));
  const Eigen::Vector2d heel_st = contact_point_position(m, q, heel_of(sn));
  EXPECT_LT(std::fabs(gap(m, heel_sw)), 1e-9);
  EXPECT_LT(std::fabs(gap(m, heel_st)), 1e-9);   // the flat stance foot on the ground
  EXPECT_LT(std::fabs(gap(m, contact_point_position(m, q, ball_of(sn)))), 1e-9);
  EXPECT_NEAR(r.step_length_m, heel_sw.x() - heel_st.x(), 1e-12);
  // the stance ankle stays where it was
  const auto k = kinematics(m.body, q);
  EXPECT_LT((k.origin[foot_of(sn)] - st.ankle_m).norm(), 1e-12);
  // the CoM at the pendulum's angle
  const Eigen::Vector2d r0 = st.com_m - st.ankle_m;
  const double l = r0.norm(), th0 = std::atan2(r0.x(), r0.y());
  const gait::PendulumState sT =
      gait::integrate_pendulum({th0, V / (l * std::cos(th0))}, m.gravity_m_per_s2 / l, T,
                               gait::ReconstructionSettings{}.pendulum_step_s);
  const Eigen::Vector2d com = com_position(m, q);
  EXPECT_LT((com - r.com_contact_m).norm(), 1e-14);
  EXPECT_NEAR(com_angle(com, st.ankle_m), sT.theta_rad, 1e-9);
  // commanded angles (knee joint θ = −flexion)
  EXPECT_NEAR(joint_angle(q, joint_of(sw, 1)), -ps.swing_knee_flexion_rad, 1e-12);
  EXPECT_NEAR(joint_angle(q, joint_of(sw, 2)), ps.swing_ankle_rad, 1e-12);
  EXPECT_NEAR(joint_angle(q, joint_of(sn, 1)), -ps.stance_knee_flexion_rad, 1e-12);
  EXPECT_NEAR(q[kPhiTrunk], ps.trunk_phi_rad, 1e-12);
  EXPECT_NEAR(q[angle_coord(foot_of(sn))], std::atan(m.ground.slope), 1e-12);
  EXPECT_NEAR(r.swing_thigh_rad, q[angle_coord(thigh_of(sw))], 0.0);
  EXPECT_NEAR(r.stance_thigh_rad, q[angle_coord(thigh_of(sn))], 0.0);
  // a heel strike: swing leg ahead, stance leg behind, the ball above the ground
  EXPECT_GT(r.swing_thigh_rad, 0.0);
  EXPECT_LT(r.stance_thigh_rad, 0.0);
  EXPECT_GT(r.swing_ball_gap_m, 0.0);
}

}  // namespace

TEST(ReconstructionContact, LevelGround) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;  // Table C2: swing knee 4°, ankle neutral, trunk upright
  for (int side : {model::kRight, model::kLeft}) {
    const gait::SwingStart st = make_start(m, side);
    const gait::Reconstruction r = gait::reconstruct_step_length(m, st, ps, 0.42, 1.25);
    SCOPED_TRACE(side == model::kRight ? "right stance" : "left stance");
    check_contact(m, st, ps, r, 0.42, 1.25);
  }
}

TEST(ReconstructionContact, SlopeWithNonDefaultPosture) {
  model::Model m = model::default_model();
  m.ground.slope = 0.1;
  const gait::SwingStart st = make_start(m, model::kLeft);
  for (const gait::ContactPosture& ps :
       {gait::ContactPosture{}, gait::ContactPosture{10.0 * kDeg, 8.0 * kDeg, -10.0 * kDeg, 3.0 * kDeg}}) {
    const gait::Reconstruction r = gait::reconstruct_step_length(m, st, ps, 0.45, 1.1);
    check_contact(m, st, ps, r, 0.45, 1.1);
  }
}

// ---- the three pairings invert one another ---------------------------------------------------

// T from (S, V) and V from (S, T) solve, on the same discrete integrator, the equation that
// S from (T, V) evaluates, so they return T and V to round-off; the tolerance asked for is
// 1e-6 s and 1e-6 m/s, we assert 1e-9 (the 1-D roots are driven to 1e-15).
TEST(ReconstructionInversion, AnyTwoGiveTheThird) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  for (int side : {model::kRight, model::kLeft}) {
    const gait::SwingStart st = make_start(m, side);
    for (const auto& [T, V] : {std::pair{0.35, 1.0}, std::pair{0.42, 1.25}, std::pair{0.50, 1.40},
                               std::pair{0.45, 0.90}, std::pair{0.38, 1.50}, std::pair{0.60, 1.10}}) {
      const gait::Reconstruction rs = gait::reconstruct_step_length(m, st, ps, T, V);
      ASSERT_TRUE(rs.ok) << rs.message;
      const gait::Reconstruction rt = gait::reconstruct_step_time(m, st, ps, rs.step_length_m, V);
      ASSERT_TRUE(rt.ok) << rt.message;
      EXPECT_NEAR(rt.step_time_s, T, 1e-9) << "S " << rs.step_length_m << " V " << V;
      const gait::Reconstruction rv = gait::reconstruct_push_off_speed(m, st, ps, rs.step_length_m, T);
      ASSERT_TRUE(rv.ok) << rv.message;
      EXPECT_NEAR(rv.push_off_speed_m_per_s, V, 1e-9) << "S " << rs.step_length_m << " T " << T;
      // the same HC configuration whichever pairing found it
      EXPECT_LT((rt.q_contact - rs.q_contact).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((rv.q_contact - rs.q_contact).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

// ---- monotonic ---------------------------------------------------------------------------------

TEST(ReconstructionMonotonic, StepLengthGrowsWithTimeAndSpeed) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  const gait::SwingStart st = make_start(m);
  double prev = -1.0;
  for (double T = 0.30; T <= 0.601; T += 0.02) {
    const gait::Reconstruction r = gait::reconstruct_step_length(m, st, ps, T, 1.25);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.step_length_m, prev) << "T " << T;
    prev = r.step_length_m;
  }
  prev = -1.0;
  for (double V = 0.9; V <= 1.601; V += 0.05) {
    const gait::Reconstruction r = gait::reconstruct_step_length(m, st, ps, 0.42, V);
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_GT(r.step_length_m, prev) << "V " << V;
    prev = r.step_length_m;
  }
}

// ---- plausibility for the paper's basic gait ---------------------------------------------------

// Sect. 3.1: S 0.75 m, V_TO 1.25 m/s gave T 0.42 s in the paper. Nothing here is tuned to
// that number; the swing start is the one described at the top of the file. The T found,
// and how it moves with the lean α₀ of the stance leg at push-off (how far the CoM is behind
// the stance ankle), are printed and recorded.
TEST(ReconstructionPlausibility, BasicGaitStepTime) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  const gait::SwingStart st = make_start(m);
  const gait::Reconstruction r = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(r.step_time_s, 0.3);
  EXPECT_LT(r.step_time_s, 0.6);
  RecordProperty("basic_gait_step_time_s", std::to_string(r.step_time_s));
  std::printf("basic gait (S 0.75 m, V 1.25 m/s), alpha0 0.1 rad: T = %.4f s; CoM %.3f m behind "
              "the stance ankle, %.3f m above it; theta0 %.2f deg, theta_HC %.2f deg, swing femur %.2f "
              "deg, stance thigh %.2f deg, |CoM-ankle| at HC - l = %.4f m\n",
              r.step_time_s, st.ankle_m.x() - st.com_m.x(), st.com_m.y() - st.ankle_m.y(),
              r.theta0_rad / kDeg, r.theta_contact_rad / kDeg, r.swing_thigh_rad / kDeg,
              r.stance_thigh_rad / kDeg, r.com_distance_mismatch_m);
  std::ostringstream table;
  for (double a0 : {0.0, 0.05, 0.1, 0.15, 0.2}) {
    const gait::SwingStart s = make_start(m, model::kRight, a0);
    const gait::Reconstruction ra = gait::reconstruct_step_time(m, s, ps, 0.75, 1.25);
    std::printf("  alpha0 %.2f rad: CoM %.3f m behind the ankle -> T %s\n", a0,
                s.ankle_m.x() - s.com_m.x(), ra.ok ? std::to_string(ra.step_time_s).c_str() : ra.message.c_str());
    table << a0 << ":" << (ra.ok ? ra.step_time_s : -1.0) << " ";
  }
  RecordProperty("step_time_by_alpha0", table.str());
}

// ---- failures ------------------------------------------------------------------------------------

TEST(ReconstructionFailure, ImpossibleRequestsAreStatuses) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  const gait::SwingStart st = make_start(m);
  const gait::Reconstruction rt = gait::reconstruct_step_time(m, st, ps, 2.5, 1.25);
  EXPECT_FALSE(rt.ok);
  EXPECT_NE(rt.message.find("out of reach"), std::string::npos) << rt.message;
  const gait::Reconstruction rv = gait::reconstruct_push_off_speed(m, st, ps, 2.5, 0.42);
  EXPECT_FALSE(rv.ok);
  EXPECT_FALSE(rv.message.empty());
  // a pendulum too slow to carry the CoM over the ankle never reaches heel contact
  const gait::Reconstruction slow = gait::reconstruct_step_time(m, st, ps, 0.75, 0.05);
  EXPECT_FALSE(slow.ok);
  EXPECT_NE(slow.message.find("does not reach"), std::string::npos) << slow.message;
  // ... although its heel-contact posture exists (the same as at a speed that reaches it)
  const gait::Reconstruction fast = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25);
  ASSERT_TRUE(fast.ok);
  EXPECT_TRUE(slow.contact_posture_found && fast.contact_posture_found);
  EXPECT_EQ(slow.swing_thigh_rad, fast.swing_thigh_rad);
  EXPECT_FALSE(rt.contact_posture_found);  // out of reach: no posture
  // a step so short that the CoM is already past its heel-contact angle at push-off
  gait::SwingStart ahead = st;
  ahead.com_m.x() = st.ankle_m.x() + 0.3;
  const gait::Reconstruction past = gait::reconstruct_step_time(m, ahead, ps, 0.2, 1.25);
  EXPECT_FALSE(past.ok);
  EXPECT_NE(past.message.find("already past"), std::string::npos) << past.message;
  // a step time so long that the pendulum falls
  const gait::Reconstruction fall = gait::reconstruct_step_length(m, st, ps, 3.0, 1.25);
  EXPECT_FALSE(fall.ok);
  EXPECT_FALSE(fall.message.empty());
  // bad input
  gait::SwingStart bad = st;
  bad.stance_side = 7;
  EXPECT_FALSE(gait::reconstruct_step_length(m, bad, ps, 0.42, 1.25).ok);
  EXPECT_FALSE(gait::reconstruct_step_length(m, st, ps, -0.1, 1.25).ok);
  std::printf("S 2.5 m: %s\nV 0.05 m/s: %s\nT 3 s: %s\n", rt.message.c_str(), slow.message.c_str(),
              fall.message.c_str());
}

// describe_failures = false (the walker's per-sample re-plan): the same answers and statuses,
// without the formatted messages of reconstruct_step_time's own failures.
TEST(ReconstructionFailure, UndescribedFailuresKeepTheirStatus) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  const gait::SwingStart st = make_start(m);
  gait::ReconstructionSettings quiet;
  quiet.describe_failures = false;
  const gait::Reconstruction ok = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25, quiet);
  const gait::Reconstruction ok_loud = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25);
  ASSERT_TRUE(ok.ok && ok_loud.ok);
  EXPECT_EQ(ok.step_time_s, ok_loud.step_time_s);
  const gait::Reconstruction slow = gait::reconstruct_step_time(m, st, ps, 0.75, 0.05, quiet);
  EXPECT_FALSE(slow.ok);
  EXPECT_TRUE(slow.message.empty()) << slow.message;
  gait::SwingStart ahead = st;
  ahead.com_m.x() = st.ankle_m.x() + 0.3;
  EXPECT_FALSE(gait::reconstruct_step_time(m, ahead, ps, 0.2, 1.25, quiet).ok);
  // a T below the minimum: the loud one says so, the quiet one keeps T and the status
  gait::ReconstructionSettings high_min = quiet;
  high_min.min_step_time_s = 1.0;
  const gait::Reconstruction short_q = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25, high_min);
  high_min.describe_failures = true;
  const gait::Reconstruction short_l = gait::reconstruct_step_time(m, st, ps, 0.75, 1.25, high_min);
  EXPECT_FALSE(short_q.ok || short_l.ok);
  EXPECT_EQ(short_q.step_time_s, ok.step_time_s);
  EXPECT_TRUE(short_q.message.empty());
  EXPECT_NE(short_l.message.find("below the minimum"), std::string::npos) << short_l.message;
  // out of reach: only the contact solver's message, unprefixed
  const gait::Reconstruction far = gait::reconstruct_step_time(m, st, ps, 2.5, 1.25, quiet);
  EXPECT_FALSE(far.ok);
  EXPECT_NE(far.message.find("out of reach"), std::string::npos);
  EXPECT_EQ(far.message.find("reconstruct_step_time"), std::string::npos) << far.message;
}

// ---- swing starts from a state --------------------------------------------------------------------

TEST(ReconstructionSwingStart, FromStateAndPredictedAtToeOff) {
  using namespace model;
  const Model m = default_model();
  const VecQd q = swing_start_configuration(m, kLeft, 0.1);
  VecQd qd = VecQd::Zero();
  qd[kHipX] = 1.2;
  qd[kHipY] = -0.1;
  qd[angle_coord(thigh_of(kRight))] = 2.0;
  const Eigen::Vector2d v = com_velocity(m, q, qd);
  const gait::SwingStart s = gait::swing_start_from_state(m, q, qd, kLeft);
  EXPECT_EQ(s.stance_side, kLeft);
  EXPECT_LT((s.ankle_m - kinematics(m.body, q).origin[kFootL]).norm(), 1e-15);
  EXPECT_LT((s.com_m - com_position(m, q)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(s.com_vx_m_per_s, v.x());

  // predicted at toe-off: CoM carried at v_x for the double-support time, same height; the
  // front foot flat already, so its ankle is where it is
  const gait::SwingStart p = gait::swing_start_predicted_at_toe_off(m, q, qd, kLeft, 0.17);
  EXPECT_NEAR(p.com_m.x(), com_position(m, q).x() + 0.17 * v.x(), 1e-14);
  EXPECT_NEAR(p.com_m.y(), com_position(m, q).y(), 1e-14);
  EXPECT_LT((p.ankle_m - s.ankle_m).norm(), 1e-14);
  // a front foot at heel strike (toes up 15°): the pivot is the ankle once the foot is flat
  // about its heel, not where the ankle is now
  VecQd q2 = q;
  q2[angle_coord(foot_of(kLeft))] = 15.0 * kDeg;
  const Eigen::Vector2d heel = contact_point_position(m, q2, kHeelL);
  const gait::SwingStart p2 = gait::swing_start_predicted_at_toe_off(m, q2, qd, kLeft, 0.17);
  EXPECT_NEAR(p2.ankle_m.x(), heel.x() - m.body.foot.heel_local_m.x, 1e-14);
  EXPECT_NEAR(p2.ankle_m.y(), heel.y() - m.body.foot.heel_local_m.y, 1e-14);
}

// At the start of double support: the HC configuration of a reconstructed step, moving on at
// 1.25 m/s (hip velocity only), the former swing leg now in front. The S & T pairing from the
// toe-off prediction gives a push-off speed; only its sanity is asserted (the prediction is an
// approximation, documented in the header), the value is printed.
TEST(ReconstructionSwingStart, PushOffSpeedAtStartOfDoubleSupport) {
  using namespace model;
  const Model m = default_model();
  const gait::ContactPosture ps;
  const gait::Reconstruction hc = gait::reconstruct_step_length(m, make_start(m, kRight), ps, 0.42, 1.25);
  ASSERT_TRUE(hc.ok) << hc.message;
  VecQd qd = VecQd::Zero();
  qd[kHipX] = 1.25;
  const gait::SwingStart p = gait::swing_start_predicted_at_toe_off(m, hc.q_contact, qd, kLeft, 0.17);
  const gait::Reconstruction r = gait::reconstruct_push_off_speed(m, p, ps, 0.75, 0.42);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GT(r.push_off_speed_m_per_s, 0.5);
  EXPECT_LT(r.push_off_speed_m_per_s, 2.5);
  std::printf("start of double support (previous step %.3f m, CoM %.3f m behind the front ankle): "
              "predicted CoM %.3f m behind it at toe-off; V_TO for S 0.75 m, T 0.42 s = %.4f m/s\n",
              hc.step_length_m, p.ankle_m.x() - com_position(m, hc.q_contact).x(),
              p.ankle_m.x() - p.com_m.x(), r.push_off_speed_m_per_s);
  RecordProperty("push_off_speed_from_double_support", std::to_string(r.push_off_speed_m_per_s));
}

// ---- cost (recorded, not asserted) -----------------------------------------------------------------

TEST(ReconstructionCost, MicrosecondsPerCall) {
  const model::Model m = model::default_model();
  const gait::ContactPosture ps;
  const gait::SwingStart st = make_start(m);
  const auto time_us = [&](auto&& f) {
    const int n = 50;
    const auto t0 = std::chrono::steady_clock::now();
    double sink = 0.0;
    for (int i = 0; i < n; ++i) sink += f().step_length_m;
    const auto t1 = std::chrono::steady_clock::now();
    EXPECT_TRUE(std::isfinite(sink));
    return std::chrono::duration<double, std::micro>(t1 - t0).count() / n;
  };
  const double us_s = time_us([&] { return gait::reconstruct_step_length(m, st, ps, 0.42, 1.25); });
  const double us_t = time_us([&] { return gait::reconstruct_step_time(m, st, ps, 0.75, 1.25); });
  const double us_v = time_us([&] { return gait::reconstruct_push_off_speed(m, st, ps, 0.75, 0.42); });
  std::printf("us per call: step_length %.1f, step_time %.1f, push_off_speed %.1f\n", us_s, us_t, us_v);
  RecordProperty("us_step_length", std::to_string(us_s));
  RecordProperty("us_step_time", std::to_string(us_t));
  RecordProperty("us_push_off_speed", std::to_string(us_v));
}
