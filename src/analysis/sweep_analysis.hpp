#pragma once
// The analysis of a sweep file (store/sweep_file.hpp): its points read as the analysis's
// GridPoints (analysis/optimal_step.hpp), and the result written back under /analysis.
//
// The file's grid must have an axis gait.step_length (S); gait.push_off_speed (V_TO) is an
// axis or, when the grid does not vary it, the value in the file's resolved config. Any other
// axis must hold a single value (a line is one V_TO; more axes would mix lines), except the
// replicate axis (below).
//
// /analysis, L lines (one per V_TO, increasing); every dataset has units and description:
//   attributes  step_length_key, push_off_speed_key, program_version, git_commit, created_utc,
//               points_total, walked, fell, failed, not_run, lines, lines_with_optimum,
//               flew (walked points left out for a flight, AnalysisSettings), max_flight (s; inf: none),
//               replicate_key ("" none), replicates (per point), min_walked_fraction,
//               fit_valid (0/1), fit_a, fit_b (m per m/s, m), fit_r2, fit_points, fit_note,
//               paper_fit_a (0.31), paper_fit_b (0.33)
//   lines/push_off_speed            L  m/s      V_TO
//   lines/points, lines/walked      L  1        points on the line, walked ones
//   lines/flew                      L  1        walked ones left out for a flight of max_flight or more
//   lines/feasible_min_step_length  L  m        smallest S that walked (NaN: none)
//   lines/feasible_max_step_length  L  m        largest S that walked
//   lines/has_optimum               L  1        1: S* found (≥ 2 walked points)
//   lines/optimal_step_length       L  m        S* (NaN without)
//   lines/optimal_E_m               L  J/(kg m) E_m*
//   lines/speed_at_optimum          L  m/s      mean walking speed V at S* (interpolated)
//   lines/grid_optimal_step_length  L  m        S of the grid minimum
//   lines/refined, lines/at_edge    L  1        see analysis/optimal_step.hpp
//   lines/note                      L  string   why no S*, or why not refined
// The file is rewritten atomically (a copy with /analysis replaced, fsync, rename), so a kill
// during `biped analyze` leaves the sweep file as it was.
#include <string>
#include <vector>

#include "analysis/optimal_step.hpp"
#include "store/sweep_file.hpp"

namespace biped::analysis {

inline constexpr const char* kStepLengthKey = "gait.step_length";
inline constexpr const char* kPushOffSpeedKey = "gait.push_off_speed";

class AnalysisInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The points of a sweep file as GridPoints. Throws AnalysisInputError when the grid is not
// an S × V_TO grid (see above).
//
// With settings.replicate_key (biped analyze --replicates KEY) that axis may vary too: its
// values are repeats of each (S, V_TO) point — other starts of a chaotic walk (README
// "Walking": one walk is one sample) — and each returned point is the cell of its R
// replicates, in the order of the cells' first points:
//   a replicate walks    when it walked, and (with max_flight_s) had no flight phase of
//                        max_flight_s or more: the flight rule applies per replicate, so the
//                        cells' longest_flight is that of their walking replicates
//   status               walked when walking replicates / R ≥ min_walked_fraction (and ≥ 1);
//                        else not run if any replicate was not run; else fell if any fell;
//                        else failed
//   E_m, mean_speed, stride_frequency   the means over the walking replicates
//   replicates, replicates_walked       R and the walking ones (every cell must have the same R;
//                                       without a replicate axis R = 1)
std::vector<GridPoint> grid_points(const store::SweepFileContent& c, const AnalysisSettings& settings = {});

// Replaces /analysis in the sweep file at path (atomically). Throws StoreError.
void write_analysis(const std::string& path, const SweepAnalysis& a);

}  // namespace biped::analysis
