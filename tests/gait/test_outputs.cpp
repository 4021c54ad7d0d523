// Controlled outputs (gait/outputs.hpp) through BipedPlant::output_value: names, roles and the
// CoM radial velocity against an independent finite difference.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "gait/biped_plant.hpp"
#include "gait/outputs.hpp"
#include "plant/state.hpp"

namespace biped {
namespace {

TEST(GaitOutputs, ComRadialVelocityIsTheRateOfTheCoMAnkleDistance) {
  // v_r = d/dt |CoM − ankle|: compare with the central difference of the distance along q̇
  // (an independent path: positions only) at random states, for each leg.
  const model::Model m = model::default_model();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-0.6, 0.6), rate(-3.0, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    model::VecQd q, qd;
    q[model::kHipX] = 0.1;
    q[model::kHipY] = 0.95;
    qd[model::kHipX] = 1.2 + 0.2 * rate(rng);
    qd[model::kHipY] = 0.1 * rate(rng);
    for (int k = model::kPhiTrunk; k < model::kNq; ++k) {
      q[k] = ang(rng);
      qd[k] = rate(rng);
    }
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

}  // namespace
}  // namespace biped
