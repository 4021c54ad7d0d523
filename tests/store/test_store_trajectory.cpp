// The trajectory layout (store/trajectory.hpp) and the run metadata (store/metadata.hpp):
// a synthetic plant::Trajectory written and read back bit for bit, its units and columns,
// the root attributes, and the file read by h5py through scripts/read_run.py.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <regex>

#include "biped/version.hpp"
#include "model/types.hpp"
#include "store/metadata.hpp"
#include "store/trajectory.hpp"

namespace fs = std::filesystem;
using namespace biped;
using namespace biped::store;

namespace {

class StoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("biped_store_" + std::to_string(::getpid()) + "_" + info->test_suite_name() + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    EXPECT_EQ(open_id_count(), 0u) << "HDF5 ids left open";
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

using StoreTrajectory = StoreTest;
using StoreMetadata = StoreTest;
using StoreH5py = StoreTest;

// A trajectory of n samples with distinct values in every field, and two events.
plant::Trajectory synthetic(std::size_t n) {
  plant::Trajectory tr;
  for (std::size_t i = 0; i < n; ++i) {
    const double b = static_cast<double>(i);
    tr.time_s.push_back(1e-3 * b);
    std::array<double, model::kNq> q{}, qd{};
    for (int k = 0; k < model::kNq; ++k) {
      q[k] = b + 0.01 * k + 1.0 / 3.0;
      qd[k] = -b - 0.1 * k;
    }
    tr.q.push_back(q);
    tr.qd.push_back(qd);
    std::array<double, model::kNumJoints> u{}, p{}, net{}, th{};
    for (int j = 0; j < model::kNumJoints; ++j) {
      u[j] = 10.0 * b + j;
      p[j] = -0.5 * j + b / 7.0;
      net[j] = u[j] + p[j];
      th[j] = 0.001 * (b + j);
    }
    tr.u_Nm.push_back(u);
    tr.passive_moment_Nm.push_back(p);
    tr.joint_moment_Nm.push_back(net);
    tr.joint_angle_rad.push_back(th);
    std::array<double, 2 * model::kNumContacts> f{};
    for (int c = 0; c < 2 * model::kNumContacts; ++c) f[c] = 100.0 * c + b;
    tr.grf_N.push_back(f);
    std::array<std::uint8_t, model::kNumContacts> md{};
    for (int c = 0; c < model::kNumContacts; ++c) md[c] = static_cast<std::uint8_t>((i + c) % 4);
    tr.contact_mode.push_back(md);
    tr.com_m.push_back({0.1 * b, 1.0 - 0.01 * b});
    tr.com_vel_m_per_s.push_back({1.25, -0.0});
  }
  tr.events.push_back({0.0015, model::kHeelR, model::ContactMode::kAir, model::ContactMode::kSlideForward});
  tr.events.push_back({0.0031, model::kBallL, model::ContactMode::kStick, model::ContactMode::kAir});
  return tr;
}

template <typename T, std::size_t K>
bool same_bits(const std::vector<std::array<T, K>>& a, const std::vector<std::array<T, K>>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(a[0])) == 0);
}

void expect_identical(const plant::Trajectory& a, const plant::Trajectory& b) {
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.time_s.data(), b.time_s.data(), a.size() * sizeof(double)), 0);
  EXPECT_TRUE(same_bits(a.q, b.q));
  EXPECT_TRUE(same_bits(a.qd, b.qd));
  EXPECT_TRUE(same_bits(a.u_Nm, b.u_Nm));
  EXPECT_TRUE(same_bits(a.passive_moment_Nm, b.passive_moment_Nm));
  EXPECT_TRUE(same_bits(a.joint_moment_Nm, b.joint_moment_Nm));
  EXPECT_TRUE(same_bits(a.joint_angle_rad, b.joint_angle_rad));
  EXPECT_TRUE(same_bits(a.grf_N, b.grf_N));
  EXPECT_TRUE(same_bits(a.contact_mode, b.contact_mode));
  EXPECT_TRUE(same_bits(a.com_m, b.com_m));
  EXPECT_TRUE(same_bits(a.com_vel_m_per_s, b.com_vel_m_per_s));
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t_s, b.events[i].t_s);
    EXPECT_EQ(a.events[i].point, b.events[i].point);
    EXPECT_EQ(a.events[i].from, b.events[i].from);
    EXPECT_EQ(a.events[i].to, b.events[i].to);
  }
}

std::vector<std::string> names_of(const char* const* p, int n) { return std::vector<std::string>(p, p + n); }

TEST_F(StoreTrajectory, WrittenAndReadBackIdentically) {
  const plant::Trajectory tr = synthetic(5);
  {
    File f(path("t.h5"), FileMode::kCreateTruncate);
    Group g = f.create_group("runs/0");
    write_trajectory(g, tr);
  }
  File f(path("t.h5"), FileMode::kReadOnly);
  const Group g = f.open_group("runs/0");
  expect_identical(read_trajectory(g), tr);
  EXPECT_EQ(g.read_attr_int64("samples"), 5);
  EXPECT_EQ(g.read_attr_int64("format_version"), kTrajectoryFormatVersion);
}

TEST_F(StoreTrajectory, LayoutShapesUnitsColumns) {
  {
    File f(path("t.h5"), FileMode::kCreateTruncate);
    Group g = f.create_group("run");
    write_trajectory(g, synthetic(3));
  }
  File f(path("t.h5"), FileMode::kReadOnly);
  const Group g = f.open_group("run");
  const auto coords = names_of(model::kCoordNames.data(), model::kNq);
  const auto joints = names_of(model::kJointNames.data(), model::kNumJoints);
  const auto points = names_of(model::kContactNames.data(), model::kNumContacts);
  const std::vector<std::string> modes = {"air", "stick", "slide_forward", "slide_backward"};
  EXPECT_EQ(contact_mode_names(), modes);

  struct Expect {
    const char* name;
    std::vector<hsize_t> shape;
    std::string units;
    std::vector<std::string> columns;
  };
  const std::vector<Expect> expect = {
      {"time", {3}, "s", {}},
      {"q", {3, 9}, "m, m, rad, rad, rad, rad, rad, rad, rad", coords},
      {"qd", {3, 9}, "m/s, m/s, rad/s, rad/s, rad/s, rad/s, rad/s, rad/s, rad/s", coords},
      {"u", {3, 6}, "N m", joints},
      {"passive_moment", {3, 6}, "N m", joints},
      {"joint_moment", {3, 6}, "N m", joints},
      {"joint_angle", {3, 6}, "rad", joints},
      {"grf", {3, 4, 2}, "N", points},
      {"contact_mode", {3, 4}, "1", points},
      {"com", {3, 2}, "m", {"x", "y"}},
      {"com_velocity", {3, 2}, "m/s", {"x", "y"}},
      {"events/time", {2}, "s", {}},
      {"events/point", {2}, "1", {}},
      {"events/from", {2}, "1", {}},
      {"events/to", {2}, "1", {}},
  };
  for (const Expect& e : expect) {
    SCOPED_TRACE(e.name);
    const Dataset d = g.open_dataset(e.name);
    EXPECT_EQ(d.shape(), e.shape);
    EXPECT_EQ(d.units(), e.units);
    EXPECT_TRUE(d.has_attr("description"));
    if (e.shape.size() >= 2) {
      EXPECT_EQ(d.columns(), e.columns);
      EXPECT_EQ(d.read_attr_strings("dims").size(), e.shape.size());
    }
    if (e.units.find(',') != std::string::npos) EXPECT_EQ(split_list(e.units).size(), e.shape[1]);
  }
  EXPECT_EQ(g.open_dataset("grf").read_attr_strings("components"), (std::vector<std::string>{"fx", "fy"}));
  EXPECT_EQ(g.open_dataset("contact_mode").element_type(), ElementType::kUInt8);
  EXPECT_EQ(g.open_dataset("contact_mode").read_attr_strings("value_names"), modes);
  EXPECT_EQ(g.open_dataset("events/from").read_attr_strings("value_names"), modes);
  EXPECT_EQ(g.open_dataset("events/to").read_attr_strings("value_names"), modes);
  EXPECT_EQ(g.open_dataset("events/point").read_attr_strings("value_names"), points);
  EXPECT_EQ(g.open_dataset("events/point").element_type(), ElementType::kInt32);
  // grf is (sample, point, component): heel_r fy of sample 2 sits at [2][0][1]
  const Array<double> grf = g.read_array<double>("grf");
  EXPECT_EQ(grf.data[2 * 8 + 0 * 2 + 1], 100.0 * 1 + 2.0);
}

TEST_F(StoreTrajectory, EmptyTrajectoryRoundTrips) {
  {
    File f(path("e.h5"), FileMode::kCreateTruncate);
    Group g = f.create_group("r");
    write_trajectory(g, plant::Trajectory{});
  }
  File f(path("e.h5"), FileMode::kReadOnly);
  const plant::Trajectory back = read_trajectory(f.open_group("r"));
  EXPECT_EQ(back.size(), 0u);
  EXPECT_TRUE(back.events.empty());
}

TEST_F(StoreTrajectory, CompressedWriteReadsBackIdentically) {
  const plant::Trajectory tr = synthetic(50);
  {
    File f(path("z.h5"), FileMode::kCreateTruncate);
    Group g = f.create_group("r");
    write_trajectory(g, tr, ArrayOptions{4});
  }
  File f(path("z.h5"), FileMode::kReadOnly);
  expect_identical(read_trajectory(f.open_group("r")), tr);
}

TEST_F(StoreTrajectory, RaggedFieldsAndBadShapesAreErrors) {
  File f(path("b.h5"), FileMode::kCreateTruncate);
  plant::Trajectory tr = synthetic(4);
  tr.grf_N.pop_back();
  Group g = f.create_group("r");
  try {
    write_trajectory(g, tr);
    ADD_FAILURE() << "no error for a ragged trajectory";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("grf_N"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/r"), std::string::npos) << e.what();
  }
  // a group whose q has the wrong width
  Group bad = f.create_group("bad");
  write_trajectory(bad, synthetic(2));
  bad.remove("q");
  bad.write_array("q", std::vector<double>(16, 0.0), {2, 8});
  try {
    (void)read_trajectory(bad);
    ADD_FAILURE() << "no error for q of width 8";
  } catch (const StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("'q' has shape (2, 8), expected (2, 9)"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_trajectory(f.create_group("empty_group")), StoreError);
}

TEST_F(StoreMetadata, RootAttributesRoundTrip) {
  RunMetadata m;
  m.config_yaml = "body:\n  mass: 80\n  height: 1.9\n";
  m.config_path = "configs/basic.yaml";
  const char* argv[] = {"biped", "simulate", "configs/basic.yaml", "--set", "gait.step_length=0.75",
                        "-o", "my out.h5"};
  m.command = command_line(7, argv);
  m.status = "running";
  {
    File f(path("m.h5"), FileMode::kCreateTruncate);
    write_run_metadata(f, m);
    write_run_status(f, "walked", "4 cycles, no fall");
  }
  File f(path("m.h5"), FileMode::kReadOnly);
  const RunMetadata back = read_run_metadata(f);
  EXPECT_EQ(back.program_version, biped::kVersion);
  EXPECT_EQ(back.git_commit, biped::kGitCommit);
  EXPECT_EQ(back.format_version, kFileFormatVersion);
  EXPECT_EQ(back.config_yaml, m.config_yaml);
  EXPECT_EQ(back.config_path, m.config_path);
  EXPECT_EQ(back.command, "biped simulate configs/basic.yaml --set gait.step_length=0.75 -o 'my out.h5'");
  EXPECT_EQ(back.status, "walked");
  EXPECT_EQ(back.message, "4 cycles, no fall");
  EXPECT_TRUE(std::regex_match(back.created_utc, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
      << back.created_utc;
}

TEST_F(StoreMetadata, MissingAttributeIsAnError) {
  { File f(path("n.h5"), FileMode::kCreateTruncate); }
  File f(path("n.h5"), FileMode::kReadOnly);
  EXPECT_THROW(read_run_metadata(f), StoreError);
}

TEST(StoreCommandLine, QuotesWhatAShellWould) {
  const char* argv[] = {"biped", "it's", "", "a;b", "x=1,2"};
  EXPECT_EQ(command_line(5, argv), R"(biped 'it'\''s' '' 'a;b' x=1,2)");
}

// Runs a command, returns (exit code, stdout + stderr).
std::pair<int, std::string> run(const std::string& cmd) {
  std::string out;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, out};
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
  const int status = ::pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST_F(StoreH5py, ReadRunScriptReadsTheFileAsItIs) {
  const std::string python = "/usr/bin/python3";
  if (!fs::exists(python)) GTEST_SKIP() << python << " is missing";
  if (run(python + " -c 'import h5py, numpy'").first != 0) GTEST_SKIP() << "h5py is missing for " << python;
  const std::string file = path("run.h5");
  {
    File f(file, FileMode::kCreateTruncate);
    RunMetadata m;
    m.config_yaml = "gait:\n  step_length: 0.75\n";
    m.status = "walked";
    write_run_metadata(f, m);
    Group g = f.create_group("runs/0");
    write_trajectory(g, synthetic(5));
    Group pts = f.create_group("points");
    Dataset s = pts.create_extendable<double>("step_length");
    s.append(std::vector<double>{0.5, 0.55});
    s.set_units("m");
  }
  const std::string script = std::string(BIPED_SOURCE_DIR) + "/scripts/read_run.py";
  const auto [code, out] = run(python + " " + script + " '" + file + "' --strict");
  EXPECT_EQ(code, 0) << out;
  EXPECT_NE(out.find("program_version = " + std::string(biped::kVersion)), std::string::npos) << out;
  EXPECT_NE(out.find("/runs/0/q  shape (5, 9)  float64  units [m, m, rad"), std::string::npos) << out;
  EXPECT_NE(out.find("/runs/0/grf  shape (5, 4, 2)"), std::string::npos) << out;
  EXPECT_NE(out.find("/runs/0/contact_mode  shape (5, 4)  uint8"), std::string::npos) << out;
  EXPECT_NE(out.find("/points/step_length  shape (2,)  float64  units [m]"), std::string::npos) << out;
  // --strict fails on a dataset without units
  {
    File f(file, FileMode::kReadWrite);
    f.write_vector("no_units", std::vector<double>{1.0});
  }
  EXPECT_EQ(run(python + " " + script + " '" + file + "' --strict").first, 1);
}

}  // namespace
