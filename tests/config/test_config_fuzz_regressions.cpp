// Regression tests for what fuzzing the config loader found (tests/fuzz/fuzz_config.cpp,
// scripts/fuzz.sh). Each input is the finding, minimized, as a string literal; each test
// states what it found and what the loader must do instead: throw ConfigError (the loader's
// one answer to bad input), or load.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "config/error.hpp"
#include "config/run_config.hpp"

namespace {

using namespace biped::config;

// Loads text with overrides; returns the ConfigError's message, or "" when it loaded.
std::string load_error(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_run_config_text(text, "<fuzz>", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// Found: stack overflow (AddressSanitizer) in flatten(), yaml_reader.cpp. An alias inside its
// own anchor makes an override value a cycle, and flattening its maps into keys recursed
// forever. The file itself may hold the same cycle: the reader follows the schema, not the
// tree, so there it is only a wrong type or an unknown key.
TEST(ConfigFuzz, RecursiveAliasInAnOverrideIsAnError) {
  const std::string e = load_error("", {"body={a: &x {b: *x}}"});
  EXPECT_NE(e.find("--set body={a: &x {b: *x}}: body.a.b.b."), std::string::npos) << e;
  EXPECT_NE(e.find("nested more than 16 keys deep (a recursive alias?)"), std::string::npos) << e;
  // the seed that found it: the cycle in a "#set" comment line (the fuzzer's override) and
  // in the file
  EXPECT_NE(load_error("body: &x {segments: {trunk: *x}}\n", {"body={a: &x {b: *x}}"}), "");
  EXPECT_NE(load_error("body: &x {segments: {trunk: *x}}\n"), "");
}

// The same bound catches a cycle through a list-free chain of maps of any length.
TEST(ConfigFuzz, RecursiveAliasTwoMapsLongInAnOverrideIsAnError) {
  EXPECT_NE(load_error("", {"joints={a: &x {b: {c: *x}}}"}).find("a recursive alias?"),
            std::string::npos);
}

// Not found by the fuzzer, but the other half of the same fix: without a cycle, aliases can
// still repeat a map exponentially often (2^20 keys from 20 short lines, the "billion
// laughs"), which flatten would enumerate for minutes. Over 1000 keys is an error.
TEST(ConfigFuzz, AliasesRepeatingAMapInAnOverrideAreBounded) {
  std::string value = "{a0: &a0 {x: 1, y: 1}";
  for (int i = 1; i < 20; ++i)
    value += ", a" + std::to_string(i) + ": &a" + std::to_string(i) + " {x: *a" + std::to_string(i - 1) +
             ", y: *a" + std::to_string(i - 1) + "}";
  value += "}";
  const std::string e = load_error("", {"body=" + value});
  EXPECT_NE(e.find("sets more than 1000 keys (an alias repeating a map?)"), std::string::npos) << e;
}

// The bounds are far from any real override: the deepest config key and a map that sets
// every key of a joint section (both joints' keys through all_knees) still load.
TEST(ConfigFuzz, OverrideBoundsLeaveRealOverridesAlone) {
  EXPECT_EQ(load_error("", {"joints.right_knee.stance.stiffness=40"}), "");
  EXPECT_EQ(load_error("", {"joints={all_knees: {actuated: true, stiffness: 30, damping: 2, "
                            "neutral: 0, range: [-130, 0], stop_stiffness: 4000, stop_smoothing: 3, "
                            "stance: {stiffness: 50, damping: 3}}}"}),
            "");
  EXPECT_LT(run_config_keys().size(), 1000u) << "the override leaf bound must exceed the key count";
}

// Found: a hang (libFuzzer timeout), then out of memory, on ",m}\na nout" — 10 bytes. yaml-cpp
// 0.7's LoadAll loops forever on a token that cannot start a node (a stray ','): its parser
// reports the same empty document again and again (yaml-cpp #1040). `biped simulate` on such
// a file never returned. The loader now counts the documents itself and stops there.
TEST(ConfigFuzz, StrayCommaIsASyntaxErrorNotAHang) {
  const std::string e = load_error(",m}\na nout");
  EXPECT_EQ(e, "<fuzz>:1:1: YAML syntax error: unexpected ','");
  EXPECT_EQ(load_error(","), "<fuzz>:1:1: YAML syntax error: unexpected ','");
}

// The same after a complete first document: found from the seed corpus as
// "{: {thigh:asleft}}, foot:\xef{he}"; it is not a second document, and says so.
TEST(ConfigFuzz, StrayCommaAfterTheFirstDocumentIsASyntaxError) {
  EXPECT_EQ(load_error("{: {thigh:asleft}}, foot:\xef{he}\n"), "<fuzz>:1:19: YAML syntax error: unexpected ','");
  EXPECT_EQ(load_error("body: {mass: 70}\n...\n,\n"), "<fuzz>:3:1: YAML syntax error: unexpected ','");
  // a real second document is still named as one, at its root
  EXPECT_EQ(load_error("body: {mass: 70}\n---\nb: 2\n"),
            "<fuzz>:3:1: a second YAML document (after ---); a config file holds one");
}
