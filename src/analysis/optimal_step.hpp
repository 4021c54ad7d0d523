#pragma once
// The analysis of an S × V_TO sweep (Sect. 3.3.2, Figs. 15–18): pure functions of the
// points' outcomes, no files.
//
// A line is the set of points with one push-off speed V_TO. Per line:
//   feasible region (Fig. 15)   the step lengths S whose point walked
//   E_m(S) (Fig. 16)            the walked points' E_m, by increasing S
//   optimal step length S*      the walked point with the least E_m; refined by the parabola
//                               through it and its two grid neighbours on the line when both
//                               walked (vertex of E(S) = α S² + β S + γ through the three
//                               points; exact when E_m is a parabola), else the grid point
//                               itself. E_m* is the parabola's value at its vertex (refined)
//                               or the point's E_m. A line with fewer than 2 walked points
//                               (with finite E_m) has no S*.
//   walking speed at S*         the mean walking speed V interpolated linearly in S between
//                               the walked grid points that bracket S* (Fig. 17 plots S*
//                               against V, not against V_TO)
// Over the lines with an S*:
//   S* = a·V + b                least squares, with r² = 1 − SS_res/SS_tot (Fig. 17; the paper:
//                               a = 0.31, b = 0.33); needs 2 lines with distinct V
//   E_m* against V (Fig. 18)
// A minimum at the first or last walked S of a line is flagged at_edge: the curve may fall
// further outside the feasible region, and S* is then the constrained optimum.
// "Walked" is a point's status; AnalysisSettings::max_flight_s can narrow it to the walks
// without a long flight phase (the others count as `flew` and are treated as not walked).
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "store/sweep_file.hpp"

namespace biped::analysis {

inline constexpr double kPaperFitA = 0.31;  // Fig. 17: S* = 0.31 V + 0.33
inline constexpr double kPaperFitB = 0.33;

// One point as the analysis sees it.
struct GridPoint {
  double step_length_m = 0.0;           // S, the commanded value (grid axis)
  double push_off_speed_m_per_s = 0.0;  // V_TO, the commanded value (grid axis)
  store::PointStatus status = store::PointStatus::kNotRun;
  double E_m = std::numeric_limits<double>::quiet_NaN();               // J/(kg m)
  double mean_speed = std::numeric_limits<double>::quiet_NaN();        // m/s
  double stride_frequency = std::numeric_limits<double>::quiet_NaN();  // Hz
  double longest_flight_s = std::numeric_limits<double>::quiet_NaN();  // s (gait/flight.hpp; NaN: not recorded)
  std::size_t replicates = 1, replicates_walked = 0;  // a cell of replicates: how many, and how many walk
};

// Which walked points count as walking. By default every one; with max_flight_s finite, a
// walked point whose longest flight phase lasted max_flight_s or more is left out of the
// feasible region and the optimum (counted as `flew`): a push-off that launched the body is
// not the walking of Sect. 2.1, whose phases keep a foot on the ground.
struct AnalysisSettings {
  double max_flight_s = std::numeric_limits<double>::infinity();
  // Replicates (analysis/sweep_analysis.hpp, grid_points): a grid axis whose values are
  // repeats of each S × V_TO point (e.g. initial_state.walking.speed, another start); each
  // point of the analysis is then the cell of its replicates. "" for none.
  std::string replicate_key;
  std::size_t replicates = 1;        // per cell (for the record: the points' GridPoint::replicates)
  double min_walked_fraction = 0.5;  // a cell walks when at least this share of its replicates does
};

struct Optimum {
  double step_length_m = std::numeric_limits<double>::quiet_NaN();  // S*
  double E_m = std::numeric_limits<double>::quiet_NaN();            // E_m*
  double mean_speed_m_per_s = std::numeric_limits<double>::quiet_NaN();  // V at S*
  double grid_step_length_m = std::numeric_limits<double>::quiet_NaN();  // the grid minimum's S
  bool refined = false;  // by the parabola through the minimum and both neighbours
  bool at_edge = false;  // the minimum is the first or last walked S of the line
};

struct LineAnalysis {
  double push_off_speed_m_per_s = 0.0;  // V_TO
  std::size_t points = 0, walked = 0, fell = 0, failed = 0, not_run = 0;
  std::size_t flew = 0;  // walked, but left out for a flight of max_flight_s or more
  // the walked points (less those that flew), by increasing S (Fig. 15's feasible region, Fig. 16's curve)
  std::vector<double> feasible_step_lengths_m, E_m, mean_speed, stride_frequency;
  bool has_optimum = false;
  Optimum optimum;
  std::string note;  // why there is no S*, or why it is not refined ("" when refined)
};

struct LinearFit {
  bool valid = false;
  double a = std::numeric_limits<double>::quiet_NaN();
  double b = std::numeric_limits<double>::quiet_NaN();
  double r2 = std::numeric_limits<double>::quiet_NaN();
  std::size_t n = 0;
  std::string note;  // why there is no fit
};

struct SweepAnalysis {
  std::vector<LineAnalysis> lines;  // by increasing V_TO
  LinearFit fit;                    // S* = a V + b over the lines with an S*
  std::size_t points = 0, walked = 0, fell = 0, failed = 0, not_run = 0;
  std::size_t flew = 0;             // walked points left out (AnalysisSettings)
  AnalysisSettings settings;
};

// The rule above: a walked point with a flight phase of max_flight_s or more (never one with
// a NaN flight); feasible: walked and not flown.
bool flew(const GridPoint& p, const AnalysisSettings& settings);
bool feasible(const GridPoint& p, const AnalysisSettings& settings);

SweepAnalysis analyze(const std::vector<GridPoint>& points, const AnalysisSettings& settings = {});

// One line's analysis (the points may come in any order; all share one V_TO).
LineAnalysis analyze_line(double push_off_speed, std::vector<GridPoint> points, const AnalysisSettings& settings = {});

// Least-squares line y = a x + b.
LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y);

// The vertex of the parabola through (x0,y0), (x1,y1), (x2,y2) with x0 < x1 < x2. False if
// the three points are collinear or the parabola opens downward.
bool parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2, double& xv, double& yv);

}  // namespace biped::analysis
