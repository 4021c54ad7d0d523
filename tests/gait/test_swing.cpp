// The swing-phase options of issue 4's short steps (README "Walking", the swing leg lagging
// its plan): from the fast start (1.35 m/s, 15°), when the swing ends at the swing foot's
// first touch-down (controller.swing_ends_at_rest false) and with the stance feet's force
// limits on (session 3's basic gait), the first heel lands
// early and short, at the bottom of the foot's arc just after the clearance window (0.324 s
// of the planned 0.455 s, S 0.39 m). Each option keeps the foot up past that point. The
// paper's phase rule (the swing ends when a swing-foot point comes to rest) lets that brush
// slide and the swing go on.
#include <gtest/gtest.h>

#include <cmath>

#include "config/run_config.hpp"
#include "gait/walker.hpp"

namespace biped {
namespace {

gait::WalkResult first_swing(const std::function<void(gait::ControllerSpec&)>& option) {
  config::RunConfig c = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
  c.initial.walking.speed_m_per_s = 1.35;
  c.initial.walking.stance_leg_angle_rad = 15.0 * M_PI / 180.0;
  c.controller.qdmc.swing_ends_at_rest = false;
  c.controller.qdmc.stance_force_limits = true;  // session 3's basic gait, where this was measured
  c.controller.qdmc.stance_move_suppression[0] = std::nullopt;  // its stance hip: λ as the hips' (1)
  c.controller.qdmc.sample_time_s = 0.03;
  c.model.riener_edrich = model::HumanPassiveJoints::kNone;  // its model: no human passive moments
  option(c.controller.qdmc);
  gait::WalkSettings ws;
  ws.max_duration_s = 0.55;
  return gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
}

double first_contact_s(const gait::WalkResult& r) {
  return r.steps.empty() ? 0.0 : r.steps.front().t_heel_contact_s;
}

TEST(GaitSwing, BasicGaitLandsEarlyFromTheFastStart) {
  const gait::WalkResult r = first_swing([](gait::ControllerSpec&) {});
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(first_contact_s(r), 0.2);
  EXPECT_LT(first_contact_s(r), 0.36);  // measured 0.324 s
  EXPECT_LT(r.steps.front().step_length_m, 0.5);  // measured 0.388 m
}

// The paper's rule (the default): the same start's foot brushes the ground at the bottom of
// its arc, slides, lifts off and lands at the planned time (measured 0.443 s, S 0.653 m).
TEST(GaitSwing, TheSwingEndsWhenTheFootComesToRestNotAtItsFirstBrush) {
  const gait::WalkResult r = first_swing([](gait::ControllerSpec& c) { c.swing_ends_at_rest = true; });
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GE(r.brushes, 1);
  EXPECT_GT(first_contact_s(r), 0.4);
  EXPECT_GT(r.steps.front().step_length_m, 0.6);
  // the swing ends at rest: the step's double support starts at its heel-contact time
  EXPECT_DOUBLE_EQ(r.steps.front().t_stick_s, r.steps.front().t_heel_contact_s);
}

// Heights >= 0 after the window: the heel lands on time (measured 0.433 s), still short.
TEST(GaitSwing, GroundLimitAfterTheWindowKeepsTheFootUpToThePlannedContact) {
  const gait::WalkResult r = first_swing([](gait::ControllerSpec& c) { c.clearance_ground_m = 0.0; });
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(first_contact_s(r), 0.4);
}

// The window to the shank's vertical: measured contact 0.475 s, S 0.587 m.
TEST(GaitSwing, ClearanceUntilTheShankIsVerticalKeepsTheFootUpPastItsLowestPoint) {
  const gait::WalkResult r = first_swing([](gait::ControllerSpec& c) { c.clearance_until_shank_vertical = true; });
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(first_contact_s(r), 0.4);
  EXPECT_GT(r.steps.front().step_length_m, 0.5);
}

// The free response with the swing foot passing through the ground runs and lands the foot
// (the plant itself has the ground).
TEST(GaitSwing, SwingFootPredictedInAirStillLandsInThePlant) {
  const gait::WalkResult r = first_swing([](gait::ControllerSpec& c) { c.swing_foot_predicted_in_air = true; });
  ASSERT_FALSE(r.steps.empty());
  EXPECT_GT(first_contact_s(r), 0.2);
  EXPECT_GT(r.steps.front().step_length_m, 0.1);
}

}  // namespace
}  // namespace biped
