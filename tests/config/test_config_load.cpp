// Config loading: defaults, round trip, scaling and override order, unit conversion, --set.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "config/binding.hpp"
#include "config/run_config.hpp"

namespace {
using namespace biped;
using namespace biped::config;


std::string source_dir() { return BIPED_SOURCE_DIR; }
std::string bad(const std::string& name) {
  return source_dir() + "/tests/data/bad_configs/" + name;
}
std::string good(const std::string& name) {
  return source_dir() + "/tests/data/good_configs/" + name;
}

// Field-by-field equality of two run configs (not source_path / resolved_yaml), exact.
void expect_same(const RunConfig& a, const RunConfig& b) {
  const auto& ma = a.model;
  const auto& mb = b.model;
  EXPECT_EQ(a.body_mass_kg, b.body_mass_kg);
  EXPECT_EQ(ma.body.height_m, mb.body.height_m);
  EXPECT_EQ(ma.body.head_top_above_hip_m, mb.body.head_top_above_hip_m);
  for (int i = 0; i < model::kNumSegments; ++i) {
    SCOPED_TRACE(model::kSegmentNames[i]);
    const auto& sa = ma.body.segment[i];
    const auto& sb = mb.body.segment[i];
    EXPECT_EQ(sa.mass_kg, sb.mass_kg);
    EXPECT_EQ(sa.length_m, sb.length_m);
    EXPECT_EQ(sa.com_local_m.x, sb.com_local_m.x);
    EXPECT_EQ(sa.com_local_m.y, sb.com_local_m.y);
    EXPECT_EQ(sa.inertia_kgm2, sb.inertia_kgm2);
  }
  const model::Vec2d* pa[] = {&ma.body.foot.heel_local_m, &ma.body.foot.ball_local_m, &ma.body.foot.toe_local_m};
  const model::Vec2d* pb[] = {&mb.body.foot.heel_local_m, &mb.body.foot.ball_local_m, &mb.body.foot.toe_local_m};
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(pa[i]->x, pb[i]->x);
    EXPECT_EQ(pa[i]->y, pb[i]->y);
  }
  for (int i = 0; i < model::kNumJoints; ++i) {
    SCOPED_TRACE(model::kJointNames[i]);
    const auto& ja = ma.joints[i];
    const auto& jb = mb.joints[i];
    EXPECT_EQ(ja.actuated, jb.actuated);
    EXPECT_EQ(ja.passive.stiffness_Nm_per_rad, jb.passive.stiffness_Nm_per_rad);
    EXPECT_EQ(ja.passive.damping_Nms_per_rad, jb.passive.damping_Nms_per_rad);
    EXPECT_EQ(ja.has_stance_variant, jb.has_stance_variant);
    EXPECT_EQ(ja.stance.stiffness_Nm_per_rad, jb.stance.stiffness_Nm_per_rad);
    EXPECT_EQ(ja.stance.damping_Nms_per_rad, jb.stance.damping_Nms_per_rad);
    EXPECT_EQ(ja.neutral_rad, jb.neutral_rad);
    EXPECT_EQ(ja.min_rad, jb.min_rad);
    EXPECT_EQ(ja.max_rad, jb.max_rad);
    EXPECT_EQ(ja.stop_stiffness_Nm_per_rad, jb.stop_stiffness_Nm_per_rad);
    EXPECT_EQ(ja.stop_smoothing_rad, jb.stop_smoothing_rad);
  }
  EXPECT_EQ(ma.contact.stiffness_x_N_per_m, mb.contact.stiffness_x_N_per_m);
  EXPECT_EQ(ma.contact.stiffness_y_N_per_m, mb.contact.stiffness_y_N_per_m);
  EXPECT_EQ(ma.contact.damping_x_Ns_per_m, mb.contact.damping_x_Ns_per_m);
  EXPECT_EQ(ma.contact.damping_y_Ns_per_m, mb.contact.damping_y_Ns_per_m);
  EXPECT_EQ(ma.contact.friction, mb.contact.friction);
  EXPECT_EQ(ma.contact.enabled, mb.contact.enabled);
  EXPECT_EQ(ma.ground.slope, mb.ground.slope);
  EXPECT_EQ(ma.gravity_m_per_s2, mb.gravity_m_per_s2);
  EXPECT_EQ(ma.joint_damping, mb.joint_damping);
  EXPECT_EQ(ma.joint_stops, mb.joint_stops);
  EXPECT_EQ(a.integrator.relative_tolerance, b.integrator.relative_tolerance);
  EXPECT_EQ(a.integrator.absolute_tolerance, b.integrator.absolute_tolerance);
  EXPECT_EQ(a.integrator.max_step_s, b.integrator.max_step_s);
  EXPECT_EQ(a.integrator.max_steps_per_call, b.integrator.max_steps_per_call);
  EXPECT_EQ(a.integrator.max_events_per_call, b.integrator.max_events_per_call);
  EXPECT_EQ(a.simulation.duration_s, b.simulation.duration_s);
  EXPECT_EQ(a.simulation.record_rate_Hz, b.simulation.record_rate_Hz);
  EXPECT_EQ(a.initial.posture, b.initial.posture);
  EXPECT_EQ(a.initial.drop_height_m, b.initial.drop_height_m);
  EXPECT_EQ(a.initial.has_q, b.initial.has_q);
  if (a.initial.has_q && b.initial.has_q) {
    EXPECT_EQ(a.initial.q, b.initial.q);
  }
  EXPECT_EQ(a.initial.qdot, b.initial.qdot);
  EXPECT_EQ(a.controller.type, b.controller.type);
}


constexpr double kDeg = M_PI / 180.0;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

// ---- defaults ----

TEST(ConfigDefaults, BuiltInIsTheModelDefault) {
  const RunConfig c = default_run_config();
  const model::Model m = model::default_model(80.0, 1.90);
  EXPECT_EQ(c.body_mass_kg, 80.0);
  EXPECT_EQ(c.model.body.height_m, 1.90);
  for (int i = 0; i < model::kNumSegments; ++i) {
    EXPECT_EQ(c.model.body.segment[i].mass_kg, m.body.segment[i].mass_kg);
    EXPECT_EQ(c.model.body.segment[i].inertia_kgm2, m.body.segment[i].inertia_kgm2);
  }
  for (int j = 0; j < model::kNumJoints; ++j) {
    EXPECT_EQ(c.model.joints[j].passive.stiffness_Nm_per_rad, m.joints[j].passive.stiffness_Nm_per_rad);
    EXPECT_EQ(c.model.joints[j].min_rad, m.joints[j].min_rad);
    EXPECT_EQ(c.model.joints[j].max_rad, m.joints[j].max_rad);
    EXPECT_EQ(c.model.joints[j].stop_smoothing_rad, m.joints[j].stop_smoothing_rad);
    EXPECT_FALSE(c.model.joints[j].has_stance_variant);
  }
  EXPECT_EQ(c.model.contact.stiffness_y_N_per_m, 1e6);
  EXPECT_EQ(c.model.gravity_m_per_s2, 9.81);
  EXPECT_EQ(c.simulation.duration_s, 1.0);
  EXPECT_EQ(c.simulation.record_rate_Hz, 500.0);
  EXPECT_FALSE(c.initial.has_q);
  EXPECT_EQ(c.controller.type, ControllerType::kNone);
  EXPECT_NEAR(c.model.body.total_mass_kg(), 80.0, 1e-9);
  EXPECT_NEAR(c.model.body.standing_height_m(), 1.90, 1e-9);
  EXPECT_TRUE(c.source_path.empty());
  EXPECT_FALSE(c.resolved_yaml.empty());
}

TEST(ConfigDefaults, FileEqualsBuiltIn) {
  // configs/defaults.yaml must load to exactly the built-in defaults; if this fails after a
  // default changed, update the file (run_config_yaml(default_run_config()) prints the values).
  const RunConfig f = load_run_config(source_dir() + "/configs/defaults.yaml", {});
  expect_same(f, default_run_config());
}

TEST(ConfigDefaults, FileMentionsEveryKey) {
  // Every key appears in configs/defaults.yaml, set or in a comment.
  const std::string text = read_text(source_dir() + "/configs/defaults.yaml");
  for (const KeyDoc& k : run_config_keys()) {
    const std::string leaf = k.key.substr(k.key.rfind('.') + 1);
    EXPECT_NE(text.find(leaf + ":"), std::string::npos) << k.key;
  }
}

TEST(ConfigDefaults, KeyListHasUnitsDefaultsAndDocs) {
  const auto keys = run_config_keys();
  auto find = [&](const std::string& key) -> const KeyDoc* {
    for (const auto& k : keys)
      if (k.key == key) return &k;
    return nullptr;
  };
  const KeyDoc* k = find("joints.left_knee.stiffness");
  ASSERT_NE(k, nullptr);
  EXPECT_EQ(k->unit, "N m/rad");
  EXPECT_EQ(k->default_value, "35");
  EXPECT_EQ(k->allowed, "≥ 0");
  EXPECT_FALSE(k->doc.empty());
  const KeyDoc* r = find("joints.right_hip.range");
  ASSERT_NE(r, nullptr);
  EXPECT_EQ(r->default_value, "[-30, 120]");
  EXPECT_EQ(r->unit, "deg");
  ASSERT_NE(find("joints.all_knees.stiffness"), nullptr);
  EXPECT_EQ(find("joints.all_knees.stiffness")->default_value, "—");
  ASSERT_NE(find("body.segments.thigh.mass"), nullptr);
  ASSERT_NE(find("initial_state.q"), nullptr);
  EXPECT_EQ(find("initial_state.q")->default_value, "~");
  EXPECT_EQ(find("controller.type")->allowed, "one of: none, qdmc");
  for (const auto& key : keys) EXPECT_FALSE(key.doc.empty()) << key.key;
  const std::string md = keys_markdown(keys);
  EXPECT_NE(md.find("| `body.mass` | number | kg |"), std::string::npos);
}

// ---- round trip ----

TEST(ConfigRoundTrip, ResolvedYamlOfDefaultsLoadsToTheSame) {
  const RunConfig a = default_run_config();
  const RunConfig b = load_run_config_text(a.resolved_yaml, "<resolved>", {});
  expect_same(a, b);
  EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);
}

TEST(ConfigRoundTrip, ResolvedYamlOfAnEditedConfigLoadsToTheSame) {
  const RunConfig a = load_run_config(good("overrides_after_scaling.yaml"),
                                      {"joints.right_ankle.neutral=3.3", "ground.slope=0.1",
                                       "initial_state.q=[0.1, 1.0, 1, 2, 3, 4, 5, 6, 7.7]",
                                       "initial_state.qdot=[1, 0, 10, 0, 0, 0, 0, 0, -33.3]",
                                       "integrator.max_step=0.001", "body.height=1.7321",
                                       "joints.left_hip.stop_smoothing=1.7"});
  const RunConfig b = load_run_config_text(a.resolved_yaml, "<resolved>", {});
  expect_same(a, b);
  EXPECT_TRUE(b.initial.has_q);
  EXPECT_TRUE(b.model.joints[model::kKneeL].has_stance_variant);
  EXPECT_EQ(a.resolved_yaml, b.resolved_yaml);
  // The docs form loads to the same as well.
  const RunConfig c = load_run_config_text(run_config_yaml(a, true), "<docs>", {});
  expect_same(a, c);
}

TEST(ConfigRoundTrip, NumbersAreWrittenShortAndExact) {
  EXPECT_EQ(format_number(-30.0 * kDeg, Unit::kDeg), "-30");
  EXPECT_EQ(format_number(1e-6, Unit::kNone), "1.0e-06");
  EXPECT_EQ(format_number(100000.0, Unit::kNone), "100000");
  for (double deg : {0.1, 1.7, 2.0, 33.3, -140.0, 179.9, 1e-7}) {
    const double rad = deg * kDeg;
    const double back = std::strtod(format_number(rad, Unit::kDeg).c_str(), nullptr) * kDeg;
    EXPECT_EQ(back, rad) << deg;
  }
}

// ---- body scaling and overrides ----

TEST(ConfigBody, OverridesApplyAfterScaling) {
  // In the file the thigh override comes before body.mass; it still applies after scaling.
  const RunConfig c = load_run_config(good("overrides_after_scaling.yaml"), {});
  const model::BodyParams w = model::winter_body(70.0, 1.90);
  const auto& s = c.model.body.segment;
  EXPECT_EQ(c.body_mass_kg, 70.0);
  EXPECT_EQ(s[model::kThighR].mass_kg, 9.0);
  EXPECT_EQ(s[model::kThighL].mass_kg, 9.0);
  EXPECT_EQ(s[model::kThighR].length_m, w.segment[model::kThighR].length_m);
  for (int i : {model::kTrunk, model::kShankR, model::kFootR, model::kShankL, model::kFootL}) {
    EXPECT_EQ(s[i].mass_kg, w.segment[i].mass_kg) << model::kSegmentNames[i];
    EXPECT_EQ(s[i].inertia_kgm2, w.segment[i].inertia_kgm2) << model::kSegmentNames[i];
  }
  EXPECT_NEAR(c.model.body.total_mass_kg(), 70.0 - 2 * 7.0 + 2 * 9.0, 1e-9);
}

TEST(ConfigBody, SegmentAndFootOverrides) {
  const RunConfig c = load_run_config_text(
      "body:\n"
      "  height: 1.7\n"
      "  segments:\n"
      "    trunk: {mass: 50, length: 0.5, com: [0.01, 0.3], inertia: 3.5}\n"
      "    foot: {com: [0.05, -0.02]}\n"
      "  foot:\n"
      "    heel: [-0.05, -0.07]\n"
      "    toe: [0.2, -0.07]\n",
      "<test>", {});
  const auto& b = c.model.body;
  EXPECT_EQ(b.segment[model::kTrunk].mass_kg, 50.0);
  EXPECT_EQ(b.segment[model::kTrunk].length_m, 0.5);
  EXPECT_EQ(b.segment[model::kTrunk].com_local_m.x, 0.01);
  EXPECT_EQ(b.segment[model::kTrunk].com_local_m.y, 0.3);
  EXPECT_EQ(b.segment[model::kTrunk].inertia_kgm2, 3.5);
  EXPECT_EQ(b.segment[model::kFootL].com_local_m.x, 0.05);
  EXPECT_EQ(b.segment[model::kFootR].com_local_m.y, -0.02);
  EXPECT_EQ(b.segment[model::kFootR].mass_kg, model::winter_body(80.0, 1.7).segment[model::kFootR].mass_kg);
  EXPECT_EQ(b.foot.heel_local_m.x, -0.05);
  EXPECT_EQ(b.foot.toe_local_m.x, 0.2);
  EXPECT_EQ(b.foot.ball_local_m.x, model::winter_body(80.0, 1.7).foot.ball_local_m.x);
  EXPECT_EQ(b.height_m, 1.7);
}

// ---- joints ----

TEST(ConfigJoints, DegreesInYamlRadiansInside) {
  const RunConfig c = load_run_config_text(
      "joints:\n  right_hip:\n    neutral: 10\n    range: [-20, 100]\n    stop_smoothing: 3\n",
      "<test>", {});
  const auto& j = c.model.joints[model::kHipR];
  EXPECT_DOUBLE_EQ(j.neutral_rad, 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(j.min_rad, -20.0 * kDeg);
  EXPECT_DOUBLE_EQ(j.max_rad, 100.0 * kDeg);
  EXPECT_DOUBLE_EQ(j.stop_smoothing_rad, 3.0 * kDeg);
  EXPECT_EQ(c.model.joints[model::kHipL].neutral_rad, 0.0);  // the other side untouched
}

TEST(ConfigJoints, AllJointsFirstThenPerSide) {
  // all_knees is written after left_knee in the text; it still applies first.
  const RunConfig c = load_run_config_text(
      "joints:\n"
      "  left_knee: {stiffness: 50}\n"
      "  all_knees: {stiffness: 40, damping: 2, actuated: false}\n"
      "  all_hips: {stance: {stiffness: 7}}\n",
      "<test>", {});
  const auto& js = c.model.joints;
  EXPECT_EQ(js[model::kKneeL].passive.stiffness_Nm_per_rad, 50.0);
  EXPECT_EQ(js[model::kKneeR].passive.stiffness_Nm_per_rad, 40.0);
  EXPECT_EQ(js[model::kKneeL].passive.damping_Nms_per_rad, 2.0);
  EXPECT_FALSE(js[model::kKneeL].actuated);
  EXPECT_FALSE(js[model::kKneeR].actuated);
  EXPECT_TRUE(js[model::kAnkleR].actuated);
  EXPECT_TRUE(js[model::kHipR].has_stance_variant);
  EXPECT_TRUE(js[model::kHipL].has_stance_variant);
  EXPECT_EQ(js[model::kHipL].stance.stiffness_Nm_per_rad, 7.0);
  EXPECT_EQ(js[model::kHipL].stance.damping_Nms_per_rad, 4.0);  // the joint's own damping
  EXPECT_FALSE(js[model::kKneeR].has_stance_variant);
}

TEST(ConfigJoints, StanceVariantPresenceAndDefaults) {
  const RunConfig c = load_run_config(good("overrides_after_scaling.yaml"), {});
  const auto& k = c.model.joints[model::kKneeL];
  EXPECT_TRUE(k.has_stance_variant);
  EXPECT_EQ(k.stance.stiffness_Nm_per_rad, 1000.0);
  EXPECT_EQ(k.stance.damping_Nms_per_rad, 2.5);  // not given: the joint's own (all_knees)
  EXPECT_EQ(k.passive.stiffness_Nm_per_rad, 50.0);
  EXPECT_DOUBLE_EQ(k.max_rad, 5.0 * kDeg);
  EXPECT_FALSE(c.model.joints[model::kKneeR].has_stance_variant);
  // ~ removes it again.
  const RunConfig d =
      load_run_config(good("overrides_after_scaling.yaml"), {"joints.left_knee.stance=~"});
  EXPECT_FALSE(d.model.joints[model::kKneeL].has_stance_variant);
}

// ---- other sections ----

TEST(ConfigSections, EveryOtherSectionLoads) {
  const RunConfig c = load_run_config_text(
      "contact: {stiffness_x: 2e5, stiffness_y: 2.0e6, damping_x: 500, damping_y: 5000, "
      "friction: 0.8, enabled: false}\n"
      "ground: {slope: -0.05}\n"
      "physics: {gravity: 0, joint_damping: false, joint_stops: false}\n"
      "integrator: {relative_tolerance: 1e-5, absolute_tolerance: 1e-7, max_step: 0.002, "
      "max_steps_per_call: 5000, max_events_per_call: 50}\n"
      "simulation: {duration: 2.5, record_rate: 1000}\n"
      "initial_state: {posture: standing, drop_height: 0.01, q: [0, 1, 0, 10, 0, 0, -10, 0, 0], "
      "qdot: [1.2, 0, 0, 0, 0, 0, 0, 0, 0]}\n"
      "controller: {type: none}\n",
      "<test>", {});
  EXPECT_EQ(c.model.contact.stiffness_x_N_per_m, 2e5);
  EXPECT_EQ(c.model.contact.friction, 0.8);
  EXPECT_FALSE(c.model.contact.enabled);
  EXPECT_EQ(c.model.ground.slope, -0.05);
  EXPECT_EQ(c.model.gravity_m_per_s2, 0.0);
  EXPECT_FALSE(c.model.joint_damping);
  EXPECT_FALSE(c.model.joint_stops);
  EXPECT_EQ(c.integrator.relative_tolerance, 1e-5);
  EXPECT_EQ(c.integrator.max_step_s, 0.002);
  EXPECT_EQ(c.integrator.max_steps_per_call, 5000);
  EXPECT_EQ(c.integrator.max_events_per_call, 50);
  EXPECT_EQ(c.simulation.duration_s, 2.5);
  EXPECT_EQ(c.simulation.record_rate_Hz, 1000.0);
  EXPECT_EQ(c.initial.drop_height_m, 0.01);
  EXPECT_TRUE(c.initial.has_q);
  EXPECT_EQ(c.initial.q[model::kHipY], 1.0);
  EXPECT_DOUBLE_EQ(c.initial.q[model::kPhiThighR], 10.0 * kDeg);
  EXPECT_DOUBLE_EQ(c.initial.q[model::kPhiThighL], -10.0 * kDeg);
  EXPECT_EQ(c.initial.qdot[model::kHipX], 1.2);
}

TEST(ConfigSections, EmptyFileAndEmptySectionsAreDefaults) {
  expect_same(load_run_config_text("", "<empty>", {}), default_run_config());
  expect_same(load_run_config_text("# nothing\nbody:\njoints: {}\n", "<empty>", {}),
              default_run_config());
}

// ---- --set ----

TEST(ConfigSet, OverridesApplyAfterTheFileInOrder) {
  const RunConfig c = load_run_config(good("overrides_after_scaling.yaml"),
                                      {"body.mass=60", "joints.left_knee.stiffness=45",
                                       "simulation.duration=3", "simulation.duration=4"});
  EXPECT_EQ(c.body_mass_kg, 60.0);
  // The file's thigh override still applies after the rescaling to 60 kg.
  EXPECT_EQ(c.model.body.segment[model::kThighR].mass_kg, 9.0);
  EXPECT_EQ(c.model.body.segment[model::kTrunk].mass_kg, model::winter_body(60.0, 1.9).segment[0].mass_kg);
  EXPECT_EQ(c.model.joints[model::kKneeL].passive.stiffness_Nm_per_rad, 45.0);
  EXPECT_DOUBLE_EQ(c.model.joints[model::kKneeL].max_rad, 5.0 * kDeg);  // the file's, kept
  EXPECT_EQ(c.simulation.duration_s, 4.0);
}

TEST(ConfigSet, MapValueSetsEachKey) {
  const RunConfig c = load_run_config(good("overrides_after_scaling.yaml"),
                                      {"joints.left_knee={damping: 1.5, neutral: -5}"});
  const auto& k = c.model.joints[model::kKneeL];
  EXPECT_EQ(k.passive.damping_Nms_per_rad, 1.5);
  EXPECT_DOUBLE_EQ(k.neutral_rad, -5.0 * kDeg);
  EXPECT_EQ(k.passive.stiffness_Nm_per_rad, 50.0);  // from the file, kept
}

TEST(ConfigSet, WithoutAFile) {
  const RunConfig c = load_run_config("", {"body.mass=70", "initial_state.q=[0, 1, 0, 0, 0, 0, 0, 0, 0]"});
  EXPECT_EQ(c.body_mass_kg, 70.0);
  EXPECT_TRUE(c.initial.has_q);
  EXPECT_TRUE(c.source_path.empty());
}
