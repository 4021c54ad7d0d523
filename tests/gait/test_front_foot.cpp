// The double-support options for the front foot (README "Walking", the ball slap; "The front
// foot lowered to flat"): the front leg's own move suppression, the ramped reference of the
// front-foot-flat objective, and that objective started at the front ball's touch-down.
#include <gtest/gtest.h>

#include <cmath>

#include "config/run_config.hpp"
#include "gait/control_step.hpp"
#include "gait/gait_spec.hpp"
#include "gait/walker.hpp"
#include "model/types.hpp"

namespace biped {
namespace {

TEST(GaitFrontFoot, MoveSuppressionOfTheFrontLegOnlyInDoubleSupport) {
  gait::ControllerSpec c;
  c.move_suppression = {1.0, 1.0, 1.0};
  c.push_off_move_suppression = {0.3, 0.3, 0.2};
  // not given: both legs alike, as before
  auto l = gait::move_suppression_of(c, true, model::kLeft);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(l[j], c.push_off_move_suppression[j % 3]);
  c.push_off_front_move_suppression[2] = 1.0;  // the front ankle only
  l = gait::move_suppression_of(c, true, model::kLeft);
  EXPECT_EQ(l[model::joint_of(model::kLeft, 2)], 1.0);
  EXPECT_EQ(l[model::joint_of(model::kRight, 2)], 0.2);  // the back ankle keeps the push-off's λ
  EXPECT_EQ(l[model::joint_of(model::kLeft, 1)], 0.3);
  l = gait::move_suppression_of(c, true, model::kRight);
  EXPECT_EQ(l[model::joint_of(model::kRight, 2)], 1.0);
  EXPECT_EQ(l[model::joint_of(model::kLeft, 2)], 0.2);
  // the swing phase ignores it
  l = gait::move_suppression_of(c, false, model::kLeft);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(l[j], 1.0);
  // the front hip (the basic gait's since session 24), with the front ankle's still given
  c.push_off_front_move_suppression[0] = 0.2;
  l = gait::move_suppression_of(c, true, model::kRight);
  EXPECT_EQ(l[model::joint_of(model::kRight, 0)], 0.2);
  EXPECT_EQ(l[model::joint_of(model::kLeft, 0)], 0.3);  // the back hip keeps the push-off's λ
  EXPECT_EQ(l[model::joint_of(model::kRight, 2)], 1.0);
  EXPECT_EQ(l[model::joint_of(model::kRight, 1)], 0.3);
}

// configs/basic_gait.yaml's λ in double support reach the joints as its comment says: the
// front hip 0.2, the back hip and both knees 0.3, the ankles 0.2 (README "The front hip holds
// the trunk in double support").
TEST(GaitFrontFoot, BasicGaitsFrontHipIsCheaperThanItsBackHipInDoubleSupport) {
  const config::RunConfig rc = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  for (int front : {model::kLeft, model::kRight}) {
    const int back = front == model::kLeft ? model::kRight : model::kLeft;
    const auto l = gait::move_suppression_of(rc.controller.qdmc, true, front);
    EXPECT_EQ(l[model::joint_of(front, 0)], 0.2) << front;
    EXPECT_EQ(l[model::joint_of(back, 0)], 0.3) << front;
    for (int side : {front, back}) {
      EXPECT_EQ(l[model::joint_of(side, 1)], 0.3) << side;
      EXPECT_EQ(l[model::joint_of(side, 2)], 0.2) << side;
    }
  }
}

// Session 25: the basic gait and every experiment lower the front foot to flat in double
// support alike (README "The front foot lowered to flat"): γ 50 per rad, flat 0.1 s after the
// heel contact, along the ramp from heel contact.
TEST(GaitFrontFoot, BasicGaitAndExperimentsLowerTheFrontFootAlike) {
  for (const char* name : {"basic_gait", "torque_limits_60", "passive_ankle", "passive_ankle_T_V", "passive_knee_ankle",
                           "uphill_r01_shank", "uphill_r02_trunk10", "uphill_r02_upright", "asymmetric"}) {
    const config::RunConfig rc =
        config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/" + name + ".yaml");
    EXPECT_EQ(rc.gait.front_foot_flat_weight, 50.0) << name;
    EXPECT_EQ(rc.gait.front_foot_flat_time_s, 0.1) << name;
    EXPECT_FALSE(rc.gait.front_foot_flat_after_ball_contact) << name;
  }
}

TEST(GaitFrontFoot, RampedReferenceReachesItsValueAfterTheRampTime) {
  gait::SampleObjective so;
  so.reference = 0.0;
  EXPECT_EQ(gait::ramp_reference(so, 3, 0.03), 0.0);  // no ramp: constant
  so.ramp_from = 0.6;
  so.ramp_time_s = 0.09;  // three samples of 0.03 s
  EXPECT_NEAR(gait::ramp_reference(so, 1, 0.03), 0.4, 1e-12);
  EXPECT_NEAR(gait::ramp_reference(so, 2, 0.03), 0.2, 1e-12);
  EXPECT_NEAR(gait::ramp_reference(so, 3, 0.03), 0.0, 1e-12);
  EXPECT_EQ(gait::ramp_reference(so, 10, 0.03), 0.0);  // flat after the ramp
}

// front_foot_flat_after_ball_contact: the objective starts only when the front ball first
// touches the ground after the heel contact. Up to that touch-down the walk is the walk
// without the objective, input for input; after it the objective acts (the torques differ).
TEST(GaitFrontFoot, FootKeptFlatOnlyFromTheBallsTouchDown) {
  config::RunConfig c = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  gait::WalkSettings ws;
  ws.max_duration_s = 0.7;  // the first swing and its double support
  c.gait.front_foot_flat_weight = 0.0;
  const gait::WalkResult off = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
  c.gait.front_foot_flat_weight = 100.0;
  c.gait.front_foot_flat_after_ball_contact = true;
  const gait::WalkResult on = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
  ASSERT_FALSE(off.steps.empty());
  const gait::StepRecord& s = off.steps.front();
  ASSERT_GT(s.t_heel_contact_s, 0.0) << off.status << ": " << off.message;
  const int front_ball = model::ball_of(s.swing_side);
  double t_ball = 0.0;
  for (const auto& e : off.trajectory.events)
    if (e.t_s > s.t_heel_contact_s && e.point == front_ball && e.from == model::ContactMode::kAir) {
      t_ball = e.t_s;
      break;
    }
  ASSERT_GT(t_ball, s.t_heel_contact_s) << "the front ball never touched down";
  ASSERT_LT(t_ball, s.t_heel_contact_s + 0.15);
  const auto& to = off.trajectory;
  const auto& tn = on.trajectory;
  const std::size_t n = std::min(to.size(), tn.size());
  bool differs_after = false;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(to.time_s[i], tn.time_s[i]);
    if (to.time_s[i] <= t_ball) {
      for (int j = 0; j < model::kNumJoints; ++j) ASSERT_EQ(to.u_Nm[i][j], tn.u_Nm[i][j]) << to.time_s[i];
    } else {
      for (int j = 0; j < model::kNumJoints; ++j) differs_after = differs_after || to.u_Nm[i][j] != tn.u_Nm[i][j];
    }
  }
  EXPECT_TRUE(differs_after);
}

}  // namespace
}  // namespace biped
