// The walker end to end on the basic gait (configs/basic_gait.yaml, its start 1.35 m/s x
// 17 deg): the first swing phase, driven by the App. B reconstruction and the Table C2
// end-point objectives, lands its heel at the commanded step length, on time; the gait walks
// three cycles with every step within 10 % of S (issue 4's test); every run ends with a
// status and a message. The walk is not robust to its start (README "Walking": over 15
// starts 6 land 7 steps or more), which these tests do not hide: they walk the config's start.
#include <gtest/gtest.h>

#include "config/run_config.hpp"
#include "gait/summary.hpp"
#include "gait/walker.hpp"

using namespace biped;

namespace {
gait::WalkResult first_steps(double duration_s) {
  const config::RunConfig c = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  gait::WalkSettings ws;
  ws.max_duration_s = duration_s;
  return gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
}
}  // namespace

// The first swing: S within 10 % of the commanded 0.75 m (measured 0.777 m), heel contact
// within 15 % of the reconstructed step time (measured 0.482 s against 0.492 s).
TEST(GaitWalk, FirstStepLandsAtTheCommandedLength) {
  const gait::WalkResult r = first_steps(0.6);
  ASSERT_GE(r.steps.size(), 1u) << r.status << ": " << r.message;
  const gait::StepRecord& s = r.steps.front();
  ASSERT_GT(s.t_heel_contact_s, 0.0) << "no heel contact: " << r.status << ": " << r.message;
  EXPECT_NEAR(s.step_length_m, 0.75, 0.075);
  const double T = s.t_heel_contact_s - s.t_toe_off_s;
  EXPECT_NEAR(T, s.planned_step_time_s, 0.15 * s.planned_step_time_s);
  EXPECT_GT(s.planned_step_time_s, 0.3);
  EXPECT_LT(s.planned_step_time_s, 0.6);
}

// Double support and the second swing: the first push-off's V_TO within 10 % of the commanded
// 1.25 m/s (measured 1.232) and the second step within 10 % of S (measured 0.758 m).
TEST(GaitWalk, SecondStepLandsAtTheCommandedLength) {
  const gait::WalkResult r = first_steps(1.5);
  ASSERT_GE(r.steps.size(), 2u) << r.status << ": " << r.message;
  const gait::StepRecord& s = r.steps[1];
  ASSERT_GT(s.t_heel_contact_s, 0.0) << "no second heel contact: " << r.status << ": " << r.message;
  EXPECT_NEAR(s.push_off_speed_m_per_s, 1.25, 0.125);
  EXPECT_NEAR(s.step_length_m, 0.75, 0.075);
}

// Issue 4: a three-cycle walk completes without falling, every step within 10 % of the
// commanded S (measured 0.699-0.777 m over the 7 steps), with a summary over the cycles.
TEST(GaitWalk, BasicGaitWalksThreeCycles) {
  config::RunConfig c = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  c.gait.cycles = 3;
  gait::WalkSettings ws;
  const gait::WalkResult r = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
  ASSERT_EQ(r.status, "walked") << r.message;
  ASSERT_GE(r.steps.size(), 6u);
  for (const gait::StepRecord& s : r.steps) {
    if (s.t_heel_contact_s <= 0.0) continue;  // the walk ends at the last cycle's heel contact
    EXPECT_NEAR(s.step_length_m, 0.75, 0.075) << "step at t = " << s.t_heel_contact_s;
  }
  const gait::GaitSummary g = gait::summarize(c.model, r);
  ASSERT_TRUE(g.valid) << g.message;
  EXPECT_GE(g.cycles_measured, 2);
  EXPECT_NEAR(g.step_length_m, 0.75, 0.075);
  EXPECT_GT(g.mean_speed_m_per_s, 0.5);
}

// A run always ends with a status (walked, fell, failed) and, unless it walked, a message;
// the trajectory and the controller's samples are recorded up to the end.
TEST(GaitWalk, EveryRunEndsWithAStatus) {
  const gait::WalkResult r = first_steps(3.0);
  EXPECT_TRUE(r.status == "walked" || r.status == "fell" || r.status == "failed") << r.status;
  if (r.status != "walked") EXPECT_FALSE(r.message.empty());
  ASSERT_GT(r.trajectory.size(), 10u);
  EXPECT_NEAR(r.trajectory.time_s.back(), r.t_end_s, 1e-9);
  EXPECT_FALSE(r.samples.empty());
}

namespace biped {
namespace {

TEST(GaitWalk, StanceMoveSuppressionReplacesTheStanceLegsLambdaInTheSwingOnly) {
  gait::ControllerSpec c;
  c.move_suppression = {1.0, 2.0, 3.0};
  c.push_off_move_suppression = {0.5, 0.6, 0.7};
  // off (~): both legs get the per-type values
  auto l = gait::move_suppression_of(c, false, model::kLeft);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(l[j], c.move_suppression[j % 3]) << j;
  c.stance_move_suppression = {std::nullopt, 0.4, 10.0};  // stance knee and ankle only
  l = gait::move_suppression_of(c, false, model::kLeft);
  EXPECT_EQ(l[model::kHipR], 1.0);
  EXPECT_EQ(l[model::kKneeR], 2.0);
  EXPECT_EQ(l[model::kAnkleR], 3.0);
  EXPECT_EQ(l[model::kHipL], 1.0);  // none: the hip's
  EXPECT_EQ(l[model::kKneeL], 0.4);
  EXPECT_EQ(l[model::kAnkleL], 10.0);
  l = gait::move_suppression_of(c, false, model::kRight);
  EXPECT_EQ(l[model::kAnkleR], 10.0);
  EXPECT_EQ(l[model::kAnkleL], 3.0);
  // double support: the push-off values for both legs
  l = gait::move_suppression_of(c, true, model::kLeft);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(l[j], c.push_off_move_suppression[j % 3]) << j;
}

}  // namespace
}  // namespace biped
