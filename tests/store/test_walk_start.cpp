// A walk that starts where a recorded walk was (store/walk_start.hpp,
// initial_state.posture: recorded). The independent reference is the recorded walk itself:
// its state at a toe-off, restored (q, q̇, contact modes, stick anchors from the recorded
// ground reaction forces, u(k−1)) and walked on with the same config, must retrace the
// original's next step — the same heel-contact time and step length to rounding — until the
// closed loop's chaos lets them part (README "Walking": one walk is one sample). The restart
// itself differs from the original only at rounding level (the integrator starts afresh), and
// how far the step amplifies that depends on the gait. Measured with session 9's basic gait:
// heel contact 1.4e-8 s, S 3.7e-8 m, the posture half-way 1.0e-7 rad; without the restored
// anchors (and the fit check that refuses them) 7.4e-5 s, 9.8e-5 m and 1.5e-4 rad; without
// the restored torques 0.021 s, 10 mm and 0.092 rad. (With the thigh-rate objective at γ 10,
// a gait tried in session 9, the same restart ended 1.2e-5 m off: a gait change can need these
// tolerances re-measured, not widened blindly.) A state that does not fit the model is
// refused, not walked.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../common/temp_dir.hpp"
#include "../common/sample_at.hpp"
#include "config/run_config.hpp"
#include "gait/summary.hpp"
#include "gait/walker.hpp"
#include "plant/plant.hpp"
#include "store/hdf5.hpp"
#include "store/trajectory.hpp"
#include "store/walk.hpp"
#include "store/walk_start.hpp"

using namespace biped;

namespace {

config::RunConfig basic_config() {
  return config::load_run_config(std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml");
}

// The basic gait's first 2.5 s (toe-offs at 0, 0.675, 1.425 and 2.13 s), written as
// `biped simulate` writes it.
struct Recorded {
  biped::testing::TempDir dir;
  std::string path = dir.file("walk.h5");
  gait::WalkResult walk;
  Recorded() {
    const config::RunConfig c = basic_config();
    gait::WalkSettings ws;
    ws.max_duration_s = 2.5;
    walk = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator, c.initial.walking, ws);
    store::File f(path, store::FileMode::kCreateTruncate);
    store::Group run = f.create_group("runs/0");
    store::write_walk(run, walk, gait::summarize(c.model, walk));
  }
};

const Recorded& recorded() {
  static const Recorded r;
  return r;
}

using biped::testing::sample_at;

}  // namespace

// The restored state is the recorded sample's, and the contact forces it gives are the
// recorded ones (the anchors are what makes the horizontal ones agree).
TEST(WalkStart, RestoresTheRecordedStateAtTheToeOff) {
  const Recorded& rec = recorded();
  ASSERT_GE(rec.walk.steps.size(), 3u) << rec.walk.status << ": " << rec.walk.message;
  const config::RunConfig c = basic_config();
  const gait::StepRecord& step = rec.walk.steps[2];
  const gait::StartState s = store::read_walk_start(rec.path, 3, c.model);
  EXPECT_EQ(s.stance_side, 1 - step.swing_side);
  EXPECT_EQ(s.state.t_s, 0.0);
  const plant::Trajectory& tr = rec.walk.trajectory;
  const std::size_t i = sample_at(tr, step.t_toe_off_s);
  ASSERT_NEAR(tr.time_s[i], step.t_toe_off_s, 1e-9);
  for (int j = 0; j < model::kNq; ++j) {
    EXPECT_EQ(s.state.x[j], tr.q[i][static_cast<std::size_t>(j)]) << j;
    EXPECT_EQ(s.state.x[model::kNq + j], tr.qd[i][static_cast<std::size_t>(j)]) << j;
  }
  for (int j = 0; j < model::kNumJoints; ++j) EXPECT_EQ(s.u_Nm[static_cast<std::size_t>(j)], tr.u_Nm[i][static_cast<std::size_t>(j)]);
  int sticking = 0;
  const auto terms = plant::evaluate_terms(c.model, s.state, model::PlantInput{});
  for (int p = 0; p < model::kNumContacts; ++p) {
    EXPECT_EQ(static_cast<int>(s.state.contact.mode[p]), tr.contact_mode[i][static_cast<std::size_t>(p)]) << p;
    if (s.state.contact.mode[p] == model::ContactMode::kAir) continue;
    sticking += s.state.contact.mode[p] == model::ContactMode::kStick;
    EXPECT_NEAR(terms.contact[p].fx, tr.grf_N[i][2 * static_cast<std::size_t>(p)], 1e-6) << p;
    EXPECT_NEAR(terms.contact[p].fy, tr.grf_N[i][2 * static_cast<std::size_t>(p) + 1], 1e-6) << p;
  }
  EXPECT_GE(sticking, 1);  // the stance foot: its anchors were restored, not reset
}

// Walked on from toe-off 3 with the same config, the walk retraces the original's step 3:
// heel contact after the same time, the same step length, the same posture half-way.
TEST(WalkStart, ContinuationRetracesTheRecordedStep) {
  const Recorded& rec = recorded();
  ASSERT_GE(rec.walk.steps.size(), 3u);
  const gait::StepRecord& orig = rec.walk.steps[2];
  ASSERT_GT(orig.t_heel_contact_s, 0.0);
  const config::RunConfig c = basic_config();
  gait::WalkSettings ws;
  ws.max_duration_s = 0.9;
  const gait::WalkResult w = gait::walk(c.model, c.gait, c.controller.qdmc, c.integrator,
                                        store::read_walk_start(rec.path, 3, c.model), ws);
  ASSERT_GE(w.steps.size(), 1u) << w.status << ": " << w.message;
  const gait::StepRecord& s = w.steps.front();
  EXPECT_EQ(s.swing_side, orig.swing_side);
  EXPECT_NEAR(s.planned_step_time_s, orig.planned_step_time_s, 1e-9);
  EXPECT_NEAR(s.t_heel_contact_s, orig.t_heel_contact_s - orig.t_toe_off_s, 1e-5);
  EXPECT_NEAR(s.step_length_m, orig.step_length_m, 1e-5);
  const double mid = 0.5 * (orig.t_heel_contact_s - orig.t_toe_off_s);
  const auto& a = rec.walk.trajectory.q[sample_at(rec.walk.trajectory, orig.t_toe_off_s + mid)];
  const auto& b = w.trajectory.q[sample_at(w.trajectory, mid)];
  for (std::size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j], b[j], 1e-6) << j;
}

// What cannot be started from is refused with the file and the reason.
TEST(WalkStart, RefusesWhatDoesNotFit) {
  const Recorded& rec = recorded();
  const config::RunConfig c = basic_config();
  const auto message = [&](const std::string& path, int k, const model::Model& m) -> std::string {
    try {
      store::read_walk_start(path, k, m);
    } catch (const store::StoreError& e) {
      return e.what();
    }
    return "";
  };
  const std::string few = message(rec.path, 99, c.model);
  EXPECT_NE(few.find("toe-off 99 was asked (expected 1 to 4)"), std::string::npos) << few;
  EXPECT_NE(few.find(rec.path), std::string::npos) << few;

  model::Model slope = c.model;  // the file's level-ground state stands in or above a slope
  slope.ground.slope = 0.1;
  const std::string ground = message(rec.path, 3, slope);
  EXPECT_NE(ground.find("another ground, contact model or body"), std::string::npos) << ground;

  biped::testing::TempDir d;
  {
    store::File f(d.file("passive.h5"), store::FileMode::kCreateTruncate);
    store::Group run = f.create_group("runs/0");
    store::write_trajectory(run, rec.walk.trajectory);  // a trajectory, but no steps
  }
  const std::string none = message(d.file("passive.h5"), 1, c.model);
  EXPECT_NE(none.find("holds no walk at /runs/0"), std::string::npos) << none;
  {  // a sweep's file holds a walk per point, /runs/<point>: run 3 here, no run 0
    store::File f(d.file("sweep.h5"), store::FileMode::kCreateTruncate);
    store::Group run = f.create_group("runs/3");
    store::write_walk(run, rec.walk, gait::summarize(c.model, rec.walk));
  }
  EXPECT_NE(message(d.file("sweep.h5"), 2, c.model).find("holds no walk at /runs/0"), std::string::npos);
  const gait::StartState three = store::read_walk_start(d.file("sweep.h5"), 2, c.model, 3);
  const gait::StartState zero = store::read_walk_start(rec.path, 2, c.model);
  EXPECT_EQ(three.state.x, zero.state.x);
  EXPECT_EQ(three.stance_side, zero.stance_side);
  EXPECT_NE(message(d.file("missing.h5"), 1, c.model), "");
}

// The config names the start; walk_start_of reads it, or builds the walking posture's.
TEST(WalkStart, ConfigSelectsTheStart) {
  const Recorded& rec = recorded();
  const config::RunConfig walking = basic_config();
  const gait::StartState w = store::walk_start_of(walking);
  EXPECT_EQ(w.stance_side, walking.initial.walking.stance_side);
  for (double u : w.u_Nm) EXPECT_EQ(u, 0.0);
  const config::RunConfig c = config::load_run_config(
      std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml",
      {"initial_state.posture=recorded", "initial_state.recorded.file=" + rec.path, "initial_state.recorded.toe_off=2"});
  EXPECT_EQ(c.initial.recorded.file, rec.path);
  const gait::StartState r = store::walk_start_of(c);
  EXPECT_EQ(r.stance_side, 1 - rec.walk.steps[1].swing_side);
  EXPECT_NE(c.resolved_yaml.find("file: \"" + rec.path + "\""), std::string::npos);
}

// initial_state.recorded.dq / dqdot / du (scripts/stride_map.py's perturbations) add to the
// restored q, q̇ and u(k−1) in the config's units (m, deg, deg/s, N m), and leave the contact
// modes and anchors where the recorded walk had them; all zero, the start is the recorded one.
TEST(WalkStart, ConfigPerturbsTheRecordedStart) {
  const Recorded& rec = recorded();
  const std::vector<std::string> at = {"initial_state.posture=recorded", "initial_state.recorded.file=" + rec.path,
                                       "initial_state.recorded.toe_off=3"};
  const std::string path = std::string(BIPED_SOURCE_DIR) + "/configs/basic_gait.yaml";
  const gait::StartState base = store::walk_start_of(config::load_run_config(path, at));
  const gait::StartState same = store::read_walk_start(rec.path, 3, basic_config().model);
  EXPECT_EQ(base.state.x, same.state.x);
  EXPECT_EQ(base.u_Nm, same.u_Nm);

  std::vector<std::string> sets = at;
  sets.push_back("initial_state.recorded.dq=[0.001, 0, 0, 0, 0, 0.5, 0, 0, 0]");  // m, then deg
  sets.push_back("initial_state.recorded.dqdot=[0, 0, 0, 0, 0, 0, 0, 0, -2]");    // deg/s
  sets.push_back("initial_state.recorded.du=[0, 3, 0, 0, 0, 0]");                 // N m
  const gait::StartState p = store::walk_start_of(config::load_run_config(path, sets));
  constexpr double kDeg = M_PI / 180.0;
  for (int j = 0; j < model::kNx; ++j) {
    const double expected = j == 0 ? 0.001 : j == 5 ? 0.5 * kDeg : j == model::kNq + 8 ? -2.0 * kDeg : 0.0;
    EXPECT_NEAR(p.state.x[j] - base.state.x[j], expected, 1e-12) << j;  // the sum's rounding
  }
  for (std::size_t j = 0; j < p.u_Nm.size(); ++j) EXPECT_EQ(p.u_Nm[j] - base.u_Nm[j], j == 1 ? 3.0 : 0.0) << j;
  for (int c = 0; c < model::kNumContacts; ++c) {
    EXPECT_EQ(p.state.contact.mode[c], base.state.contact.mode[c]) << c;
    EXPECT_EQ(p.state.contact.anchor_x[c], base.state.contact.anchor_x[c]) << c;
    EXPECT_EQ(p.state.contact.anchor_y[c], base.state.contact.anchor_y[c]) << c;
  }
  EXPECT_EQ(p.stance_side, base.stance_side);
}

// The walk's file holds each controller sample's QP story, /runs/0/samples, one row per
// sample as the walk recorded it: here its qp_active (the constraints active at the QP's
// solution). The basic gait's limits (the swing-foot clearance, the back ball's normal force,
// |u| ≤ 250 N m) are active at some samples and not at others.
TEST(WalkStart, FileHoldsEachSamplesActiveConstraints) {
  const Recorded& rec = recorded();
  store::File f(rec.path, store::FileMode::kReadOnly);
  const auto active = f.open_dataset("runs/0/samples/qp_active").read<std::int64_t>().data;
  ASSERT_EQ(active.size(), rec.walk.samples.size());
  int with = 0;
  for (std::size_t i = 0; i < active.size(); ++i) {
    EXPECT_EQ(active[i], rec.walk.samples[i].qp_active) << i;
    EXPECT_GE(active[i], 0) << i;
    with += active[i] > 0;
  }
  EXPECT_GT(with, 0);
  EXPECT_LT(with, static_cast<int>(active.size()));
}

// ... and each sample's QP condition and its linearization's fastest mode, as the walk had them:
// a condition ≥ 1 wherever the QP was solved, a finite growth rate at every sample.
TEST(WalkStart, FileHoldsEachSamplesConditionAndFastestMode) {
  const Recorded& rec = recorded();
  store::File f(rec.path, store::FileMode::kReadOnly);
  const auto cond = f.open_dataset("runs/0/samples/qp_condition").read<double>().data;
  const auto growth = f.open_dataset("runs/0/samples/linear_growth").read<double>().data;
  const auto root = f.open_dataset("runs/0/samples/qp_square_root").read<std::int64_t>().data;
  ASSERT_EQ(root.size(), rec.walk.samples.size());
  for (auto x : root) EXPECT_EQ(x, 0);  // off by default
  ASSERT_EQ(cond.size(), rec.walk.samples.size());
  ASSERT_EQ(growth.size(), rec.walk.samples.size());
  for (std::size_t i = 0; i < cond.size(); ++i) {
    const auto& s = rec.walk.samples[i];
    if (std::isnan(s.qp_condition)) EXPECT_TRUE(std::isnan(cond[i])) << i;
    else EXPECT_EQ(cond[i], s.qp_condition) << i;
    EXPECT_EQ(growth[i], s.linear_growth_per_s) << i;
    EXPECT_TRUE(std::isfinite(growth[i])) << i;
    if (s.qp_status == 0) EXPECT_GE(cond[i], 1.0) << i;
  }
}
