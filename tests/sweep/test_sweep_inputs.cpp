// Sweep files that must be refused quickly, with their location (issue 9, "Hardening"): a base
// that is a directory or a FIFO (a FIFO used to block the loader), a sweep file that is a FIFO,
// a range whose step makes it huge (step 1e-12) and a product of axes above the cap (1e6
// points), each before anything is expanded or allocated; and the hash, now computed point by
// point, is still sweep_hash over the points' YAML.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "config/error.hpp"
#include "sweep/sweep_spec.hpp"
#include "../common/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using biped::config::ConfigError;

const std::string kBase = std::string(BIPED_SOURCE_DIR) + "/tests/data/sweep/base.yaml";

using biped::testing::TempDir;

// The ConfigError's text of loading `text` (as DIR/sweep.yaml), or "" when it loads.
std::string error_of(const std::string& text, const TempDir& d) {
  std::ofstream(d.file("sweep.yaml")) << text;
  try {
    biped::sweep::load_sweep_file(d.file("sweep.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(SweepInputs, ABaseThatIsNotARegularFileIsALocatedError) {
  TempDir d;
  const std::string fifo = d.file("base.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string m = error_of("grid:\n  gait.step_length: [0.7]\nbase: " + fifo + "\n", d);
  EXPECT_NE(m.find(d.file("sweep.yaml") + ":3:7: base: cannot read the base config '" + fifo +
                   "' (it is not a regular file (a FIFO))"),
            std::string::npos)
      << m;
  const std::string m2 = error_of("base: " + d.path.string() + "\ngrid:\n  gait.step_length: [0.7]\n", d);
  EXPECT_NE(m2.find(":1:7: base: cannot read the base config"), std::string::npos) << m2;
  EXPECT_NE(m2.find("(it is a directory)"), std::string::npos) << m2;
  EXPECT_NE(error_of("base: /dev/zero\ngrid:\n  gait.step_length: [0.7]\n", d).find("a character device"),
            std::string::npos);
}

TEST(SweepInputs, ASweepFileThatIsAFifoIsExitCode2) {
  TempDir d;
  const std::string fifo = d.file("sweep.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const std::string err = d.file("err.txt");
  const std::string cmd = "timeout 20 '" + std::string(BIPED_BINARY) + "' sweep '" + fifo + "' -o '" +
                          d.file("x.h5") + "' >/dev/null 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 2) << "(124: it waited for a writer)";
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_NE(s.str().find(fifo + ": cannot read the sweep file (it is not a regular file (a FIFO))"), std::string::npos)
      << s.str();
}

TEST(SweepInputs, AHugeRangeIsRefusedBeforeItIsExpanded) {
  TempDir d;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string m =
      error_of("base: " + kBase + "\ngrid:\n  gait.step_length: {from: 0.50, to: 0.85, step: 1e-12}\n", d);
  EXPECT_NE(m.find(d.file("sweep.yaml") + ":3:21: grid.gait.step_length: (to − from)/step = 3.5e+11: more than "
                                          "1000000 values; expected a larger step"),
            std::string::npos)
      << m;
  // just above the cap: 1e6 + 1 values
  const std::string m2 =
      error_of("base: " + kBase + "\ngrid:\n  gait.step_length: {from: 0, to: 1, step: 0.000001}\n", d);
  EXPECT_NE(m2.find("more than 1000000 values"), std::string::npos) << m2;
  // a product of axes above the cap: each axis is small, the grid is not
  const std::string m3 = error_of("base: " + kBase +
                                      "\ngrid:\n  controller.min_normal_force: {from: 0, to: 9999, step: 1}\n"
                                      "  gait.step_length: {from: 0.50, to: 0.60, step: 0.001}\n",
                                  d);
  EXPECT_NE(m3.find(d.file("sweep.yaml") + ":3:3: grid: 1010000 points; expected at most 1000000"), std::string::npos)
      << m3;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

TEST(SweepInputs, TheHashComputedPointByPointIsSweepHash) {
  TempDir d;
  std::ofstream(d.file("s.yaml")) << "base: " << kBase << "\ngrid:\n  gait.step_length: [0.7, 0.75]\n"
                                  << "  gait.push_off_speed: [1.1, 1.25, 1.3]\n";
  const biped::sweep::SweepSpec s = biped::sweep::load_sweep_file(d.file("s.yaml"));
  std::vector<std::string> yamls;
  for (std::size_t p = 0; p < s.num_points(); ++p) yamls.push_back(s.point_config(p).resolved_yaml);
  EXPECT_EQ(s.hash, biped::sweep::sweep_hash(s, yamls));
  yamls.pop_back();
  EXPECT_NE(s.hash, biped::sweep::sweep_hash(s, yamls));
}

}  // namespace
