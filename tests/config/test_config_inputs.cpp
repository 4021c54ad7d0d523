// Inputs that are not what a config expects (issue 9, "Hardening"): a config path that is a
// directory or a FIFO (a FIFO without a writer used to block `biped simulate` for ever), and a
// `--set` value yaml-cpp reads as nothing (a stray ','). Each is a clear error, exit code 2.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "config/error.hpp"
#include "config/run_config.hpp"
#include "config/yaml_reader.hpp"
#include "../common/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

using biped::testing::TempDir;

struct CliRun {
  int code = -1;
  std::string err;
};
// The command with a 20 s limit (timeout's exit code 124: it hung).
CliRun run(const std::string& args, const TempDir& d) {
  const std::string err = d.file("stderr.txt");
  const std::string cmd = "timeout 20 '" + std::string(BIPED_BINARY) + "' " + args + " >/dev/null 2>'" + err + "'";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

TEST(ConfigInputs, AConfigPathThatIsNotARegularFileIsExitCode2) {
  TempDir d;
  const std::string fifo = d.file("config.fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  const CliRun f = run("simulate '" + fifo + "' -o '" + d.file("x.h5") + "'", d);
  EXPECT_EQ(f.code, 2) << "(124: it waited for a writer) " << f.err;
  EXPECT_NE(f.err.find(fifo + ": cannot read the config file (it is not a regular file (a FIFO))"), std::string::npos)
      << f.err;
  const CliRun m = run("model '" + fifo + "'", d);
  EXPECT_EQ(m.code, 2) << m.err;
  const CliRun dir = run("simulate '" + d.path.string() + "' -o '" + d.file("x.h5") + "'", d);
  EXPECT_EQ(dir.code, 2) << dir.err;
  EXPECT_NE(dir.err.find("cannot read the config file (it is a directory)"), std::string::npos) << dir.err;
  const CliRun dev = run("model /dev/zero", d);
  EXPECT_EQ(dev.code, 2) << dev.err;
  EXPECT_NE(dev.err.find("it is not a regular file (a character device)"), std::string::npos) << dev.err;
  EXPECT_FALSE(fs::exists(d.file("x.h5")));
}

TEST(ConfigInputs, ReadTextFileSaysWhyAndFollowsLinks) {
  TempDir d;
  std::string text, why;
  std::ofstream(d.file("a.yaml")) << "body: {mass: 70}\n";
  fs::create_symlink(d.file("a.yaml"), d.file("link.yaml"));
  EXPECT_TRUE(biped::config::read_text_file(d.file("link.yaml"), text, why)) << why;
  EXPECT_EQ(text, "body: {mass: 70}\n");
  EXPECT_FALSE(biped::config::read_text_file(d.file("missing.yaml"), text, why));
  EXPECT_EQ(why, "No such file or directory");
  ASSERT_EQ(::mkfifo(d.file("p").c_str(), 0644), 0);
  EXPECT_FALSE(biped::config::read_text_file(d.file("p"), text, why));
  EXPECT_EQ(why, "it is not a regular file (a FIFO)");
}

TEST(ConfigInputs, ASetValueThatIsOnlyACommaIsAClearError) {
  for (const char* v : {",", ",,", " , "}) {
    try {
      biped::config::load_run_config_text("", "<test>", {std::string("gait.cycles=") + v});
      ADD_FAILURE() << "no ConfigError for '" << v << "'";
    } catch (const biped::config::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("which is not a YAML value; expected a value, e.g. --set gait.cycles=1"), std::string::npos)
          << m;
      EXPECT_EQ(m.find("null"), std::string::npos) << m;
    }
  }
  // what YAML spells as nothing stays nothing (step_time: ~ means "not given")
  EXPECT_NO_THROW(biped::config::load_run_config_text("", "<test>", {"gait.step_time=~"}));
  TempDir d;
  const CliRun r = run("model --set gait.cycles=,", d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("--set gait.cycles=,: gait.cycles: got \",\", which is not a YAML value"), std::string::npos)
      << r.err;
}

}  // namespace
