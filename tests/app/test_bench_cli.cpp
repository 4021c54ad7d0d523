// The `biped bench` command, run as a process: its JSON report (the documented keys, the
// stages adding up to the wall time, repeated walks bit-identical), its table, and bad input
// (exit 2). One gait cycle of the basic gait per walk keeps it to a few seconds.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int rc = -1;
  std::string out, err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Result run_bench(const std::string& args) {
  const std::string base =
      (fs::temp_directory_path() / ("biped_bench_cli_" + std::to_string(::getpid()))).string();
  const std::string cmd = "cd '" + std::string(BIPED_SOURCE_DIR) + "' && '" + std::string(BIPED_BINARY) + "' bench " +
                          args + " >'" + base + ".out' 2>'" + base + ".err'";
  const int status = std::system(cmd.c_str());
  Result r;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  fs::remove(base + ".out");
  fs::remove(base + ".err");
  return r;
}

// The number after "key": in a flat JSON text (first occurrence); NaN when absent or null.
double json_number(const std::string& j, const std::string& key) {
  const std::regex re("\"" + key + "\": (-?[0-9.eE+-]+)");
  std::smatch m;
  if (!std::regex_search(j, m, re)) return std::nan("");
  return std::stod(m[1]);
}

}  // namespace

TEST(BenchCli, JsonReportOfTwoWalks) {
  const Result r = run_bench("--set gait.cycles=1 --repeat 2 --json");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  for (const char* key : {"\"config\"", "\"repeat\"", "\"identical\"", "\"status\"", "\"t_end\"", "\"steps_landed\"",
                          "\"cycles\"", "\"cpu_seconds\"", "\"wall_seconds\"", "\"cpu_per_simulated_second\"",
                          "\"real_time_factor\"", "\"cpu_per_step\"", "\"cpu_per_cycle\"", "\"samples\"",
                          "\"cpu_per_sample_ms\"", "\"stages\"", "\"peak_rss_kib\"", "\"steps_detail\""})
    EXPECT_NE(r.out.find(key), std::string::npos) << key << " missing in " << r.out;
  EXPECT_NE(r.out.find("\"identical\": true"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"config\": \"configs/basic_gait.yaml\""), std::string::npos) << r.out;
  const double cpu = json_number(r.out, "cpu_seconds"), t_end = json_number(r.out, "t_end");
  const double wall = json_number(r.out, "wall_seconds");
  ASSERT_GT(cpu, 0.0);
  ASSERT_GT(t_end, 0.0);
  EXPECT_NEAR(json_number(r.out, "real_time_factor"), t_end / cpu, 1e-9 * t_end / cpu);
  EXPECT_GE(json_number(r.out, "steps_landed"), 1.0);
  EXPECT_GT(json_number(r.out, "samples"), 10.0);
  // the stages and "other" add up to the wall time
  double sum = 0;
  for (const char* s : {"linearize", "step_response", "matrices", "free_response", "qp", "plant", "bookkeeping", "other"})
    sum += json_number(r.out, s);
  EXPECT_NEAR(sum, wall, 1e-9);
  EXPECT_GT(json_number(r.out, "peak_rss_kib"), 0.0);
}

TEST(BenchCli, TableNamesTheStagesAndTheFirstSteps) {
  const Result r = run_bench("configs/basic_gait.yaml --set gait.cycles=1");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  for (const char* s : {"per simulated s", "real-time factor", "per step", "free_response", "qp", "peak memory",
                        "first steps", "V_TO"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing in " << r.out;
}

TEST(BenchCli, BadInputExitsTwo) {
  const Result k = run_bench("--set no.such_key=1");
  EXPECT_EQ(k.rc, 2) << k.err;
  EXPECT_NE(k.err.find("no"), std::string::npos) << k.err;
  const Result p = run_bench("configs/passive_drop.yaml");
  EXPECT_EQ(p.rc, 2) << p.err;
  EXPECT_NE(p.err.find("expected qdmc"), std::string::npos) << p.err;
  const Result n = run_bench("--repeat 0");
  EXPECT_EQ(n.rc, 2) << n.err;
  const Result m = run_bench("configs/does_not_exist.yaml");
  EXPECT_EQ(m.rc, 2) << m.err;
  EXPECT_NE(m.err.find("does_not_exist.yaml"), std::string::npos) << m.err;
}

// --against: a baseline's walks alternate with the main ones; the report adds its figures and
// the ratios. Against the default's own value the two are the same walk (the same mean step
// figures, bit for bit); against eigen_lu the ratio is the baseline's CPU over the main's.
TEST(BenchCli, AgainstABaseline) {
  const Result same = run_bench("--set gait.cycles=1 --against integrator.linear_solver=schur --json");
  ASSERT_EQ(same.rc, 0) << same.err << same.out;
  const std::size_t at = same.out.find("\"against\": {");
  ASSERT_NE(at, std::string::npos) << same.out;
  const std::regex pair("\"mean_step_length\": \\[([^,]+), ([^\\]]+)\\]");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(same.out, m, pair)) << same.out;
  EXPECT_EQ(m[1].str(), m[2].str());  // the same config: the same walk

  const Result r = run_bench("--set gait.cycles=1 --repeat 2 --against integrator.linear_solver=eigen_lu "
                             "--against controller.prediction.linear_solver=eigen_lu --json");
  ASSERT_EQ(r.rc, 0) << r.err << r.out;
  const std::size_t b = r.out.find("\"against\": {");
  ASSERT_NE(b, std::string::npos) << r.out;
  const std::string base = r.out.substr(b);
  EXPECT_NE(base.find("\"overrides\": [\"integrator.linear_solver=eigen_lu\", "
                      "\"controller.prediction.linear_solver=eigen_lu\"]"),
            std::string::npos)
      << base;
  EXPECT_TRUE(std::regex_search(base, std::regex("\"cpu_seconds_each\": \\[[0-9.e+-]+, [0-9.e+-]+\\]"))) << base;
  const double main_cycle = json_number(r.out, "cpu_per_cycle"), base_cycle = json_number(base, "cpu_per_cycle");
  ASSERT_GT(main_cycle, 0.0);
  ASSERT_GT(base_cycle, 0.0);
  EXPECT_NEAR(json_number(base, "ratio_cpu_per_cycle"), base_cycle / main_cycle, 1e-12 * base_cycle / main_cycle);

  const Result t = run_bench("--set gait.cycles=1 --against integrator.linear_solver=eigen_lu");
  ASSERT_EQ(t.rc, 0) << t.err;
  for (const char* s : {"against", "--set integrator.linear_solver=eigen_lu", "per cycle", "steps 3 on"})
    EXPECT_NE(t.out.find(s), std::string::npos) << s << " missing in " << t.out;
  const Result bad = run_bench("--set gait.cycles=1 --against integrator.nope=1");
  EXPECT_EQ(bad.rc, 2);
  EXPECT_NE(bad.err.find("integrator.nope"), std::string::npos) << bad.err;
}
