// Strict loading: every class of config error, with its located, documented message
//   <file>:<line>:<column>: <dotted key>: got <value>; expected <what>
//   --set <argument>: <dotted key>: ...
#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "config/error.hpp"
#include "config/run_config.hpp"

namespace {

using namespace biped::config;

std::string bad(const std::string& name) {
  return std::string(BIPED_SOURCE_DIR) + "/tests/data/bad_configs/" + name;
}

// Runs f, which must throw ConfigError at `where` about `key`, with `fragment` in the message.
void expect_error(const std::function<void()>& f, const std::string& where, const std::string& key,
                  const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no ConfigError; expected one at " << where;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.where(), where) << what;
    EXPECT_EQ(e.key(), key) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what << "\n  lacks: " << fragment;
    const std::string head = key.empty() ? where + ": " : where + ": " + key + ": ";
    EXPECT_EQ(what.rfind(head, 0), 0u) << what;
  }
}

void expect_file_error(const std::string& name, const std::string& line_col, const std::string& key,
                       const std::string& fragment) {
  expect_error([&] { load_run_config(bad(name), {}); }, bad(name) + ":" + line_col, key, fragment);
}

void expect_set_error(const std::string& arg, const std::string& key, const std::string& fragment) {
  expect_error([&] { load_run_config("", {arg}); }, "--set " + arg, key, fragment);
}

}  // namespace

// controller.qp_square_root_condition: a number > 0, or ~ (never, the default); a
// value of 0 is refused with its location and what is expected.
TEST(ConfigErrors, QpSquareRootConditionIsAPositiveNumberOrNone) {
  const RunConfig a = load_run_config_text("controller: {qp_square_root_condition: 1e10}\n", "<t>", {});
  ASSERT_TRUE(a.controller.qdmc.qp_square_root_condition.has_value());
  EXPECT_EQ(*a.controller.qdmc.qp_square_root_condition, 1e10);
  const RunConfig b = load_run_config_text("controller: {qp_square_root_condition: ~}\n", "<t>", {});
  EXPECT_FALSE(b.controller.qdmc.qp_square_root_condition.has_value());
  EXPECT_FALSE(load_run_config_text("", "<t>", {}).controller.qdmc.qp_square_root_condition.has_value());
  expect_error([] { load_run_config_text("controller:\n  qp_square_root_condition: 0\n", "<t>", {}); }, "<t>:2:29",
               "controller.qp_square_root_condition", "got \"0\"; expected a number > 0, or ~ for none");
}

TEST(ConfigErrors, IsARuntimeError) {
  const ConfigError e("f.yaml:1:2", "body.mass", "got \"x\"; expected a number");
  const std::runtime_error& base = e;
  EXPECT_STREQ(base.what(), "f.yaml:1:2: body.mass: got \"x\"; expected a number");
}

TEST(ConfigErrors, UnknownKeySuggestsTheClosest) {
  expect_file_error("unknown_key.yaml", "4:5", "joints.left_knee.stifness",
                    "unknown key; did you mean \"stiffness\"?");
}

TEST(ConfigErrors, UnknownKeyWithoutANearOneListsTheKeys) {
  expect_file_error("unknown_section.yaml", "4:1", "weather",
                    "unknown key; the keys here are: body, joints, contact, ground, physics, "
                    "integrator, simulation, initial_state, controller");
}

TEST(ConfigErrors, StringWhereANumberIsExpected) {
  expect_file_error("wrong_type.yaml", "3:9", "body.mass",
                    "got \"heavy\"; expected a number > 0 and ≤ 500 (kg)");
}

TEST(ConfigErrors, QuotedStringWhereABoolIsExpected) {
  expect_file_error("quoted_bool.yaml", "3:12", "contact.enabled",
                    "got the quoted string \"true\"; expected true or false");
}

TEST(ConfigErrors, MapWhereAListIsExpected) {
  expect_file_error("map_for_list.yaml", "4:11", "body.foot.heel",
                    "got a map; expected a list of 2 numbers, each ≥ -1 and ≤ 1 (m)");
}

TEST(ConfigErrors, ScalarWhereASectionIsExpected) {
  expect_file_error("not_a_section.yaml", "3:14", "joints.left_knee",
                    "got \"5\"; expected a map (a section with keys: actuated, stiffness, damping,");
}

TEST(ConfigErrors, ListOfTheWrongLength) {
  expect_file_error("wrong_length.yaml", "3:6", "initial_state.q",
                    "got [0, 1.0, 0]; expected a list of 9 numbers (2 × m, 7 × deg), or ~ for none");
}

TEST(ConfigErrors, BadListItemNamesItsIndex) {
  expect_file_error("bad_list_item.yaml", "3:22", "initial_state.qdot[4]",
                    "got \"fast\"; expected a number (deg/s)");
}

TEST(ConfigErrors, OutOfRange) {
  expect_file_error("out_of_range.yaml", "4:16", "joints.left_knee.stiffness",
                    "got \"-5\"; expected a number ≥ 0 (N m/rad)");
}

TEST(ConfigErrors, IntervalWithMinNotBelowMax) {
  expect_file_error("bad_interval.yaml", "4:12", "joints.right_hip.range",
                    "got [120, -30]; expected a list [min, max] of 2 numbers with min < max");
}

TEST(ConfigErrors, BadChoice) {
  expect_file_error("bad_choice.yaml", "3:12", "initial_state.posture",
                    "got \"lying\"; expected one of: standing");
}

TEST(ConfigErrors, DuplicateKey) {
  expect_file_error("duplicate_key.yaml", "5:3", "body.mass",
                    "duplicate key (first given at line 3, column 3)");
}

TEST(ConfigErrors, YamlSyntaxError) {
  // yaml-cpp reports the unclosed flow list where it gives up: the end of the file.
  expect_file_error("syntax_error.yaml", "6:1", "", "YAML syntax error: end of sequence flow not found");
}

TEST(ConfigErrors, MissingFile) {
  const std::string path = bad("no_such_file.yaml");
  expect_error([&] { load_run_config(path, {}); }, path, "",
               "cannot read the config file (No such file or directory)");
}

TEST(ConfigErrors, DirectoryInsteadOfAFile) {
  const std::string path = std::string(BIPED_SOURCE_DIR) + "/tests/data/bad_configs";
  expect_error([&] { load_run_config(path, {}); }, path, "", "cannot read the config file (it is a directory)");
}

TEST(ConfigErrors, RootMustBeAMap) {
  expect_error([] { load_run_config_text("- 1\n- 2\n", "list.yaml", {}); }, "list.yaml:1:1", "",
               "got [1, 2]; expected a map of sections");
  expect_error([] { load_run_config_text("a: 1\n---\nb: 2\n", "two.yaml", {}); }, "two.yaml:3:1", "",
               "a second YAML document");
}

TEST(ConfigErrors, NullWhereANumberIsExpected) {
  expect_error([] { load_run_config_text("body:\n  mass:\n", "null.yaml", {}); }, "null.yaml:2:3",
               "body.mass", "got nothing (null); expected a number");
}

TEST(ConfigErrors, IntegerAndNonFiniteNumbers) {
  expect_error([] { load_run_config_text("integrator:\n  max_steps_per_call: 2.5\n", "i.yaml", {}); },
               "i.yaml:2:23", "integrator.max_steps_per_call", "got \"2.5\"; expected an integer ≥ 1");
  expect_error([] { load_run_config_text("simulation:\n  duration: .inf\n", "i.yaml", {}); },
               "i.yaml:2:13", "simulation.duration", "got \".inf\"; expected a number > 0 (s)");
}

TEST(ConfigErrors, UnknownKeyInsideABroadcastSection) {
  expect_error([] { load_run_config_text("joints:\n  all_knees: {dampin: 2}\n", "j.yaml", {}); },
               "j.yaml:2:15", "joints.all_knees.dampin", "did you mean \"damping\"?");
}

// ---- --set ----

TEST(ConfigErrors, SetUnknownPath) {
  expect_set_error("body.mas=70", "body.mas", "unknown key; did you mean \"mass\"?");
  expect_set_error("weather.rain=1", "weather", "unknown key");
}

TEST(ConfigErrors, SetBadValue) {
  expect_set_error("joints.left_knee.stiffness=soft", "joints.left_knee.stiffness",
                   "got \"soft\"; expected a number ≥ 0 (N m/rad)");
  expect_set_error("body={mass: 70, height: tall}", "body.height", "got \"tall\"; expected a number");
  expect_set_error("body.mass.x=1", "body.mass", "got a map; expected a number");
}

TEST(ConfigErrors, SetValueSyntaxError) {
  expect_set_error("initial_state.q=[1, 2", "initial_state.q", "YAML syntax error in the value");
}

TEST(ConfigErrors, SetWithoutKeyValueForm) {
  expect_set_error("body.mass", "", "expected key=value");
  expect_set_error("body..mass=1", "", "bad key \"body..mass\"");
  expect_set_error("=1", "", "bad key \"\"");
}

TEST(ConfigErrors, SetErrorsNameTheArgumentEvenWithAFile) {
  const std::string good = std::string(BIPED_SOURCE_DIR) + "/tests/data/good_configs/overrides_after_scaling.yaml";
  expect_error([&] { load_run_config(good, {"body.mass=70", "joints.left_knee.range=[5, -5]"}); },
               "--set joints.left_knee.range=[5, -5]", "joints.left_knee.range", "min < max");
  // A file error is still the file's, with overrides present.
  expect_error([&] { load_run_config(bad("out_of_range.yaml"), {"body.mass=70"}); },
               bad("out_of_range.yaml") + ":4:16", "joints.left_knee.stiffness", "≥ 0");
}
