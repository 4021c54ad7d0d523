// Table C2 in YAML: gait.swing / gait.push_off objective and limit lists (config/gait_sections.hpp,
// the list_of, text and number_or_word visitor methods of config/binding.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "config/error.hpp"
#include "config/run_config.hpp"
#include "gait/gait_spec.hpp"

namespace {

using biped::config::ConfigError;
using biped::config::load_run_config;
using biped::config::load_run_config_text;
using biped::config::RunConfig;
using biped::gait::Objective;
using biped::gait::PhaseSpec;
constexpr double kDeg = M_PI / 180.0;

void expect_same_objectives(const PhaseSpec& a, const PhaseSpec& b) {
  ASSERT_EQ(a.objectives.size(), b.objectives.size());
  for (std::size_t i = 0; i < a.objectives.size(); ++i) {
    SCOPED_TRACE("objective " + std::to_string(i));
    const Objective& x = a.objectives[i];
    const Objective& y = b.objectives[i];
    EXPECT_EQ(x.output.name, y.output.name);
    EXPECT_EQ(x.output.quantity, y.output.quantity);
    EXPECT_EQ(x.output.role, y.output.role);
    EXPECT_EQ(x.output.part, y.output.part);
    EXPECT_EQ(x.reconstructed, y.reconstructed);
    EXPECT_EQ(x.trunk_reference, y.trunk_reference);
    EXPECT_EQ(x.reference, y.reference);
    EXPECT_EQ(x.weight, y.weight);
    EXPECT_EQ(x.end_point, y.end_point);
  }
  ASSERT_EQ(a.limits.size(), b.limits.size());
  for (std::size_t i = 0; i < a.limits.size(); ++i) {
    EXPECT_EQ(a.limits[i].output.name, b.limits[i].output.name);
    EXPECT_EQ(a.limits[i].min, b.limits[i].min);
    EXPECT_EQ(a.limits[i].max, b.limits[i].max);
    EXPECT_EQ(a.limits[i].start_fraction, b.limits[i].start_fraction);
    EXPECT_EQ(a.limits[i].active_fraction, b.limits[i].active_fraction);
  }
}

std::string source_dir() { return BIPED_SOURCE_DIR; }

// The error a config text gives (fails the test when it loads).
ConfigError error_of(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    load_run_config_text(yaml, "t.yaml", overrides);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded without error:\n" << yaml;
  return ConfigError("", "", "");
}

TEST(ConfigObjectives, DefaultsAreTableC2) {
  const RunConfig c = load_run_config("");
  expect_same_objectives(c.gait.swing, biped::gait::table_c2_swing());
  expect_same_objectives(c.gait.push_off, biped::gait::table_c2_push_off());
  // spot values of Table C2 in struct units
  EXPECT_EQ(c.gait.swing.objectives[0].output.name, "swing_knee_flexion");
  EXPECT_DOUBLE_EQ(c.gait.swing.objectives[0].reference, 4.0 * kDeg);
  EXPECT_TRUE(c.gait.swing.objectives[1].reconstructed);
  EXPECT_EQ(c.gait.swing.objectives[1].weight, 2e3);
  EXPECT_FALSE(c.gait.swing.objectives[2].end_point);
  EXPECT_TRUE(c.gait.push_off.objectives[0].reconstructed);
}

TEST(ConfigObjectives, DefaultsFileListsTableC2) {
  const RunConfig c = load_run_config(source_dir() + "/configs/defaults.yaml");
  expect_same_objectives(c.gait.swing, biped::gait::table_c2_swing());
  expect_same_objectives(c.gait.push_off, biped::gait::table_c2_push_off());
}

TEST(ConfigObjectives, AListReplacesThePhasesWholeList) {
  // Sect. 3.3.1: the shank vertical at heel contact instead of the knee
  const RunConfig c = load_run_config_text(
      "gait:\n"
      "  swing:\n"
      "    objectives:\n"
      "      - {output: swing_shank_angle, reference: 0, weight: 2000, type: end_point}\n"
      "      - {output: trunk_angle, reference: 10, weight: 200, type: continuous}\n"
      "    limits:\n"
      "      - {output: swing_heel_height, min: 0.02, from: 0.1, to: 0.7}\n",
      "t.yaml");
  ASSERT_EQ(c.gait.swing.objectives.size(), 2u);
  const Objective& o = c.gait.swing.objectives[0];
  EXPECT_EQ(o.output.quantity, biped::gait::Quantity::kSegmentAngle);
  EXPECT_EQ(o.output.role, biped::gait::LegRole::kSwing);
  EXPECT_EQ(o.output.part, 2);
  EXPECT_TRUE(o.end_point);
  EXPECT_FALSE(o.reconstructed);
  EXPECT_DOUBLE_EQ(c.gait.swing.objectives[1].reference, 10.0 * kDeg);  // degrees in YAML
  EXPECT_FALSE(c.gait.swing.objectives[1].trunk_reference);
  ASSERT_EQ(c.gait.swing.limits.size(), 1u);
  EXPECT_EQ(c.gait.swing.limits[0].min, 0.02);  // metres: no conversion
  EXPECT_TRUE(std::isinf(c.gait.swing.limits[0].max));
  EXPECT_EQ(c.gait.swing.limits[0].start_fraction, 0.1);
  EXPECT_EQ(c.gait.swing.limits[0].active_fraction, 0.7);
  // the other phase keeps its defaults
  expect_same_objectives(c.gait.push_off, biped::gait::table_c2_push_off());
}

TEST(ConfigObjectives, SetReplacesAListAndEmptyListsAreAllowed) {
  const RunConfig c = load_run_config(
      "", {"gait.push_off.objectives=[{output: back_knee_flexion, reference: 35, weight: 300, type: end_point}]",
           "gait.swing.objectives=[]"});
  ASSERT_EQ(c.gait.push_off.objectives.size(), 1u);
  EXPECT_DOUBLE_EQ(c.gait.push_off.objectives[0].reference, 35.0 * kDeg);
  EXPECT_TRUE(c.gait.swing.objectives.empty());
}

TEST(ConfigObjectives, ResolvedYamlLoadsBackToTheSameLists) {
  RunConfig c = load_run_config_text(
      "gait:\n"
      "  push_off:\n"
      "    objectives:\n"
      "      - {output: com_velocity_x, reference: 1.3, weight: 150, type: continuous}\n"
      "      - {output: front_ankle_dorsiflexion, reference: trunk, weight: 5, type: end_point}\n"
      "    limits:\n"
      "      - {output: back_ball_normal_force, min: 0, max: 3000}\n",
      "t.yaml");
  const RunConfig back = load_run_config_text(c.resolved_yaml, "resolved");
  expect_same_objectives(back.gait.push_off, c.gait.push_off);
  expect_same_objectives(back.gait.swing, c.gait.swing);
  EXPECT_EQ(back.gait.push_off.objectives[0].reference, 1.3);
  EXPECT_TRUE(back.gait.push_off.objectives[1].trunk_reference);
}

TEST(ConfigObjectives, BadItemsAreLocatedErrors) {
  {
    const ConfigError e = error_of("gait:\n  swing:\n    objectives:\n      - {output: swing_knee_bend, weight: 1}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0].output");
    EXPECT_EQ(e.where(), "t.yaml:4:18");
    EXPECT_NE(e.problem().find("swing_knee_bend"), std::string::npos) << e.problem();
    EXPECT_NE(e.problem().find("knee_flexion"), std::string::npos) << e.problem();  // what is allowed
  }
  {  // `reconstructed` only for the swing femur and the CoM speed
    const ConfigError e =
        error_of("gait:\n  swing:\n    objectives:\n      - {output: swing_knee_flexion, reference: reconstructed}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0].reference");
    const std::string expected = e.problem().substr(e.problem().find("expected"));
    EXPECT_NE(expected.find("\"trunk\""), std::string::npos) << e.problem();
    EXPECT_EQ(expected.find("reconstructed"), std::string::npos) << e.problem();
  }
  {  // the swing hip's flexion may be App. B's femur too; the stance hip's may not
    const RunConfig c = load_run_config_text(
        "gait:\n  swing:\n    objectives:\n      - {output: swing_hip_flexion, reference: reconstructed, weight: 2000, type: end_point}\n",
        "t.yaml");
    ASSERT_EQ(c.gait.swing.objectives.size(), 1u);
    EXPECT_TRUE(c.gait.swing.objectives[0].reconstructed);
    const ConfigError e =
        error_of("gait:\n  swing:\n    objectives:\n      - {output: stance_hip_flexion, reference: reconstructed}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0].reference");
    EXPECT_EQ(e.problem().substr(e.problem().find("expected")).find("reconstructed"), std::string::npos) << e.problem();
  }
  {
    const ConfigError e = error_of("gait:\n  swing:\n    objectives:\n      - {output: trunk_angle, wieght: 1}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0].wieght");
    EXPECT_NE(e.problem().find("did you mean \"weight\""), std::string::npos) << e.problem();
  }
  {
    const ConfigError e = error_of("gait:\n  swing:\n    objectives:\n      - trunk_angle\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0]");
    EXPECT_NE(e.problem().find("expected a map"), std::string::npos) << e.problem();
  }
  {
    const ConfigError e = error_of("gait:\n  swing:\n    objectives: {output: trunk_angle}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives");
    EXPECT_NE(e.problem().find("a list of maps"), std::string::npos) << e.problem();
  }
  {
    const ConfigError e = error_of("gait:\n  swing:\n    objectives:\n      - {output: trunk_angle, type: endpoint}\n");
    EXPECT_EQ(e.key(), "gait.swing.objectives[0].type");
    EXPECT_NE(e.problem().find("end_point"), std::string::npos) << e.problem();
  }
  {
    const ConfigError e = error_of("", {"gait.swing.limits=[{output: swing_heel_height, from: 2}]"});
    EXPECT_EQ(e.key(), "gait.swing.limits[0].from");
    EXPECT_NE(e.where().find("--set"), std::string::npos) << e.where();
  }
}

}  // namespace
