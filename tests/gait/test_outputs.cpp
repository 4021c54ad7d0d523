// Controlled outputs (gait/outputs.hpp) through BipedPlant::output_value: names, roles and the
// CoM radial velocity against an independent finite difference.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "gait/biped_plant.hpp"
#include "gait/outputs.hpp"
#include "plant/state.hpp"

namespace biped {
namespace {

// A random walking-like state: the hip at (hip_x, 0.95 m) moving forward, every angle in
// ±0.6 rad and every rate in ±3 rad/s (the draws in a fixed order, so a seed fixes the state).
void random_state(std::mt19937& rng, double hip_x, model::VecQd& q, model::VecQd& qd) {
  std::uniform_real_distribution<double> ang(-0.6, 0.6), rate(-3.0, 3.0);
  q[model::kHipX] = hip_x;
  q[model::kHipY] = 0.95;
  qd[model::kHipX] = 1.2 + 0.2 * rate(rng);
  qd[model::kHipY] = 0.1 * rate(rng);
  for (int k = model::kPhiTrunk; k < model::kNq; ++k) {
    q[k] = ang(rng);
    qd[k] = rate(rng);
  }
}

TEST(GaitOutputs, ComRadialVelocityIsTheRateOfTheCoMAnkleDistance) {
  // v_r = d/dt |CoM − ankle|: compare with the central difference of the distance along q̇
  // (an independent path: positions only) at random states, for each leg.
  const model::Model m = model::default_model();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    model::VecQd q, qd;
    random_state(rng, 0.1, q, qd);
    const plant::PlantState s = plant::make_state(m, q, qd);
    for (const char* name : {"right_com_radial_velocity", "left_com_radial_velocity"}) {
      gait::OutputSpec spec;
      ASSERT_TRUE(gait::parse_output_name(name, spec)) << name;
      gait::Roles roles;
      const gait::ResolvedOutput r = gait::resolve(spec, roles);
      const int foot = (spec.role == gait::LegRole::kRight) ? model::kFootR : model::kFootL;
      EXPECT_EQ(r.index, foot);
      auto dist = [&](const model::VecQd& qq) {
        return (model::com_position(m, qq) - model::kinematics<double>(m.body, qq).origin[foot]).norm();
      };
      const double h = 1e-5;
      const double fd = (dist(q + h * qd) - dist(q - h * qd)) / (2 * h);
      EXPECT_NEAR(gait::BipedPlant::output_value(m, r, s), fd, 1e-6) << name << " trial " << trial;
    }
  }
}

TEST(GaitOutputs, RadialVelocityNameResolvesByRole) {
  gait::OutputSpec spec;
  ASSERT_TRUE(gait::parse_output_name("front_com_radial_velocity", spec));
  EXPECT_EQ(spec.quantity, gait::Quantity::kComRadialVelocity);
  gait::Roles roles;
  roles.stance_or_front = model::kLeft;
  roles.swing_or_back = model::kRight;
  EXPECT_EQ(gait::resolve(spec, roles).index, model::kFootL);
  EXPECT_FALSE(gait::parse_output_name("front_com_radial_speed", spec));
  EXPECT_NE(gait::output_name_help().find("com_radial_velocity"), std::string::npos);
}

// angular_momentum: the whole body's about its CoM (model::angular_momentum_about_com, whose
// physics PlantMomentum.AngularMomentumAboutTheComConservedInFlight tests), in kg m²/s as it
// is, with no leg and no unit conversion.
TEST(GaitOutputs, AngularMomentumIsTheBodysAboutItsCom) {
  gait::OutputSpec spec;
  ASSERT_TRUE(gait::parse_output_name("angular_momentum", spec));
  EXPECT_EQ(spec.quantity, gait::Quantity::kAngularMomentum);
  EXPECT_FALSE(gait::parse_output_name("swing_angular_momentum", spec));
  EXPECT_NE(gait::output_name_help().find("angular_momentum"), std::string::npos);
  ASSERT_TRUE(gait::parse_output_name("angular_momentum", spec));
  const model::Model m = model::default_model();
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    model::VecQd q, qd;
    random_state(rng, 0.2, q, qd);
    const plant::PlantState s = plant::make_state(m, q, qd);
    for (bool double_support : {false, true}) {
      gait::Roles roles;
      roles.double_support = double_support;
      const double y = gait::BipedPlant::output_value(m, gait::resolve(spec, roles), s);
      EXPECT_EQ(y, model::angular_momentum_about_com(m, q, qd));
      EXPECT_GT(std::fabs(y), 1e-3);
    }
  }
}

TEST(GaitOutputs, RatesAreTheTimeDerivativesOfAnglesAndPointPositions) {
  // <leg>_thigh/shank/foot_rate = d/dt of the segment angle output; <leg>_hip/knee/ankle_rate =
  // d/dt of the joint flexion output; <leg>_heel/ball_velocity =
  // d/dt of the point's position along the ground (tangent t = (cos, sin) of the slope):
  // central differences of the positions along q̇ (positions only), level and sloped ground.
  for (double slope : {0.0, 0.1}) {
    model::Model m = model::default_model();
    m.ground.slope = slope;
    std::mt19937 rng(11);
    for (int trial = 0; trial < 10; ++trial) {
      model::VecQd q, qd;
      random_state(rng, 0.2, q, qd);
      const double h = 1e-6;
      const plant::PlantState s = plant::make_state(m, q, qd);
      const plant::PlantState sp = plant::make_state(m, model::VecQd(q + h * qd), qd);
      const plant::PlantState sm = plant::make_state(m, model::VecQd(q - h * qd), qd);
      gait::Roles roles;
      roles.stance_or_front = model::kRight;
      roles.swing_or_back = model::kLeft;
      {  // trunk_rate = d/dt of trunk_angle (forward +)
        gait::OutputSpec a, r;
        ASSERT_TRUE(gait::parse_output_name("trunk_angle", a));
        ASSERT_TRUE(gait::parse_output_name("trunk_rate", r));
        EXPECT_EQ(r.quantity, gait::Quantity::kSegmentRate);
        const gait::ResolvedOutput ra = gait::resolve(a, roles), rr = gait::resolve(r, roles);
        const double fd = (gait::BipedPlant::output_value(m, ra, sp) - gait::BipedPlant::output_value(m, ra, sm)) / (2 * h);
        EXPECT_NEAR(gait::BipedPlant::output_value(m, rr, s), fd, 1e-6) << "trunk trial " << trial;
        EXPECT_GT(std::fabs(fd), 1e-3) << "trunk trial " << trial;  // the state does turn the trunk
      }
      for (const char* leg : {"swing_", "stance_"}) {
        for (const char* seg : {"thigh", "shank", "foot"}) {
          gait::OutputSpec a, r;
          ASSERT_TRUE(gait::parse_output_name(std::string(leg) + seg + "_angle", a));
          ASSERT_TRUE(gait::parse_output_name(std::string(leg) + seg + "_rate", r));
          EXPECT_EQ(r.quantity, gait::Quantity::kSegmentRate);
          const gait::ResolvedOutput ra = gait::resolve(a, roles), rr = gait::resolve(r, roles);
          const double fd = (gait::BipedPlant::output_value(m, ra, sp) - gait::BipedPlant::output_value(m, ra, sm)) / (2 * h);
          EXPECT_NEAR(gait::BipedPlant::output_value(m, rr, s), fd, 1e-6) << leg << seg << " trial " << trial;
        }
        for (const char* joint : {"hip", "knee", "ankle"}) {  // <leg>_<joint>_rate = d/dt of its flexion
          gait::OutputSpec a, r;
          ASSERT_TRUE(gait::parse_output_name(std::string(leg) + joint + (std::string(joint) == "ankle" ? "_dorsiflexion" : "_flexion"), a));
          ASSERT_TRUE(gait::parse_output_name(std::string(leg) + joint + "_rate", r));
          EXPECT_EQ(r.quantity, gait::Quantity::kJointRate);
          const gait::ResolvedOutput ra = gait::resolve(a, roles), rr = gait::resolve(r, roles);
          const double fd = (gait::BipedPlant::output_value(m, ra, sp) - gait::BipedPlant::output_value(m, ra, sm)) / (2 * h);
          EXPECT_NEAR(gait::BipedPlant::output_value(m, rr, s), fd, 1e-6) << leg << joint << " trial " << trial;
        }
        for (int point = 0; point < 2; ++point) {
          gait::OutputSpec v;
          ASSERT_TRUE(gait::parse_output_name(std::string(leg) + (point == 0 ? "heel_velocity" : "ball_velocity"), v));
          EXPECT_EQ(v.quantity, gait::Quantity::kPointVelocityX);
          const gait::ResolvedOutput rv = gait::resolve(v, roles);
          auto along = [&](const model::VecQd& qq) {
            const Eigen::Vector2d p = model::contact_point_position(m, qq, rv.index);
            return p.x() * std::cos(std::atan(slope)) + p.y() * std::sin(std::atan(slope));
          };
          const double fd = (along(q + h * qd) - along(q - h * qd)) / (2 * h);
          EXPECT_NEAR(gait::BipedPlant::output_value(m, rv, s), fd, 1e-6) << leg << point << " trial " << trial;
        }
      }
    }
  }
  EXPECT_NE(gait::output_name_help().find("heel_velocity"), std::string::npos);
  EXPECT_NE(gait::output_name_help().find("thigh_rate"), std::string::npos);
  EXPECT_NE(gait::output_name_help().find("trunk_rate"), std::string::npos);
}

// A state at rest with the right foot pitched `pitch` rad (toe up +; 0 flat) and its heel
// pressed `depth` into the ground; the left foot well off it.
plant::PlantState right_foot_on_ground(const model::Model& m, double depth, double pitch) {
  model::VecQd q = model::VecQd::Zero();
  q[model::kHipY] = 1.0;
  q[model::kPhiThighL] = -0.5;
  auto heel = [&] { return model::contact_point_position(m, q, model::kHeelR); };
  auto ball = [&] { return model::contact_point_position(m, q, model::kBallR); };
  auto foot_pitch = [&] {
    const Eigen::Vector2d d = ball() - heel();
    return std::atan2(d.y(), d.x());
  };
  for (int it = 0; it < 20; ++it) {  // Newton on φ_foot (the model's sign, whichever it is)
    const double e = foot_pitch() - pitch, h = 1e-6;
    q[model::kPhiFootR] += h;
    const double de = (foot_pitch() - pitch - e) / h;
    q[model::kPhiFootR] -= h + e / de;
  }
  q[model::kHipY] -= heel().y() + depth;
  return plant::make_state(m, q, model::VecQd::Zero());
}

TEST(GaitOutputs, CenterOfPressureIsTheForceWeightedPointAheadOfTheAnkle) {
  const model::Model m = model::default_model();
  gait::OutputSpec spec;
  ASSERT_TRUE(gait::parse_output_name("right_center_of_pressure", spec));
  EXPECT_EQ(spec.quantity, gait::Quantity::kCenterOfPressure);
  const gait::ResolvedOutput r = gait::resolve(spec, gait::Roles{});
  EXPECT_EQ(r.index, model::kFootR);
  const double heel_x = m.body.foot.heel_local_m.x, ball_x = m.body.foot.ball_local_m.x;
  // flat, both points pressed in equally: midway between heel and ball
  const plant::PlantState flat = right_foot_on_ground(m, 1e-3, 0.0);
  ASSERT_NE(flat.contact.mode[model::kHeelR], model::ContactMode::kAir);
  ASSERT_NE(flat.contact.mode[model::kBallR], model::ContactMode::kAir);
  EXPECT_NEAR(gait::BipedPlant::output_value(m, r, flat), 0.5 * (heel_x + ball_x), 1e-6);
  // toe down: the ball pressed in deeper, the CoP moves towards it; by the forces' lever rule
  const plant::PlantState toe = right_foot_on_ground(m, 1e-3, -0.002);
  gait::ResolvedOutput fh, fb;
  fh.quantity = fb.quantity = gait::Quantity::kNormalForce;
  fh.index = model::kHeelR;
  fb.index = model::kBallR;
  const double Fh = gait::BipedPlant::output_value(m, fh, toe), Fb = gait::BipedPlant::output_value(m, fb, toe);
  ASSERT_GT(Fb, Fh);
  ASSERT_GT(Fh, 0.0);
  const double cop = gait::BipedPlant::output_value(m, r, toe);
  EXPECT_GT(cop, 0.5 * (heel_x + ball_x));
  EXPECT_LT(cop, ball_x);
  EXPECT_NEAR(cop, (Fh * heel_x + Fb * ball_x) / (Fh + Fb), 1e-3 * (ball_x - heel_x));
  // the left foot, in the air: no load, 0
  gait::OutputSpec left;
  ASSERT_TRUE(gait::parse_output_name("left_center_of_pressure", left));
  EXPECT_EQ(gait::BipedPlant::output_value(m, gait::resolve(left, gait::Roles{}), flat), 0.0);
  EXPECT_NE(gait::output_name_help().find("center_of_pressure"), std::string::npos);
}

}  // namespace
}  // namespace biped

namespace biped {
namespace {

// The right leg stance (or front), the left swing (or back).
gait::Roles right_stance() {
  gait::Roles roles;
  roles.stance_or_front = model::kRight;
  roles.swing_or_back = model::kLeft;
  return roles;
}

// BipedPlant::linearize's output Jacobian: the rows it writes in closed form (joint flexion,
// segment angle, segment rate, joint rate) against central differences of output_value over
// every state, at random states (the rows done by differences are those differences).
TEST(GaitOutputs, ClosedFormOutputJacobianRowsMatchDifferences) {
  const model::Model m = model::default_model();
  gait::BipedPlant plant(m, plant::IntegratorSettings{});
  const gait::Roles roles = right_stance();
  std::vector<gait::ResolvedOutput> outs;
  for (const char* name : {"swing_knee_flexion", "stance_ankle_dorsiflexion", "trunk_angle", "swing_thigh_angle",
                           "stance_foot_rate", "swing_hip_rate", "swing_knee_rate", "stance_ankle_rate"}) {
    gait::OutputSpec o;
    ASSERT_TRUE(gait::parse_output_name(name, o)) << name;
    outs.push_back(gait::resolve(o, roles));
  }
  plant.set_outputs(outs, {true, false});
  std::mt19937 rng(5);
  for (int trial = 0; trial < 5; ++trial) {
    model::VecQd q, qd;
    random_state(rng, 0.1 * trial, q, qd);
    gait::BipedState st;
    st.s = plant::make_state(m, q, qd);
    const int nu = plant.num_inputs();
    Eigen::MatrixXd A(model::kNx, model::kNx), B(model::kNx, nu), C(outs.size(), model::kNx);
    plant.linearize(st, Eigen::VectorXd::Zero(nu), A, B, C);
    for (std::size_t i = 0; i < outs.size(); ++i)
      for (int k = 0; k < model::kNx; ++k) {
        plant::PlantState p = st.s, n = st.s;
        const double h = 1e-6;
        p.x[k] += h;
        n.x[k] -= h;
        const double fd = (gait::BipedPlant::output_value(m, outs[i], p) - gait::BipedPlant::output_value(m, outs[i], n)) / (2 * h);
        EXPECT_NEAR(C(static_cast<int>(i), k), fd, 1e-8) << "output " << i << " state " << k << " trial " << trial;
      }
  }
}

// BipedPlant::set_predict_until_touch_down: a prediction stops at a masked point's first
// touch-down and then stays there. A drop of the standing body from h lands its soles after
// the free-fall time √(2h/g) (the soft contact's force is zero until penetration), so the
// held state is at that time; a further advance leaves it (and so every output) bit for bit.
TEST(GaitOutputs, PredictionUntilTouchDownStopsAtTheLandingAndHoldsThere) {
  const model::Model m = model::default_model();
  const double h = 0.05;
  gait::BipedPlant plant(m, plant::IntegratorSettings{});
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(plant.num_inputs());
  gait::BipedState st;
  st.s = plant::make_state(m, model::standing_posture(m, h), model::VecQd::Zero(), 0.0);
  const gait::BipedState start = st;

  // unmasked: the advance runs to its end, through the landing
  gait::BipedState free = start;
  ASSERT_TRUE(plant.advance(free, u, 0.2));
  EXPECT_FALSE(free.held);
  EXPECT_DOUBLE_EQ(free.s.t_s, 0.2);

  std::array<bool, model::kNumContacts> mask{};
  mask[model::kHeelR] = true;
  mask[model::kBallR] = true;
  plant.set_predict_until_touch_down(mask);
  ASSERT_TRUE(plant.advance(st, u, 0.2));
  EXPECT_TRUE(st.held);
  EXPECT_NEAR(st.s.t_s, std::sqrt(2 * h / m.gravity_m_per_s2), 1e-5);
  EXPECT_TRUE(st.s.contact.mode[model::kHeelR] != model::ContactMode::kAir ||
              st.s.contact.mode[model::kBallR] != model::ContactMode::kAir);

  const gait::BipedState landed = st;
  ASSERT_TRUE(plant.advance(st, u, 0.015));
  EXPECT_EQ(st.s.t_s, landed.s.t_s);
  for (int i = 0; i < model::kNx; ++i) EXPECT_EQ(st.s.x[i], landed.s.x[i]) << i;

  // a copy carries the hold; the start it was copied from does not have it
  gait::BipedState copy;
  plant.copy_state(st, copy);
  EXPECT_TRUE(copy.held);
  plant.copy_state(start, copy);
  EXPECT_FALSE(copy.held);

  // the mask cleared: the same start runs through the landing again, as unmasked
  plant.set_predict_until_touch_down({});
  gait::BipedState again = start;
  ASSERT_TRUE(plant.advance(again, u, 0.2));
  EXPECT_FALSE(again.held);
  for (int i = 0; i < model::kNx; ++i) EXPECT_EQ(again.s.x[i], free.s.x[i]) << i;
}

// BipedPlant::set_linearize_pinned: a point in the air, pinned, linearizes as the same point
// touching the ground at rest (stick, anchored where it is, carrying no force). The standing
// body 1 µm deep at rest: its four points carry about 1 N each, so a stick point differs from
// the zero-force pin only by that force's own terms (∂Jᵀ/∂q · 1 N against K_gy = 1e6 N/m).
// A touching point ignores the mask.
TEST(GaitOutputs, PinnedPointLinearizesAsAPointAtRestOnTheGround) {
  const model::Model m = model::default_model();
  gait::BipedPlant plant(m, plant::IntegratorSettings{});
  const gait::Roles roles = right_stance();
  gait::OutputSpec o;
  ASSERT_TRUE(gait::parse_output_name("trunk_angle", o));
  plant.set_outputs({gait::resolve(o, roles)}, {true, true});
  gait::BipedState st;
  st.s = plant::make_state(m, model::standing_posture(m, -1e-6), model::VecQd::Zero());
  for (int c = 0; c < model::kNumContacts; ++c) {
    st.s.contact.mode[c] = model::ContactMode::kStick;
    const Eigen::Vector2d p = model::contact_point_position(m, st.s.x.head<model::kNq>(), c);
    st.s.contact.anchor_x[c] = p.x();
    st.s.contact.anchor_y[c] = p.y();
  }
  const int nu = plant.num_inputs();
  const Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
  Eigen::MatrixXd A_stick(model::kNx, model::kNx), A_air(model::kNx, model::kNx), A_pin(model::kNx, model::kNx),
      A_masked(model::kNx, model::kNx), B(model::kNx, nu), C(1, model::kNx);
  plant.linearize(st, u, A_stick, B, C);
  std::array<bool, model::kNumContacts> mask{};
  mask[model::kBallL] = true;
  plant.set_linearize_pinned(mask);
  plant.linearize(st, u, A_masked, B, C);  // touching: the mask does nothing
  gait::BipedState air = st;
  air.s.contact.mode[model::kBallL] = model::ContactMode::kAir;
  plant.linearize(air, u, A_pin, B, C);
  plant.set_linearize_pinned({});
  plant.linearize(air, u, A_air, B, C);

  EXPECT_EQ((A_masked - A_stick).cwiseAbs().maxCoeff(), 0.0);
  const double pin_size = (A_stick - A_air).cwiseAbs().maxCoeff();
  EXPECT_GT(pin_size, 1e4);  // the ball's springs are in A: K_gy / (the foot's mass) ~ 1e6
  EXPECT_LE((A_pin - A_stick).cwiseAbs().maxCoeff(), 1e-6 * pin_size);
}

}  // namespace
}  // namespace biped
