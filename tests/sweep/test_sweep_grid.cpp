// The sweep file (sweep/sweep_spec.hpp): range expansion (end point exactly once, exact
// decimals), lists, the product order, `set`, the hash, and every bad file as a located
// config::ConfigError. No walking: these tests only load configs.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "config/error.hpp"
#include "sweep/sweep_spec.hpp"

namespace {

using biped::config::ConfigError;
using biped::sweep::expand_range;
using biped::sweep::load_sweep_text;
using biped::sweep::SweepSpec;

const std::string kDataDir = std::string(BIPED_SOURCE_DIR) + "/tests/data/sweep";

// "test.yaml:L:C" of the first occurrence of `marker` in `text` (1-based, as the reader).
std::string pos_of(const std::string& text, const std::string& marker) {
  const std::size_t at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << marker;
  int line = 1, col = 1;
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') ++line, col = 1;
    else ++col;
  }
  return "test.yaml:" + std::to_string(line) + ":" + std::to_string(col);
}

SweepSpec load(const std::string& text) { return load_sweep_text(text, "test.yaml", kDataDir); }

// The ConfigError a sweep text throws (fails the test if none).
ConfigError error_of(const std::string& text) {
  try {
    load(text);
  } catch (const ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return ConfigError("", "", "");
}

double decimal(const char* text) { return std::strtod(text, nullptr); }

TEST(SweepGrid, RangeIncludesItsEndPointExactlyOnce) {
  const std::vector<double> s = expand_range("0.50", "0.85", "0.01", "here", "grid.s");
  ASSERT_EQ(s.size(), 36u);
  EXPECT_EQ(s.front(), 0.5);
  EXPECT_EQ(s.back(), 0.85);  // the double the YAML 0.85 reads as, not 0.5 + 35 × 0.01
  // every value is the double nearest its decimal (0.50, 0.51, ...): one rounding, no drift
  for (std::size_t i = 0; i < s.size(); ++i) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0.%02zu", 50 + i);
    EXPECT_EQ(s[i], decimal(buf)) << buf;
  }
  // the paper's push-off speeds
  const std::vector<double> v = expand_range("0.8", "1.5", "0.1", "here", "grid.v");
  ASSERT_EQ(v.size(), 8u);
  const double expected[] = {0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4, 1.5};
  for (std::size_t i = 0; i < 8; ++i) EXPECT_EQ(v[i], expected[i]);
}

TEST(SweepGrid, RangeForms) {
  EXPECT_EQ(expand_range("0.7", "0.7", "0.05", "here", "k"), std::vector<double>{0.7});  // one value
  EXPECT_EQ(expand_range("1", "4", "1", "here", "k"), (std::vector<double>{1, 2, 3, 4}));
  EXPECT_EQ(expand_range("-0.2", "0.1", "0.1", "here", "k"), (std::vector<double>{-0.2, -0.1, 0.0, 0.1}));
  EXPECT_EQ(expand_range("0", "3e-2", "1e-2", "here", "k"), (std::vector<double>{0.0, 0.01, 0.02, 0.03}));
  // more digits than exact integers hold: doubles, the end point set to `to`
  const auto v = expand_range("0.1234567890123456", "0.3234567890123456", "0.1", "here", "k");
  ASSERT_EQ(v.size(), 3u);
  EXPECT_EQ(v.back(), 0.3234567890123456);
}

TEST(SweepGrid, RangeErrors) {
  EXPECT_THROW(expand_range("0.5", "0.85", "0.1", "here", "k"), ConfigError);  // 3.5 steps
  EXPECT_THROW(expand_range("0.5", "0.85", "0", "here", "k"), ConfigError);
  EXPECT_THROW(expand_range("0.5", "0.85", "-0.01", "here", "k"), ConfigError);
  EXPECT_THROW(expand_range("0.9", "0.8", "0.1", "here", "k"), ConfigError);
  EXPECT_THROW(expand_range("0", "1", "1e-9", "here", "k"), ConfigError);  // 1e9 points
  try {
    expand_range("0.5", "0.85", "0.1", "f.yaml:3:4", "grid.gait.step_length");
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.where(), "f.yaml:3:4");
    EXPECT_EQ(e.key(), "grid.gait.step_length");
    EXPECT_NE(e.problem().find("does not divide"), std::string::npos) << e.what();
  }
}

TEST(SweepGrid, ListsRangesAndTheProductOrder) {
  const std::string text =
      "base: base.yaml\n"
      "grid:\n"
      "  gait.push_off_speed: [1.1, 1.25]\n"
      "  gait.step_length: {from: 0.60, to: 0.80, step: 0.10}\n"
      "  gait.trunk_angle: [0, 5]\n";
  const SweepSpec s = load(text);
  ASSERT_EQ(s.axes.size(), 3u);
  EXPECT_EQ(s.num_points(), 2u * 3u * 2u);
  EXPECT_TRUE(s.axes[1].is_range);
  EXPECT_EQ(s.axes[1].numbers, (std::vector<double>{0.6, 0.7, 0.8}));
  EXPECT_EQ(s.axes[0].units, "m/s");
  EXPECT_EQ(s.axes[2].units, "deg");
  // the last axis varies fastest
  EXPECT_EQ(s.axis_indices(0), (std::vector<std::size_t>{0, 0, 0}));
  EXPECT_EQ(s.axis_indices(1), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(s.axis_indices(2), (std::vector<std::size_t>{0, 1, 0}));
  EXPECT_EQ(s.axis_indices(6), (std::vector<std::size_t>{1, 0, 0}));
  EXPECT_EQ(s.axis_indices(11), (std::vector<std::size_t>{1, 2, 1}));
  EXPECT_EQ(s.point_overrides(7),
            (std::vector<std::string>{"gait.push_off_speed=1.25", "gait.step_length=0.6", "gait.trunk_angle=5"}));
  // a point's config is the base with the values on top
  const auto c = s.point_config(7);
  ASSERT_TRUE(c.gait.leg[0].step_length_m && c.gait.leg[1].push_off_speed_m_per_s);
  EXPECT_EQ(*c.gait.leg[0].step_length_m, 0.6);
  EXPECT_EQ(*c.gait.leg[1].push_off_speed_m_per_s, 1.25);
  EXPECT_DOUBLE_EQ(c.gait.trunk_angle_rad, 5.0 * M_PI / 180.0);
}

TEST(SweepGrid, SetAppliesOnTopOfTheBase) {
  const SweepSpec s = load(
      "description: a test\n"
      "base: base.yaml\n"
      "set:\n"
      "  gait.cycles: 3\n"
      "  controller: {torque_limit: 100}\n"
      "grid:\n"
      "  gait.step_length: [0.7]\n"
      "store_trajectories: true\n");
  EXPECT_EQ(s.description, "a test");
  EXPECT_TRUE(s.store_trajectories);
  EXPECT_EQ(s.num_points(), 1u);
  const auto c = s.point_config(0);
  EXPECT_EQ(c.gait.cycles, 3);
  EXPECT_EQ(c.controller.qdmc.torque_limit_Nm, 100.0);
  EXPECT_NE(s.resolved_base_yaml.find("cycles: 3"), std::string::npos);
}

TEST(SweepGrid, HashSeesValuesNotFormatting) {
  const SweepSpec a = load("base: base.yaml\ngrid:\n  gait.step_length: [0.7, 0.75]\n");
  const SweepSpec b = load("# a comment\nbase: base.yaml\ngrid: {gait.step_length: [0.70, 0.750]}\n");
  const SweepSpec c = load("base: base.yaml\ngrid:\n  gait.step_length: [0.7, 0.76]\n");
  const SweepSpec d = load("base: base.yaml\ngrid:\n  gait.step_length: [0.7, 0.75]\nstore_trajectories: true\n");
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_NE(a.hash, c.hash);
  EXPECT_NE(a.hash, d.hash);
}

TEST(SweepGrid, UnknownKeyIsLocated) {
  const std::string t = "base: base.yaml\ngird:\n  gait.step_length: [0.7]\n";
  const ConfigError e = error_of(t);
  EXPECT_EQ(e.where(), pos_of(t, "gird"));
  EXPECT_EQ(e.key(), "gird");
  EXPECT_NE(e.problem().find("did you mean \"grid\""), std::string::npos) << e.what();
  // and inside a range
  const std::string r = "base: base.yaml\ngrid:\n  gait.step_length: {from: 0.5, to: 0.7, stp: 0.1}\n";
  const ConfigError e2 = error_of(r);
  EXPECT_EQ(e2.where(), pos_of(r, "stp"));
  EXPECT_EQ(e2.key(), "grid.gait.step_length.stp");
}

TEST(SweepGrid, BadRangeIsLocated) {
  const std::string missing = "base: base.yaml\ngrid:\n  gait.step_length: {from: 0.5, to: 0.7}\n";
  const ConfigError e1 = error_of(missing);
  EXPECT_EQ(e1.where(), pos_of(missing, "{from"));
  EXPECT_NE(e1.problem().find("missing \"step\""), std::string::npos) << e1.what();

  const std::string text_step = "base: base.yaml\ngrid:\n  gait.step_length: {from: 0.5, to: 0.7, step: small}\n";
  const ConfigError e2 = error_of(text_step);
  EXPECT_EQ(e2.where(), pos_of(text_step, "small"));
  EXPECT_EQ(e2.key(), "grid.gait.step_length.step");

  const std::string scalar = "base: base.yaml\ngrid:\n  gait.step_length: 0.7\n";
  const ConfigError e3 = error_of(scalar);
  EXPECT_EQ(e3.where(), pos_of(scalar, "0.7"));
  EXPECT_NE(e3.problem().find("expected a range"), std::string::npos) << e3.what();
}

TEST(SweepGrid, StepNotDividingTheRangeIsLocated) {
  const std::string t = "base: base.yaml\ngrid:\n  gait.step_length: {from: 0.50, to: 0.85, step: 0.1}\n";
  const ConfigError e = error_of(t);
  EXPECT_EQ(e.where(), pos_of(t, "{from"));
  EXPECT_EQ(e.key(), "grid.gait.step_length");
  EXPECT_NE(e.problem().find("does not divide"), std::string::npos) << e.what();
}

TEST(SweepGrid, UnknownConfigKeyInTheGridIsLocated) {
  const std::string t = "base: base.yaml\ngrid:\n  gait.push_off_speed: [1.2]\n  gait.step_lenght: [0.7]\n";
  const ConfigError e = error_of(t);
  EXPECT_EQ(e.where(), pos_of(t, "gait.step_lenght"));
  EXPECT_EQ(e.key(), "grid.gait.step_lenght");
  EXPECT_NE(e.problem().find("not a config key"), std::string::npos) << e.what();
  EXPECT_NE(e.problem().find("did you mean \"step_length\""), std::string::npos) << e.what();
}

TEST(SweepGrid, ValueTheConfigRefusesIsLocatedAtTheValue) {
  const std::string t = "base: base.yaml\ngrid:\n  gait.step_length: [0.7, -0.2]\n";
  const ConfigError e = error_of(t);
  EXPECT_EQ(e.where(), pos_of(t, "-0.2"));
  EXPECT_EQ(e.key(), "grid.gait.step_length");
  EXPECT_NE(e.problem().find("expected a number > 0"), std::string::npos) << e.what();
  // a bad `set` value names its line
  const std::string s = "base: base.yaml\nset:\n  gait.cycles: many\ngrid:\n  gait.step_length: [0.7]\n";
  const ConfigError e2 = error_of(s);
  EXPECT_EQ(e2.where(), pos_of(s, "gait.cycles"));
  EXPECT_EQ(e2.key(), "set");
}

TEST(SweepGrid, MissingBaseIsLocated) {
  const std::string t = "base: no_such_config.yaml\ngrid:\n  gait.step_length: [0.7]\n";
  const ConfigError e = error_of(t);
  EXPECT_EQ(e.where(), pos_of(t, "no_such_config.yaml"));
  EXPECT_EQ(e.key(), "base");
  EXPECT_NE(e.problem().find("cannot read the base config"), std::string::npos) << e.what();

  const ConfigError e2 = error_of("grid:\n  gait.step_length: [0.7]\n");
  EXPECT_EQ(e2.where(), "test.yaml");
  EXPECT_EQ(e2.key(), "base");
  EXPECT_NE(e2.problem().find("missing"), std::string::npos);
}

TEST(SweepGrid, OtherBadFiles) {
  // no grid, an empty grid, an empty list, a value twice, overlapping axes, an axis also in set
  EXPECT_EQ(error_of("base: base.yaml\n").key(), "grid");
  EXPECT_EQ(error_of("base: base.yaml\ngrid: {}\n").key(), "grid");
  EXPECT_EQ(error_of("base: base.yaml\ngrid:\n  gait.step_length: []\n").key(), "grid.gait.step_length");
  const std::string twice = "base: base.yaml\ngrid:\n  gait.step_length: [0.7, 0.70]\n";
  EXPECT_EQ(error_of(twice).where(), pos_of(twice, "0.70"));
  const std::string overlap = "base: base.yaml\ngrid:\n  gait.step_length: [0.7]\n  gait: [1]\n";
  EXPECT_EQ(error_of(overlap).where(), pos_of(overlap, "gait: [1]"));
  const std::string both = "base: base.yaml\nset: {gait.step_length: 0.7}\ngrid:\n  gait.step_length: [0.7]\n";
  EXPECT_NE(error_of(both).problem().find("also set by set.gait.step_length"), std::string::npos);
  const std::string dup = "base: base.yaml\ngrid:\n  gait.step_length: [0.7]\n  gait.step_length: [0.8]\n";
  EXPECT_EQ(error_of(dup).where(), pos_of(dup, "gait.step_length: [0.8]"));
  // store_trajectories must be a bool
  EXPECT_EQ(error_of("base: base.yaml\ngrid: {gait.step_length: [0.7]}\nstore_trajectories: yes please\n").key(),
            "store_trajectories");
  // a sweep walks: a base without the QDMC controller is refused
  const std::string passive =
      "base: base.yaml\nset: {controller.type: none}\ngrid:\n  gait.step_length: [0.7]\n";
  const ConfigError e = error_of(passive);
  EXPECT_EQ(e.key(), "base");
  EXPECT_NE(e.problem().find("qdmc"), std::string::npos) << e.what();
  // an empty file and a file that is not a map
  EXPECT_THROW(load(""), ConfigError);
  EXPECT_THROW(load("- a\n- b\n"), ConfigError);
}

TEST(SweepGrid, ThePaperGridFile) {
  const SweepSpec s = biped::sweep::load_sweep_file(std::string(BIPED_SOURCE_DIR) + "/sweeps/paper_grid.yaml");
  ASSERT_EQ(s.axes.size(), 2u);
  EXPECT_EQ(s.axes[0].key, "gait.push_off_speed");
  EXPECT_EQ(s.axes[1].key, "gait.step_length");
  EXPECT_EQ(s.axes[0].size(), 8u);
  EXPECT_EQ(s.axes[1].size(), 36u);
  EXPECT_EQ(s.axes[1].numbers.back(), 0.85);
  EXPECT_EQ(s.axes[0].numbers.back(), 1.5);
  EXPECT_EQ(s.num_points(), 288u);
  EXPECT_FALSE(s.store_trajectories);
  const SweepSpec small = biped::sweep::load_sweep_file(std::string(BIPED_SOURCE_DIR) + "/sweeps/small.yaml");
  EXPECT_LE(small.num_points(), 40u);
}

}  // namespace
