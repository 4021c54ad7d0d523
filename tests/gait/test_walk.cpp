// The walker end to end on the basic gait (configs/basic_gait.yaml: its start 1.25 m/s x
// 15 deg, sample time 0.015 s): the first swing phase, driven by the App. B reconstruction
// and the Table C2 end-point objectives, lands its heel at the commanded step length, on
// time; the gait walks three cycles with every step within 10 % of S (issue 4's test);
// every run ends with a status and a message. The walk is not robust to its start (README
// "Walking": 96 of 169 starts walk all 10 cycles), which these tests do not hide: they
// walk the config's start.
#include <gtest/gtest.h>
#include <cmath>
#include <functional>

#include "../common/sample_at.hpp"
#include "config/run_config.hpp"
#include "gait/gait_spec.hpp"
#include "gait/outputs.hpp"
#include "gait/summary.hpp"
#include "gait/walker.hpp"
#include "model/dynamics.hpp"

using namespace biped;

namespace {
config::RunConfig basic_config() {
  return config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
}
gait::WalkResult walk_for(const config::RunConfig& c, double duration_s) {
  gait::WalkSettings ws;
  ws.max_duration_s = duration_s;
  return gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
}
gait::WalkResult first_steps(double duration_s) { return walk_for(basic_config(), duration_s); }
// The model of the tests written before session 23: no human passive moments.
void without_human_passive(config::RunConfig& c) { c.model.riener_edrich = model::HumanPassiveJoints::kNone; }
gait::WalkResult basic_walk(const std::function<void(config::RunConfig&)>& edit, double duration_s) {
  config::RunConfig c = basic_config();
  edit(c);
  return walk_for(c, duration_s);
}
using biped::testing::sample_at;
}  // namespace

// The first swing: S within 10 % of the commanded 0.75 m (measured 0.761 m; session 14's gait
// 0.765), heel contact within 15 % of the reconstructed step time (measured 0.493 s against
// 0.484 s).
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

// Double support and the second swing: the second step within 10 % of S (measured 0.732 m)
// after the first push-off (V_TO measured 1.189 m/s against 1.25; session 14's gait 1.268,
// session 8's 1.242, at
// the sample time 0.03 s 1.120, a transient from the start: the three-cycle test below checks
// V_TO over the walk).
TEST(GaitWalk, SecondStepLandsAtTheCommandedLength) {
  const gait::WalkResult r = first_steps(1.5);
  ASSERT_GE(r.steps.size(), 2u) << r.status << ": " << r.message;
  const gait::StepRecord& s = r.steps[1];
  ASSERT_GT(s.t_heel_contact_s, 0.0) << "no second heel contact: " << r.status << ": " << r.message;
  EXPECT_GT(s.push_off_speed_m_per_s, 0.9);
  EXPECT_NEAR(s.step_length_m, 0.75, 0.075);
}

// Issue 4: a three-cycle walk completes without falling, every step within 10 % of the
// commanded S (measured 0.717-0.761 m over the 8 steps, session 15; 0.710-0.765 in session 9)
// and the push-offs after the first within 10 % of the commanded V_TO on average (measured
// 1.26 m/s), with a summary
// over the cycles.
TEST(GaitWalk, BasicGaitWalksThreeCycles) {
  config::RunConfig c = basic_config();
  c.gait.cycles = 3;
  const gait::WalkResult r = walk_for(c, gait::WalkSettings{}.max_duration_s);
  ASSERT_EQ(r.status, "walked") << r.message;
  ASSERT_GE(r.steps.size(), 6u);
  for (const gait::StepRecord& s : r.steps) {
    if (s.t_heel_contact_s <= 0.0) continue;  // the walk ends at the last cycle's heel contact
    EXPECT_NEAR(s.step_length_m, 0.75, 0.075) << "step at t = " << s.t_heel_contact_s;
  }
  double v_sum = 0.0;
  int v_n = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i)
    if (r.steps[i].push_off_speed_m_per_s > 0.0) {
      v_sum += r.steps[i].push_off_speed_m_per_s;
      ++v_n;
    }
  ASSERT_GE(v_n, 5);
  EXPECT_NEAR(v_sum / v_n, 1.25, 0.125);
  const gait::GaitSummary g = gait::summarize(c.model, r);
  ASSERT_TRUE(g.valid) << g.message;
  EXPECT_GE(g.cycles_measured, 2);
  EXPECT_NEAR(g.step_length_m, 0.75, 0.075);
  EXPECT_GT(g.mean_speed_m_per_s, 0.5);
  // ... and it is a walk: no flight phase (gait/flight.hpp) that could pass for a swing. The
  // longest measured is a 35 ms hop at the end of the first double support (t = 0.663 s;
  // session 14's gait: 20 ms at 2.838 s; session 8's: 27 ms at 0.683 s); session 11's
  // passive-ankle walk's push-off launched flights of 0.17-0.19 s (README "Reproduction").
  for (const gait::FlightPhase& f : g.flights.phases)
    EXPECT_LT(f.duration_s, 0.05) << "flight from t = " << f.t_start_s << " s";
}

// controller.relax_stance_ankle_at_toe_off: the first toe-off's stance ankle does not carry
// the push-off's torque into the swing (measured at the first swing sample: +10.5 N m with
// it, -33.0 N m without, from -27.5 N m held, with the stance-foot-flat objective of sessions
// 2-3 at γ 100; without it the push-off leaves only -6.5 N m); the walks are identical up to
// that toe-off.
TEST(GaitWalk, RelaxedStanceAnkleRestartsFromZeroAtToeOff) {
  auto with = [](bool on) {
    return basic_walk(
        [on](config::RunConfig& c) {
          c.controller.qdmc.relax_stance_ankle_at_toe_off = on;
          c.gait.stance_foot_flat_weight = 100.0;  // where the push-off leaves a large ankle torque
          without_human_passive(c);  // the model it was measured on
          c.gait.front_foot_flat_weight = 0.0;  // and the double support (before session 25)
        },
        0.75);
  };
  const gait::WalkResult a = with(true), b = with(false);
  ASSERT_GE(a.steps.size(), 2u);
  ASSERT_GE(b.steps.size(), 2u);
  const double t_to = a.steps[1].t_toe_off_s;
  ASSERT_EQ(t_to, b.steps[1].t_toe_off_s);
  const int stance_ankle = a.steps[1].swing_side == model::kRight ? model::kAnkleL : model::kAnkleR;
  const std::size_t i0 = sample_at(a.trajectory, t_to - 0.02), i1 = sample_at(a.trajectory, t_to + 0.002);
  EXPECT_EQ(a.trajectory.u_Nm[i0][stance_ankle], b.trajectory.u_Nm[i0][stance_ankle]);  // same walk before
  EXPECT_LT(std::fabs(a.trajectory.u_Nm[i1][stance_ankle]), std::fabs(b.trajectory.u_Nm[i1][stance_ankle]) - 10.0);
}

// controller.double_support_ends_at_toe_off: every double support ends with the back foot
// off the ground, or at twice its planned duration; without it (the clock) some end with the
// back ball still on the ground. At the sample time 0.03 s (session 3's), where the clock
// does end them so; at 0.015 s the planned 0.17 s round up to 0.18 s and the back toe has
// left by then in these steps.
TEST(GaitWalk, DoubleSupportEndsAtTheBackToesLiftOff) {
  auto back_on_ground_at_end = [](const gait::WalkResult& r, const gait::StepRecord& s) {
    const auto& mode = r.trajectory.contact_mode[sample_at(r.trajectory, s.t_next_toe_off_s)];
    const int back = s.swing_side == model::kLeft ? model::kRight : model::kLeft;  // the landed leg is in front
    constexpr auto air = static_cast<std::uint8_t>(model::ContactMode::kAir);  // the record's code
    return mode[model::heel_of(back)] != air || mode[model::ball_of(back)] != air;
  };
  const double planned_s = 0.17;
  const gait::WalkResult on =
      basic_walk([](config::RunConfig& c) {
        c.controller.qdmc.double_support_ends_at_toe_off = true;
        c.controller.qdmc.sample_time_s = 0.03;
      }, 2.5);
  int complete = 0;
  for (const gait::StepRecord& s : on.steps) {
    if (!s.complete) continue;
    ++complete;
    if (back_on_ground_at_end(on, s)) EXPECT_GE(s.t_next_toe_off_s - s.t_heel_contact_s, 2 * planned_s);
  }
  EXPECT_GE(complete, 2);
  const gait::WalkResult off = basic_walk([](config::RunConfig& c) { c.controller.qdmc.sample_time_s = 0.03; }, 2.5);
  int on_ground = 0;
  for (const gait::StepRecord& s : off.steps)
    if (s.complete && back_on_ground_at_end(off, s)) ++on_ground;
  EXPECT_GE(on_ground, 1);
}

// controller.samples_start_at_heel_contact (session 16): the double support's first sample is
// the heel contact itself and the toe-off comes exactly the planned 0.17 s later; on the fixed
// grid (the default) the first sample is the grid's next time, up to a sample later, and the
// double support lasts its 11 whole samples from there.
TEST(GaitWalk, SamplesStartAtTheHeelContactWhenAsked) {
  const double dt = 0.015, ds = 0.17;
  auto first_sample_after = [](const gait::WalkResult& r, double t) {
    for (const gait::SampleRecord& s : r.samples)
      if (s.t_s >= t - 1e-12) return s;
    return gait::SampleRecord{};
  };
  // on the model of session 16, without the human passive moments: with them (session 23) the
  // back toe leaves 5 ms before the planned end, which ends this double support first
  const gait::WalkResult on = basic_walk([](config::RunConfig& c) {
    without_human_passive(c);
    c.controller.qdmc.samples_start_at_heel_contact = true;
  }, 1.5);
  const gait::WalkResult off = basic_walk(without_human_passive, 1.5);
  ASSERT_GE(on.steps.size(), 2u) << on.status << ": " << on.message;
  ASSERT_GE(off.steps.size(), 2u) << off.status << ": " << off.message;
  for (const gait::WalkResult* r : {&on, &off}) {
    const gait::StepRecord& s = r->steps[0];
    ASSERT_TRUE(s.complete);
    const gait::SampleRecord first = first_sample_after(*r, s.t_heel_contact_s);
    EXPECT_EQ(first.phase, gait::Phase::kDoubleSupport);
    if (r == &on) {
      EXPECT_EQ(first.t_s, s.t_heel_contact_s);
      EXPECT_NEAR(s.t_next_toe_off_s - s.t_heel_contact_s, ds, 1e-12);
    } else {
      EXPECT_GT(first.t_s, s.t_heel_contact_s);
      EXPECT_LE(first.t_s, s.t_heel_contact_s + dt + 1e-12);
      EXPECT_NEAR(std::remainder(first.t_s, dt), 0.0, 1e-9);  // on the grid
      EXPECT_NEAR(s.t_next_toe_off_s - first.t_s, 11 * dt, 1e-9);
    }
  }
}

// With double_support_ends_at_toe_off as well, the double support may outlast its planned
// 0.17 s; only the sample across the planned end is cut there, and the samples after it are
// whole ones (none of zero length).
TEST(GaitWalk, SamplesFromTheHeelContactStayWholePastThePlannedDoubleSupport) {
  const gait::WalkResult r = basic_walk([](config::RunConfig& c) {
    without_human_passive(c);  // as the test above
    c.controller.qdmc.samples_start_at_heel_contact = true;
    c.controller.qdmc.double_support_ends_at_toe_off = true;
  }, 1.5);
  ASSERT_GE(r.steps.size(), 2u) << r.status << ": " << r.message;
  ASSERT_TRUE(r.steps[0].complete);
  const double ds_end = r.steps[0].t_heel_contact_s + 0.17;
  EXPECT_GT(r.steps[0].t_next_toe_off_s, ds_end + 0.01);  // outlasted its plan: samples past the end
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const double t0 = r.samples[k - 1].t_s, t1 = r.samples[k].t_s;
    EXPECT_GT(t1 - t0, 1e-6) << "sample " << k << " at " << t1;
    if (t0 > ds_end + 1e-9 && t1 <= r.steps[0].t_next_toe_off_s) EXPECT_NEAR(t1 - t0, 0.015, 1e-9) << k;
  }
}

// controller.swing_time_offset (a diagnostic, session 16): the swing's horizon is App. B's step
// time plus the offset, at the toe-off and at the re-plans; from the same start the first
// swing's plan is the same, and its first horizon longer by the offset's two samples.
TEST(GaitWalk, SwingTimeOffsetLengthensTheSwingsHorizon) {
  const double dt = 0.015, offset = 0.03;
  const gait::WalkResult on =
      basic_walk([&](config::RunConfig& c) { c.controller.qdmc.swing_time_offset_s = offset; }, 0.1);
  const gait::WalkResult off = first_steps(0.1);
  ASSERT_FALSE(on.samples.empty());
  ASSERT_FALSE(off.samples.empty());
  ASSERT_EQ(on.steps.size(), 1u);
  ASSERT_EQ(off.steps.size(), 1u);
  const double T = off.steps[0].planned_step_time_s;
  EXPECT_EQ(on.steps[0].planned_step_time_s, T);  // the step time is App. B's, unchanged
  EXPECT_EQ(off.samples[0].horizon, std::lround(T / dt));
  EXPECT_EQ(on.samples[0].horizon, std::lround((T + offset) / dt));
  EXPECT_EQ(on.samples[0].horizon, off.samples[0].horizon + 2);
  for (std::size_t k = 1; k < std::min(on.samples.size(), off.samples.size()); ++k)
    EXPECT_GT(on.samples[k].horizon, off.samples[k].horizon) << "sample " << k;  // the re-plans too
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

// The torques' own weight ρ (controller.torque_weight, session 16), mapped to joints as λ is:
// per type, the stance leg's own in the swing phase, the push-off's in double support.
TEST(GaitWalk, TorqueWeightMapsToJointsAsTheMoveSuppressionDoes) {
  gait::ControllerSpec c;
  auto w = gait::torque_weight_of(c, false, model::kLeft);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(w[j], 0.0) << j;  // the paper's Eq. 19
  c.torque_weight = {0.1, 0.2, 0.3};
  c.push_off_torque_weight = {0.4, 0.5, 0.6};
  c.stance_torque_weight = {std::nullopt, std::nullopt, 0.9};
  w = gait::torque_weight_of(c, false, model::kRight);
  EXPECT_EQ(w[model::kHipR], 0.1);
  EXPECT_EQ(w[model::kKneeR], 0.2);
  EXPECT_EQ(w[model::kAnkleR], 0.9);  // the stance ankle's own
  EXPECT_EQ(w[model::kAnkleL], 0.3);
  w = gait::torque_weight_of(c, true, model::kRight);
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(w[j], c.push_off_torque_weight[j % 3]) << j;
}

// App. B's femur as the swing hip's flexion (not in the paper): θ_hip = φ_thigh − φ_trunk with
// the trunk at its commanded lean (φ_trunk = −lean), so the hip's reference is the thigh's
// plus the lean; the thigh's and the CoM speed's references are App. B's values as they are.
TEST(GaitWalk, ReconstructedHipFlexionIsTheThighRelativeToTheCommandedTrunk) {
  gait::Objective thigh, hip, speed;
  ASSERT_TRUE(gait::parse_output_name("swing_thigh_angle", thigh.output));
  ASSERT_TRUE(gait::parse_output_name("swing_hip_flexion", hip.output));
  ASSERT_TRUE(gait::parse_output_name("com_velocity_x", speed.output));
  const double thigh_rad = 0.45, lean_rad = 10.0 * M_PI / 180.0;
  EXPECT_EQ(gait::reconstructed_reference(thigh, 1.25, thigh_rad, lean_rad), thigh_rad);
  EXPECT_EQ(gait::reconstructed_reference(speed, 1.25, thigh_rad, lean_rad), 1.25);
  EXPECT_DOUBLE_EQ(gait::reconstructed_reference(hip, 1.25, thigh_rad, lean_rad), thigh_rad + lean_rad);
  EXPECT_EQ(gait::reconstructed_reference(hip, 1.25, thigh_rad, 0.0), thigh_rad);  // upright: the same
  // the hip angle of the heel-contact posture App. B builds: that thigh under a trunk leaning
  // forward by `lean` (φ_trunk = −lean), from the model's own joint-angle map
  model::VecQd q = model::VecQd::Zero();
  q[model::kPhiTrunk] = -lean_rad;
  q[model::kPhiThighL] = thigh_rad;
  EXPECT_DOUBLE_EQ(model::joint_angle(q, model::kHipL), gait::reconstructed_reference(hip, 1.25, thigh_rad, lean_rad));
}

// And in a walk: the swing femur's end point given as the hip's flexion lands the first step
// at the commanded length, as the thigh's does (the README's screen: over the 169 starts it
// walks about as many as Table C2's segment angle).
TEST(GaitWalk, FemurAsTheHipsFlexionLandsTheFirstStep) {
  const gait::WalkResult r = basic_walk(
      [](config::RunConfig& c) {
        for (gait::Objective& o : c.gait.swing.objectives)
          if (o.output.name == "swing_thigh_angle") ASSERT_TRUE(gait::parse_output_name("swing_hip_flexion", o.output));
      },
      0.6);
  ASSERT_GE(r.steps.size(), 1u) << r.status << ": " << r.message;
  const gait::StepRecord& s = r.steps.front();
  ASSERT_GT(s.t_heel_contact_s, 0.0) << "no heel contact: " << r.status << ": " << r.message;
  EXPECT_NEAR(s.step_length_m, 0.75, 0.075);
}

// And in a walk: with ρ 0.2 on the stance ankle the plantarflexion that the swing otherwise
// holds (README "Walking": about −40 N m over a swing) decays; measured over the third swing,
// from its toe-off to its heel contact (−48.4 N m on average without, −3.4 with), on the gait
// before session 18 (the stance hip's λ 1 as the hips'; at its 0.25 the third swing's brake
// is −11.9 N m: the cheap stance hip holds the trunk and the ankle brakes less).
TEST(GaitWalk, TorqueWeightOnTheStanceAnkleLetsItsTorqueDecay) {
  auto mean_stance_ankle = [](const gait::WalkResult& r) {
    const gait::StepRecord& s = r.steps.at(2);
    const int ankle = s.swing_side == model::kRight ? model::kAnkleL : model::kAnkleR;
    double sum = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < r.trajectory.size(); ++i) {
      const double t = r.trajectory.time_s[i];
      if (t < s.t_toe_off_s || t >= s.t_heel_contact_s) continue;
      sum += r.trajectory.u_Nm[i][ankle];
      ++n;
    }
    return n > 0 ? sum / n : NAN;
  };
  auto lambda_1 = [](config::RunConfig& c) { c.controller.qdmc.stance_move_suppression[0] = std::nullopt; };
  const gait::WalkResult off = basic_walk(lambda_1, 2.3);
  const gait::WalkResult on = basic_walk([&](config::RunConfig& c) { lambda_1(c); c.controller.qdmc.stance_torque_weight[2] = 0.2; }, 2.3);
  ASSERT_GE(off.steps.size(), 3u);
  ASSERT_GE(on.steps.size(), 3u);
  ASSERT_GT(off.steps[2].t_heel_contact_s, 0.0);
  ASSERT_GT(on.steps[2].t_heel_contact_s, 0.0);
  const double a_off = mean_stance_ankle(off), a_on = mean_stance_ankle(on);
  EXPECT_LT(a_off, -20.0);                        // plantarflexion held through the swing
  EXPECT_LT(std::fabs(a_on), 0.5 * std::fabs(a_off)) << a_on << " against " << a_off;
}

}  // namespace
}  // namespace biped

// controller.swing_without_reachable_contact: on r = 0.2 with the trunk upright (Sect. 3.3.1)
// App. B's pendulum cannot carry the CoM to its heel contact from the second swing start.
// Without the option (the code's default) the run ends there as "fell: no heel contact
// reachable"; with it (the config's) the swing begins on the previous swing's planned T
// (copied, so bit-equal) and the run goes on until the body itself meets a fall criterion or
// walks.
TEST(GaitWalk, SwingWithoutReachableContactGoesOnOnThePreviousPlan) {
  config::RunConfig c = config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/uphill_r02_upright.yaml");
  EXPECT_TRUE(c.controller.qdmc.swing_without_reachable_contact);
  c.gait.front_foot_flat_weight = 0.0;  // the double support it was measured on (before session 25)
  c.controller.qdmc.swing_without_reachable_contact = false;
  const gait::WalkResult stop = walk_for(c, 4.0);
  ASSERT_EQ(stop.status, "fell");
  EXPECT_EQ(stop.message.rfind("no heel contact reachable", 0), 0u) << stop.message;
  EXPECT_EQ(stop.unplanned_swings, 0);
  c.controller.qdmc.swing_without_reachable_contact = true;
  const gait::WalkResult on = walk_for(c, 4.0);
  EXPECT_GE(on.unplanned_swings, 1);
  EXPECT_GT(on.t_end_s, stop.t_end_s + 0.1);
  int copied = 0;
  for (std::size_t k = 1; k < on.steps.size(); ++k)
    copied += on.steps[k].planned_step_time_s == on.steps[k - 1].planned_step_time_s;
  EXPECT_EQ(copied, on.unplanned_swings);
  // the two runs are the same walk up to the swing start where the default one stopped
  ASSERT_GE(on.steps.size(), stop.steps.size());
  for (std::size_t k = 0; k < stop.steps.size(); ++k)
    EXPECT_EQ(on.steps[k].t_toe_off_s, stop.steps[k].t_toe_off_s) << k;
  std::printf("default: %s at %.2f s; with the option: %s at %.2f s (%d unplanned swings): %s\n", stop.status.c_str(),
              stop.t_end_s, on.status.c_str(), on.t_end_s, on.unplanned_swings, on.message.c_str());
}

// controller.linearization / push_off_linearization phase_start: each phase's model is the
// linearization at its first sample, so every sample of a phase reports that model's fastest
// mode; with every_sample (the default) the model, and its fastest mode, change within a
// phase. The walk itself falls within about two steps (README "Linearized once per phase").
TEST(GaitWalk, LinearizationAtThePhaseStartHoldsThePhasesModel) {
  auto with = [](control::LinearizationPoint p) {
    return basic_walk(
        [p](config::RunConfig& c) {
          c.controller.qdmc.linearization = p;
          c.controller.qdmc.push_off_linearization = p;
        },
        0.9);
  };
  const gait::WalkResult kept = with(control::LinearizationPoint::kPhaseStart);
  const gait::WalkResult every = with(control::LinearizationPoint::kEverySample);
  ASSERT_GE(kept.samples.size(), 40u);
  ASSERT_GE(every.samples.size(), 40u);
  // the first sample is the same model either way
  EXPECT_EQ(kept.samples[0].linear_growth_per_s, every.samples[0].linear_growth_per_s);
  auto changes_within_phases = [](const gait::WalkResult& r) {
    int phases = 1, changes = 0;
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      const bool same_phase = r.samples[i].phase == r.samples[i - 1].phase;
      if (!same_phase) ++phases;
      else if (r.samples[i].linear_growth_per_s != r.samples[i - 1].linear_growth_per_s) ++changes;
    }
    return std::make_pair(phases, changes);
  };
  const auto [kept_phases, kept_changes] = changes_within_phases(kept);
  const auto [every_phases, every_changes] = changes_within_phases(every);
  EXPECT_GE(kept_phases, 2);  // a swing and a double support at least
  EXPECT_EQ(kept_changes, 0);
  EXPECT_GT(every_changes, 20);
}
