// The `biped model` command: table, JSON, exit codes and located config errors on stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

struct Result {
  int rc = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string temp_base() {
  static int n = 0;
  return (std::filesystem::temp_directory_path() /
          ("biped_config_cli_" + std::to_string(::getpid()) + "_" + std::to_string(n++)))
      .string();
}

// Runs `biped <args>` (args already shell-quoted where needed) and collects its output.
Result run_biped(const std::string& args, const std::string& pipe_to = "") {
  const std::string base = temp_base();
  Result r;
  std::string cmd = quote(BIPED_BINARY) + " " + args + " 2>" + quote(base + ".err");
  cmd += pipe_to.empty() ? " >" + quote(base + ".out") : " | " + pipe_to + " >" + quote(base + ".out") + " 2>&1";
  const int status = std::system(cmd.c_str());
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  std::filesystem::remove(base + ".out");
  std::filesystem::remove(base + ".err");
  return r;
}

std::string bad(const std::string& name) {
  return std::string(BIPED_SOURCE_DIR) + "/tests/data/bad_configs/" + name;
}

bool have_python() { return std::filesystem::exists("/usr/bin/python3"); }

}  // namespace

TEST(ConfigCli, ModelPrintsTheDefaultBody) {
  const Result r = run_biped("model");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(total mass\s+80\.00 kg)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(standing height\s+1\.900 m)"))) << r.out;
  for (const char* s : {"trunk", "thigh_r", "shank_l", "foot_l", "heel", "ball", "toe", "right_hip",
                        "left_ankle", "N m/rad", "kg m²"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST(ConfigCli, ModelReadsTheDefaultsFileAndOverrides) {
  const Result r = run_biped("model " + quote(std::string(BIPED_SOURCE_DIR) + "/configs/defaults.yaml") +
                             " --set body.mass=70 --set body.height=1.75");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(total mass\s+70\.00 kg)"))) << r.out;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(standing height\s+1\.750 m)"))) << r.out;
}

TEST(ConfigCli, BadConfigExitsTwoWithTheLocatedMessage) {
  const Result r = run_biped("model " + quote(bad("out_of_range.yaml")));
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find(bad("out_of_range.yaml") +
                       ":4:16: joints.left_knee.stiffness: got \"-5\"; expected a number ≥ 0 (N m/rad)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(ConfigCli, MissingFileAndBadSetExitTwo) {
  const Result missing = run_biped("model " + quote(bad("no_such_file.yaml")));
  EXPECT_EQ(missing.rc, 2);
  EXPECT_NE(missing.err.find("No such file or directory"), std::string::npos) << missing.err;
  const Result set = run_biped("model --set body.mas=70");
  EXPECT_EQ(set.rc, 2);
  EXPECT_NE(set.err.find("--set body.mas=70: body.mas: unknown key; did you mean \"mass\"?"),
            std::string::npos)
      << set.err;
}

TEST(ConfigCli, JsonIsValidAndCarriesTheTotals) {
  const Result r = run_biped("model --json");
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.front(), '{');
  EXPECT_NE(r.out.find("\"total_mass_kg\": 80"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"standing_height_m\": 1.9"), std::string::npos) << r.out;
  if (!have_python()) GTEST_SKIP() << "no /usr/bin/python3 to parse the JSON";
  const Result p = run_biped(
      "model --json --set body.mass=70 --set " + quote("joints.left_knee.stance={stiffness: 900}"),
      "/usr/bin/python3 -c " +
          quote("import json,sys; d=json.load(sys.stdin); "
                "assert abs(d['total_mass_kg']-70) < 1e-9; assert len(d['segments']) == 7; "
                "assert len(d['joints']) == 6; assert d['joints'][4]['stance']['stiffness_Nm_per_rad'] == 900; "
                "print('ok')"));
  EXPECT_EQ(p.rc, 0) << p.out << p.err;
  EXPECT_TRUE(p.err.empty()) << p.err;
  EXPECT_EQ(p.out, "ok\n") << p.err;
}
