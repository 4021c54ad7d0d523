// The sweep analysis (analysis/optimal_step.hpp, analysis/sweep_analysis.hpp) on synthetic
// grids whose answer is known: E_m(S) = c(V)·(S − S0(V))² + E0(V) with S0 = 0.31 V + 0.33,
// so that the parabola refinement is exact, S* = S0, E_m* = E0 and the fit gives the paper's
// a = 0.31, b = 0.33 with r² = 1; lines with too few walked points, minima at the edge or
// next to a fall; the /analysis group written into a sweep file and read back; the command
// and the plotting script on such a file and on one where nothing walked.
#include <gtest/gtest.h>

#include <algorithm>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "analysis/optimal_step.hpp"
#include "analysis/sweep_analysis.hpp"
#include "store/hdf5.hpp"
#include "store/sweep_file.hpp"
#include "sweep/sweep_spec.hpp"
#include "../common/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using biped::analysis::GridPoint;
using biped::analysis::SweepAnalysis;
using biped::store::PointStatus;

// The line's mean walking speed at its optimum, its optimum and the curve's constants.
struct Truth {
  double vto, v, s0, c, e0;
};
Truth truth(double vto) {
  Truth t;
  t.vto = vto;
  t.v = 0.9 * vto + 0.1;      // the walking speed at S* (≠ V_TO, as in Fig. 17)
  t.s0 = 0.31 * t.v + 0.33;   // the paper's fit
  t.c = 20.0 + 5.0 * vto;
  t.e0 = 1.0 + vto;
  return t;
}

// The paper's grid, E_m a parabola in S per line, walking within ±halfwidth of S0.
std::vector<GridPoint> synthetic(double halfwidth = 0.1) {
  const auto vs = biped::sweep::expand_range("0.8", "1.5", "0.1", "", "v");
  const auto ss = biped::sweep::expand_range("0.50", "0.85", "0.01", "", "s");
  std::vector<GridPoint> pts;
  for (double vto : vs) {
    const Truth t = truth(vto);
    for (double s : ss) {
      GridPoint p;
      p.step_length_m = s;
      p.push_off_speed_m_per_s = vto;
      const bool walks = std::fabs(s - t.s0) <= halfwidth;
      p.status = walks ? PointStatus::kWalked : PointStatus::kFell;
      if (walks) {
        p.E_m = t.c * (s - t.s0) * (s - t.s0) + t.e0;
        p.mean_speed = t.v + 0.2 * (s - t.s0);
        p.stride_frequency = p.mean_speed / (2 * s);
      }
      pts.push_back(p);
    }
  }
  return pts;
}

TEST(AnalysisParabola, VertexOfThreePoints) {
  auto f = [](double x) { return 3.0 * (x - 0.613) * (x - 0.613) + 1.7; };
  double xv = 0, yv = 0;
  ASSERT_TRUE(biped::analysis::parabola_vertex(0.6, f(0.6), 0.61, f(0.61), 0.63, f(0.63), xv, yv));  // uneven spacing
  EXPECT_NEAR(xv, 0.613, 1e-12);
  EXPECT_NEAR(yv, 1.7, 1e-12);
  EXPECT_FALSE(biped::analysis::parabola_vertex(0, 0, 1, 1, 2, 2, xv, yv));    // collinear
  EXPECT_FALSE(biped::analysis::parabola_vertex(0, 0, 1, 1, 2, 0, xv, yv));    // a maximum
}

TEST(AnalysisFit, LeastSquaresLine) {
  const std::vector<double> x = {0.8, 1.0, 1.2, 1.4};
  std::vector<double> y;
  for (double v : x) y.push_back(0.31 * v + 0.33);
  const auto f = biped::analysis::fit_line(x, y);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.a, 0.31, 1e-12);
  EXPECT_NEAR(f.b, 0.33, 1e-12);
  EXPECT_NEAR(f.r2, 1.0, 1e-12);
  // scatter: r² below 1, the least-squares line of (0,0), (1,1), (2,1): a = 0.5, b = 1/6
  const auto g = biped::analysis::fit_line({0, 1, 2}, {0, 1, 1});
  EXPECT_NEAR(g.a, 0.5, 1e-12);
  EXPECT_NEAR(g.b, 1.0 / 6.0, 1e-12);
  EXPECT_NEAR(g.r2, 0.75, 1e-12);
  EXPECT_FALSE(biped::analysis::fit_line({1.0}, {0.6}).valid);
  EXPECT_FALSE(biped::analysis::fit_line({1.0, 1.0}, {0.6, 0.7}).valid);
}

TEST(AnalysisSynthetic, RecoversTheOptimaAndThePapersFit) {
  const SweepAnalysis a = biped::analysis::analyze(synthetic());
  EXPECT_EQ(a.points, 288u);
  ASSERT_EQ(a.lines.size(), 8u);
  for (const auto& L : a.lines) {
    const Truth t = truth(L.push_off_speed_m_per_s);
    SCOPED_TRACE(L.push_off_speed_m_per_s);
    EXPECT_EQ(L.points, 36u);
    ASSERT_TRUE(L.has_optimum) << L.note;
    EXPECT_TRUE(L.optimum.refined) << L.note;
    EXPECT_FALSE(L.optimum.at_edge);
    // exact for a parabola, up to rounding of E_m (values ~1, differences ~1e-3)
    EXPECT_NEAR(L.optimum.step_length_m, t.s0, 1e-9);
    EXPECT_NEAR(L.optimum.E_m, t.e0, 1e-9);
    EXPECT_NEAR(L.optimum.mean_speed_m_per_s, t.v, 1e-9);
    EXPECT_LE(std::fabs(L.optimum.grid_step_length_m - t.s0), 0.005 + 1e-12);
    // the feasible region: the walked S, increasing
    ASSERT_FALSE(L.feasible_step_lengths_m.empty());
    EXPECT_GE(L.feasible_step_lengths_m.front(), t.s0 - 0.1 - 1e-12);
    EXPECT_LE(L.feasible_step_lengths_m.back(), t.s0 + 0.1 + 1e-12);
    EXPECT_EQ(L.feasible_step_lengths_m.size(), L.walked);
    EXPECT_EQ(L.E_m.size(), L.walked);
  }
  ASSERT_TRUE(a.fit.valid);
  EXPECT_EQ(a.fit.n, 8u);
  EXPECT_NEAR(a.fit.a, 0.31, 1e-8);
  EXPECT_NEAR(a.fit.b, 0.33, 1e-8);
  EXPECT_NEAR(a.fit.r2, 1.0, 1e-9);
}

TEST(AnalysisSynthetic, ALineWithOneWalkedPointHasNoOptimum) {
  auto pts = synthetic();
  // V_TO 1.0: only one point walks
  bool kept = false;
  for (auto& p : pts)
    if (p.push_off_speed_m_per_s == 1.0 && p.status == PointStatus::kWalked) {
      if (kept) p.status = PointStatus::kFailed, p.E_m = NAN;
      kept = true;
    }
  const SweepAnalysis a = biped::analysis::analyze(pts);
  const auto& L = a.lines[2];
  ASSERT_EQ(L.push_off_speed_m_per_s, 1.0);
  EXPECT_EQ(L.walked, 1u);
  EXPECT_FALSE(L.has_optimum);
  EXPECT_NE(L.note.find("1 walked point"), std::string::npos) << L.note;
  EXPECT_TRUE(std::isnan(L.optimum.step_length_m));
  // the fit goes on over the other 7 lines
  ASSERT_TRUE(a.fit.valid);
  EXPECT_EQ(a.fit.n, 7u);
  EXPECT_NEAR(a.fit.a, 0.31, 1e-8);
}

TEST(AnalysisSynthetic, MinimaAtTheEdgeOrNextToAFallAreNotRefined) {
  auto pts = synthetic();
  const Truth t08 = truth(0.8), t09 = truth(0.9);
  for (auto& p : pts) {
    // V_TO 0.8: nothing below S0 + 0.02 walks, so the minimum is the first walked point
    if (p.push_off_speed_m_per_s == 0.8 && p.step_length_m < t08.s0 + 0.02) p.status = PointStatus::kFell;
    // V_TO 0.9: the grid point just above the minimum fell
    if (p.push_off_speed_m_per_s == 0.9 && p.step_length_m > t09.s0 && p.step_length_m < t09.s0 + 0.01)
      p.status = PointStatus::kFell;
  }
  const SweepAnalysis a = biped::analysis::analyze(pts);
  const auto& L0 = a.lines[0];
  ASSERT_TRUE(L0.has_optimum);
  EXPECT_TRUE(L0.optimum.at_edge);
  EXPECT_FALSE(L0.optimum.refined);
  EXPECT_NE(L0.note.find("did not walk"), std::string::npos) << L0.note;
  EXPECT_EQ(L0.optimum.step_length_m, L0.feasible_step_lengths_m.front());
  const auto& L1 = a.lines[1];
  ASSERT_TRUE(L1.has_optimum);
  EXPECT_FALSE(L1.optimum.refined);
  EXPECT_NE(L1.note.find("did not walk"), std::string::npos) << L1.note;
}

// --max-flight: a walked point whose longest flight phase reaches the limit counts as flown,
// not walked; a point without a recorded flight (NaN) is never left out.
TEST(AnalysisSynthetic, MaxFlightLeavesOutTheWalksThatFlew) {
  auto pts = synthetic();
  const Truth t = truth(1.0);
  double s_min = 0.0;
  for (auto& p : pts) {
    if (p.status != PointStatus::kWalked) continue;
    p.longest_flight_s = 0.03;  // hops
    if (p.push_off_speed_m_per_s == 1.0 && std::fabs(p.step_length_m - t.s0) < 0.005) {
      p.longest_flight_s = 0.2;  // the line's grid minimum launched the body
      s_min = p.step_length_m;
    }
    if (p.push_off_speed_m_per_s == 1.2) p.longest_flight_s = NAN;  // not recorded
  }
  ASSERT_GT(s_min, 0.0);
  const SweepAnalysis all = biped::analysis::analyze(pts);
  biped::analysis::AnalysisSettings strict;
  strict.max_flight_s = 0.05;
  const SweepAnalysis a = biped::analysis::analyze(pts, strict);
  EXPECT_EQ(all.flew, 0u);
  EXPECT_EQ(a.flew, 1u);
  EXPECT_EQ(a.walked, all.walked);  // the status is unchanged; the point is left out
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    const auto& L = a.lines[i];
    const auto& A = all.lines[i];
    if (L.push_off_speed_m_per_s != 1.0) {
      EXPECT_EQ(L.flew, 0u);
      EXPECT_EQ(L.feasible_step_lengths_m, A.feasible_step_lengths_m);
      EXPECT_EQ(L.optimum.step_length_m, A.optimum.step_length_m);
      continue;
    }
    EXPECT_EQ(L.flew, 1u);
    EXPECT_EQ(L.feasible_step_lengths_m.size() + 1, A.feasible_step_lengths_m.size());
    EXPECT_EQ(std::count(L.feasible_step_lengths_m.begin(), L.feasible_step_lengths_m.end(), s_min), 0);
    ASSERT_TRUE(L.has_optimum);
    EXPECT_EQ(A.optimum.grid_step_length_m, s_min);
    EXPECT_NE(L.optimum.grid_step_length_m, s_min);
    EXPECT_FALSE(L.optimum.refined);  // its neighbour (the flown minimum) does not count as walked
    EXPECT_NE(L.note.find("did not walk"), std::string::npos) << L.note;
  }
}

TEST(AnalysisSynthetic, NothingWalked) {
  auto pts = synthetic();
  for (auto& p : pts) p.status = PointStatus::kFell, p.E_m = NAN;
  const SweepAnalysis a = biped::analysis::analyze(pts);
  EXPECT_EQ(a.walked, 0u);
  for (const auto& L : a.lines) {
    EXPECT_FALSE(L.has_optimum);
    EXPECT_FALSE(L.note.empty());
  }
  EXPECT_FALSE(a.fit.valid);
  EXPECT_FALSE(a.fit.note.empty());
}

// ---- files, the command and the figures ----

using biped::testing::TempDir;

// A sweep file holding the synthetic grid (as `biped sweep` would write it).
// with_flights: every walked point records a 10 ms hop as its longest flight, except those at
// V_TO 1.0 longer than that line's S0 + 0.05, which record a 0.2 s flight.
void write_synthetic_file(const std::string& path, bool nothing_walked, bool with_flights = false) {
  biped::store::SweepFileContent c;
  c.status = "complete";
  c.sweep_yaml = "synthetic";
  biped::store::SweepAxisData v, s;
  v.key = "gait.push_off_speed";
  v.units = "m/s";
  v.numbers = biped::sweep::expand_range("0.8", "1.5", "0.1", "", "v");
  s.key = "gait.step_length";
  s.units = "m";
  s.numbers = biped::sweep::expand_range("0.50", "0.85", "0.01", "", "s");
  c.axes = {v, s};
  for (const auto& g : synthetic()) {
    biped::store::PointResult r;
    r.status = nothing_walked ? PointStatus::kFell : g.status;
    if (!nothing_walked && g.status == PointStatus::kWalked) {
      r.figures[static_cast<std::size_t>(biped::store::point_figure_index("E_m"))] = g.E_m;
      r.figures[static_cast<std::size_t>(biped::store::point_figure_index("mean_speed"))] = g.mean_speed;
      r.figures[static_cast<std::size_t>(biped::store::point_figure_index("stride_frequency"))] = g.stride_frequency;
      if (with_flights)
        r.figures[static_cast<std::size_t>(biped::store::point_figure_index("longest_flight"))] =
            (g.push_off_speed_m_per_s == 1.0 && g.step_length_m > truth(1.0).s0 + 0.05) ? 0.2 : 0.01;
    } else {
      r.message = "fell";
    }
    c.points.push_back(r);
    c.config_overrides.emplace_back("");
  }
  biped::store::write_sweep_file(path, c);
}

struct Cmd {
  int rc;
  std::string out, err;
};
Cmd run(const std::string& cmd, const TempDir& d) {
  const std::string o = d.file("out.txt"), e = d.file("err.txt");
  const int st = std::system((cmd + " >'" + o + "' 2>'" + e + "'").c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  };
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(o), slurp(e)};
}

TEST(AnalysisFile, WritesTheAnalysisGroupAndReadsItBack) {
  TempDir d;
  const std::string path = d.file("synthetic.h5");
  write_synthetic_file(path, false);
  const auto content = biped::store::read_sweep_file(path);
  const SweepAnalysis a = biped::analysis::analyze(biped::analysis::grid_points(content));
  biped::analysis::write_analysis(path, a);
  biped::analysis::write_analysis(path, a);  // twice: /analysis is replaced
  biped::store::File f(path, biped::store::FileMode::kReadOnly);
  const auto g = f.open_group("analysis");
  EXPECT_NEAR(g.read_attr_double("fit_a"), 0.31, 1e-8);
  EXPECT_NEAR(g.read_attr_double("fit_b"), 0.33, 1e-8);
  EXPECT_NEAR(g.read_attr_double("fit_r2"), 1.0, 1e-9);
  EXPECT_EQ(g.read_attr_int64("lines"), 8);
  EXPECT_EQ(g.read_attr_double("paper_fit_a"), 0.31);
  const auto s = g.read_array<double>("lines/optimal_step_length").data;
  ASSERT_EQ(s.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(s[i], truth(content.axes[0].numbers[i]).s0, 1e-9);
  EXPECT_EQ(g.open_dataset("lines/optimal_step_length").units(), "m");
  EXPECT_EQ(g.open_dataset("lines/optimal_E_m").units(), "J/(kg m)");
  EXPECT_EQ(g.read_array<std::int64_t>("lines/refined").data, std::vector<std::int64_t>(8, 1));
  // the sweep's own data are untouched
  EXPECT_EQ(biped::store::read_sweep_file(path).points.size(), 288u);
}

TEST(AnalysisFile, AGridWithoutStepLengthIsRefused) {
  biped::store::SweepFileContent c;
  biped::store::SweepAxisData v;
  v.key = "gait.push_off_speed";
  v.numbers = {1.0, 1.2};
  c.axes = {v};
  c.points.resize(2);
  EXPECT_THROW(biped::analysis::grid_points(c), biped::analysis::AnalysisInputError);
  biped::store::SweepAxisData s, m;
  s.key = "gait.step_length";
  s.numbers = {0.6, 0.7};
  m.key = "body.mass";
  m.numbers = {70, 80};
  c.axes = {v, s, m};
  c.points.resize(8);
  EXPECT_THROW(biped::analysis::grid_points(c), biped::analysis::AnalysisInputError);
}

// A grid with a replicate axis: V_TO {1.0, 1.2} x S {0.6, 0.7} x three starts (last fastest).
// Per cell (S, V_TO): the replicates' statuses, E_m and longest flights.
biped::store::SweepFileContent replicate_content() {
  biped::store::SweepFileContent c;
  c.status = "complete";
  c.sweep_yaml = "synthetic replicates";
  biped::store::SweepAxisData v, s, r;
  v.key = "gait.push_off_speed";
  v.numbers = {1.0, 1.2};
  s.key = "gait.step_length";
  s.numbers = {0.6, 0.7};
  r.key = "initial_state.walking.speed";
  r.numbers = {1.1, 1.2, 1.3};
  c.axes = {v, s, r};
  const double nan = std::nan("");
  struct Rep { PointStatus st; double E, flight; };
  const std::vector<Rep> reps = {
      {PointStatus::kWalked, 2.0, 0.01}, {PointStatus::kWalked, 4.0, 0.01}, {PointStatus::kFell, nan, nan},    // V 1.0, S 0.6
      {PointStatus::kWalked, 5.0, 0.01}, {PointStatus::kFell, nan, nan}, {PointStatus::kFell, nan, nan},       // V 1.0, S 0.7
      {PointStatus::kWalked, 1.0, 0.2}, {PointStatus::kWalked, 3.0, 0.01}, {PointStatus::kWalked, 5.0, nan},   // V 1.2, S 0.6
      {PointStatus::kNotRun, nan, nan}, {PointStatus::kWalked, 6.0, 0.02}, {PointStatus::kWalked, 8.0, 0.03}}; // V 1.2, S 0.7
  for (const Rep& x : reps) {
    biped::store::PointResult p;
    p.status = x.st;
    p.figures[static_cast<std::size_t>(biped::store::point_figure_index("E_m"))] = x.E;
    p.figures[static_cast<std::size_t>(biped::store::point_figure_index("mean_speed"))] = x.E / 2;
    p.figures[static_cast<std::size_t>(biped::store::point_figure_index("stride_frequency"))] = 1.0;
    p.figures[static_cast<std::size_t>(biped::store::point_figure_index("longest_flight"))] = x.flight;
    c.points.push_back(p);
    c.config_overrides.emplace_back("");
  }
  return c;
}

TEST(AnalysisReplicates, EachPointIsTheMeanOfItsWalkingReplicates) {
  const auto c = replicate_content();
  EXPECT_THROW(biped::analysis::grid_points(c), biped::analysis::AnalysisInputError);  // a third axis varies
  biped::analysis::AnalysisSettings st;
  st.replicate_key = "initial_state.walking.speed";
  auto cells = biped::analysis::grid_points(c, st);
  ASSERT_EQ(cells.size(), 4u);
  const std::size_t R = cells.front().replicates;
  EXPECT_EQ(R, 3u);
  // (V 1.0, S 0.6): 2 of 3 walk, E_m 3; (1.0, 0.7): 1 of 3, fell; (1.2, 0.6): 3 of 3, E_m 3,
  // longest flight 0.2; (1.2, 0.7): 2 of 3 (one not run), E_m 7
  EXPECT_EQ(cells[0].status, PointStatus::kWalked);
  EXPECT_DOUBLE_EQ(cells[0].E_m, 3.0);
  EXPECT_DOUBLE_EQ(cells[0].mean_speed, 1.5);
  EXPECT_EQ(cells[0].replicates_walked, 2u);
  EXPECT_EQ(cells[1].status, PointStatus::kFell);
  EXPECT_TRUE(std::isnan(cells[1].E_m));
  EXPECT_EQ(cells[2].status, PointStatus::kWalked);
  EXPECT_DOUBLE_EQ(cells[2].E_m, 3.0);
  EXPECT_DOUBLE_EQ(cells[2].longest_flight_s, 0.2);
  EXPECT_EQ(cells[3].status, PointStatus::kWalked);
  EXPECT_DOUBLE_EQ(cells[3].E_m, 7.0);
  EXPECT_DOUBLE_EQ(cells[0].step_length_m, 0.6);
  EXPECT_DOUBLE_EQ(cells[3].push_off_speed_m_per_s, 1.2);
  // the flight rule per replicate: (1.2, 0.6) loses its flown replicate (E_m 4, 2 of 3)
  st.max_flight_s = 0.1;
  cells = biped::analysis::grid_points(c, st);
  EXPECT_DOUBLE_EQ(cells[2].E_m, 4.0);
  EXPECT_EQ(cells[2].replicates_walked, 2u);
  EXPECT_DOUBLE_EQ(cells[2].longest_flight_s, 0.01);
  // all replicates must walk: (1.0, 0.6) fell, (1.2, 0.7) not run; a lower share: (1.0, 0.7) walks
  st.max_flight_s = std::numeric_limits<double>::infinity();
  st.min_walked_fraction = 1.0;
  cells = biped::analysis::grid_points(c, st);
  EXPECT_EQ(cells[0].status, PointStatus::kFell);
  EXPECT_EQ(cells[2].status, PointStatus::kWalked);
  EXPECT_EQ(cells[3].status, PointStatus::kNotRun);
  st.min_walked_fraction = 0.3;
  cells = biped::analysis::grid_points(c, st);
  EXPECT_EQ(cells[1].status, PointStatus::kWalked);
  EXPECT_DOUBLE_EQ(cells[1].E_m, 5.0);
  // the key must be a varying axis other than S and V_TO
  for (const char* bad : {"body.mass", "gait.step_length"}) {
    st.replicate_key = bad;
    EXPECT_THROW(biped::analysis::grid_points(c, st), biped::analysis::AnalysisInputError) << bad;
  }
  st.replicate_key = "initial_state.walking.speed";
  st.min_walked_fraction = 0.0;
  EXPECT_THROW(biped::analysis::grid_points(c, st), biped::analysis::AnalysisInputError);
}

// The command with --replicates, /analysis's record of it, and plot_sweep.py's cells (the
// same rule in Python) against the C++ ones.
TEST(AnalysisReplicates, CommandAndFigures) {
  TempDir d;
  const std::string path = d.file("replicates.h5");
  biped::store::write_sweep_file(path, replicate_content());
  const Cmd no = run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "'", d);
  EXPECT_EQ(no.rc, 2);
  EXPECT_NE(no.err.find("--replicates KEY averages over one more"), std::string::npos) << no.err;
  const Cmd r = run(std::string("'") + BIPED_BINARY + "' analyze '" + path +
                        "' --replicates initial_state.walking.speed --json", d);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("\"replicate_key\": \"initial_state.walking.speed\", \"replicates\": 3, "
                       "\"min_walked_fraction\": 0.5"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"points\": 4, \"walked\": 3, \"fell\": 1"), std::string::npos) << r.out;
  {
    biped::store::File f(path, biped::store::FileMode::kReadOnly);
    const auto g = f.open_group("analysis");
    EXPECT_EQ(g.read_attr_string("replicate_key"), "initial_state.walking.speed");
    EXPECT_EQ(g.read_attr_int64("replicates"), 3);
    EXPECT_EQ(g.read_attr_double("min_walked_fraction"), 0.5);
  }
  const Cmd t = run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "' --replicates initial_state.walking.speed", d);
  EXPECT_NE(t.out.find("each point is the mean of those of its 3 replicates that walk, when their share is at least 0.5"),
            std::string::npos) << t.out;
  EXPECT_EQ(run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "' --replicates body.mass", d).rc, 2);
  if (run("/usr/bin/python3 -c 'import h5py, matplotlib, numpy'", d).rc != 0) GTEST_SKIP() << "no h5py/matplotlib";
  const std::string scripts = std::string(BIPED_SOURCE_DIR) + "/scripts";
  const Cmd p = run("/usr/bin/python3 -c \"import sys; sys.path.insert(0, '" + scripts +
                        "'); import plot_sweep; d = plot_sweep.read('" + path +
                        "'); print(list(d['status']), [round(float(x), 6) for x in d['E_m']])\"", d);
  EXPECT_EQ(p.rc, 0) << p.err;
  EXPECT_NE(p.out.find("[0, 1, 0, 0] [3.0, nan, 3.0, 7.0]"), std::string::npos) << p.out;
  const Cmd fig = run("/usr/bin/python3 '" + scripts + "/plot_sweep.py' '" + path + "' -o '" + d.file("figs") + "'", d);
  EXPECT_EQ(fig.rc, 0) << fig.err;
  EXPECT_TRUE(fs::exists(d.file("figs") + "/replicates_fig16_energy.png")) << fig.err;
}

TEST(AnalysisCli, AnalyzeJsonAndTheFigures) {
  TempDir d;
  const std::string path = d.file("synthetic.h5");
  write_synthetic_file(path, false);
  const Cmd r = run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "' --json", d);
  EXPECT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(r.out.find('\n'), r.out.size() - 1) << "one JSON object, one line";
  EXPECT_NE(r.out.find("\"fit\": {\"valid\": true, \"a\": 0.31"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"written\": true"), std::string::npos) << r.out;
  const Cmd t = run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "'", d);
  EXPECT_EQ(t.rc, 0) << t.err;
  EXPECT_NE(t.out.find("fit S* = a V + b: a = 0.3100, b = 0.3300 m, r² = 1.0000 over 8 lines"), std::string::npos)
      << t.out;
  // --max-flight on a file without flight figures, or not positive: bad input
  const Cmd mf = run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "' --max-flight 0.05", d);
  EXPECT_EQ(mf.rc, 2) << mf.out;
  EXPECT_NE(mf.err.find("records no flight phases"), std::string::npos) << mf.err;
  EXPECT_EQ(run(std::string("'") + BIPED_BINARY + "' analyze '" + path + "' --max-flight 0", d).rc, 2);
  // ... and on one with them: the flown points are counted and left out
  const std::string flights = d.file("flights.h5");
  write_synthetic_file(flights, false, true);
  std::size_t expect_flew = 0;
  for (const auto& g : synthetic())
    expect_flew += g.status == PointStatus::kWalked && g.push_off_speed_m_per_s == 1.0 && g.step_length_m > truth(1.0).s0 + 0.05;
  ASSERT_GT(expect_flew, 0u);
  const Cmd fj = run(std::string("'") + BIPED_BINARY + "' analyze '" + flights + "' --max-flight 0.1 --json", d);
  EXPECT_EQ(fj.rc, 0) << fj.err;
  EXPECT_NE(fj.out.find("\"flew\": " + std::to_string(expect_flew) + ", \"max_flight\": 0.1"), std::string::npos) << fj.out;
  const Cmd fa = run(std::string("'") + BIPED_BINARY + "' analyze '" + flights + "' --json", d);
  EXPECT_NE(fa.out.find("\"flew\": 0, \"max_flight\": null"), std::string::npos) << fa.out;
  // not a sweep file, no file: bad input
  std::ofstream(d.file("junk.h5")) << "junk";
  EXPECT_EQ(run(std::string("'") + BIPED_BINARY + "' analyze '" + d.file("junk.h5") + "'", d).rc, 2);
  EXPECT_EQ(run(std::string("'") + BIPED_BINARY + "' analyze '" + d.file("none.h5") + "'", d).rc, 2);

  // the figures (Figs. 15-18), when Debian's python with h5py and matplotlib is there
  if (run("/usr/bin/python3 -c 'import h5py, matplotlib, numpy'", d).rc != 0) GTEST_SKIP() << "no h5py/matplotlib";
  const std::string script = std::string(BIPED_SOURCE_DIR) + "/scripts/plot_sweep.py";
  const Cmd p = run("/usr/bin/python3 '" + script + "' '" + path + "' -o '" + d.file("figs") + "'", d);
  EXPECT_EQ(p.rc, 0) << p.err;
  for (const char* name : {"fig15_feasible.png", "fig16_energy.png", "fig17_optimal_step.png", "fig18_optimal_energy.png"})
    EXPECT_TRUE(fs::exists(d.file("figs") + "/synthetic_" + name)) << name << "\n" << p.err;
  // nothing walked: the figures say so, exit 0
  const std::string none = d.file("none_walked.h5");
  write_synthetic_file(none, true);
  const Cmd q = run("/usr/bin/python3 '" + script + "' '" + none + "' -o '" + d.file("figs") + "'", d);
  EXPECT_EQ(q.rc, 0) << q.err;
  EXPECT_NE(q.err.find("nothing walked"), std::string::npos) << q.err;
  EXPECT_TRUE(fs::exists(d.file("figs") + "/none_walked_fig17_optimal_step.png"));
}

}  // namespace
