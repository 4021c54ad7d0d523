// biped analyze OUT.h5 [--json] [--max-flight S] [--replicates KEY [--min-walked-fraction F]]: the analysis of an S × V_TO sweep (Sect. 3.3.2, Figs. 15–18).
//
// The steps:
//   1. read the sweep file (store/sweep_file.hpp) and its points as the analysis's GridPoints
//      (analysis/sweep_analysis.hpp: a grid over gait.step_length and gait.push_off_speed)
//   2. analyze (analysis/optimal_step.hpp): per V_TO the feasible S, the E_m(S) curve, S*
//      (refined by a parabola), E_m* and the walking speed at S*; the fit S* = a V + b
//   3. write /analysis into the file (atomically), unless the sweep is unfinished and its
//      journal is beside it (the sweep's next snapshot would replace the file): then the
//      analysis is printed only, and the output says so
//   4. print a table, or with --json one JSON object
//
// Exit codes: 0 analysed (also when nothing walked: lines without S* say why); 1 the file
// could not be written; 2 bad input (no such file, not a sweep file, not an S × V_TO grid).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "analysis/optimal_step.hpp"
#include "analysis/sweep_analysis.hpp"
#include "app/commands.hpp"
#include "app/json.hpp"
#include "store/sweep_file.hpp"
#include "sweep/runner.hpp"

namespace biped::app {

namespace {

namespace fs = std::filesystem;
using analysis::LineAnalysis;
using analysis::SweepAnalysis;

std::string number_list(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + json::number(v[i]);
  return s + "]";
}

std::string to_json(const std::string& file, const SweepAnalysis& a, bool written, const std::string& write_note) {
  std::string j = "{";
  j += fmt::format("\"file\": {}, ", json::string(file));
  j += fmt::format("\"points\": {}, \"walked\": {}, \"fell\": {}, \"failed\": {}, \"not_run\": {}, ", a.points, a.walked,
                   a.fell, a.failed, a.not_run);
  j += fmt::format("\"flew\": {}, \"max_flight\": {}, ", a.flew,
                   std::isfinite(a.settings.max_flight_s) ? json::number(a.settings.max_flight_s) : std::string("null"));
  j += fmt::format("\"replicate_key\": {}, \"replicates\": {}, \"min_walked_fraction\": {}, ",
                   a.settings.replicate_key.empty() ? std::string("null") : json::string(a.settings.replicate_key),
                   a.settings.replicates, json::number(a.settings.min_walked_fraction));
  j += "\"lines\": [";
  for (std::size_t i = 0; i < a.lines.size(); ++i) {
    const LineAnalysis& L = a.lines[i];
    j += i ? ", {" : "{";
    j += fmt::format("\"push_off_speed\": {}, ", json::number(L.push_off_speed_m_per_s));
    j += fmt::format("\"points\": {}, \"walked\": {}, \"flew\": {}, \"fell\": {}, \"failed\": {}, \"not_run\": {}, ",
                     L.points, L.walked, L.flew, L.fell, L.failed, L.not_run);
    j += fmt::format("\"feasible_step_lengths\": {}, ", number_list(L.feasible_step_lengths_m));
    j += fmt::format("\"E_m\": {}, ", number_list(L.E_m));
    j += fmt::format("\"mean_speed\": {}, ", number_list(L.mean_speed));
    j += fmt::format("\"stride_frequency\": {}, ", number_list(L.stride_frequency));
    if (L.has_optimum) {
      const auto& o = L.optimum;
      j += fmt::format(
          "\"optimum\": {{\"step_length\": {}, \"E_m\": {}, \"speed\": {}, \"grid_step_length\": {}, \"refined\": {}, "
          "\"at_edge\": {}}}, ",
          json::number(o.step_length_m), json::number(o.E_m), json::number(o.mean_speed_m_per_s),
          json::number(o.grid_step_length_m), json::boolean(o.refined), json::boolean(o.at_edge));
    } else {
      j += "\"optimum\": null, ";
    }
    j += fmt::format("\"note\": {}}}", json::string(L.note));
  }
  j += "], ";
  const auto& f = a.fit;
  j += fmt::format("\"fit\": {{\"valid\": {}, \"a\": {}, \"b\": {}, \"r2\": {}, \"n\": {}, \"note\": {}}}, ",
                   json::boolean(f.valid), json::number(f.a), json::number(f.b), json::number(f.r2), f.n,
                   json::string(f.note));
  j += fmt::format("\"paper_fit\": {{\"a\": {}, \"b\": {}}}, ", json::number(analysis::kPaperFitA),
                   json::number(analysis::kPaperFitB));
  j += fmt::format("\"written\": {}, \"write_note\": {}", json::boolean(written), json::string(write_note));
  return j + "}\n";
}

std::string fmt_or_dash(double x, const char* spec) {
  return std::isfinite(x) ? fmt::format(fmt::runtime(spec), x) : std::string("—");
}

std::string to_table(const std::string& file, const SweepAnalysis& a, bool written, const std::string& write_note) {
  std::string t = fmt::format("biped analyze: {} ({} points: {} walked, {} fell, {} failed{})\n", file, a.points,
                              a.walked, a.fell, a.failed, a.not_run ? fmt::format(", {} not run", a.not_run) : "");
  if (!a.settings.replicate_key.empty())
    t += fmt::format("  --replicates {}: each point is the mean of those of its {} replicates that walk, when their "
                     "share is at least {:g}{}\n",
                     a.settings.replicate_key, a.settings.replicates, a.settings.min_walked_fraction,
                     std::isfinite(a.settings.max_flight_s) ? " (a replicate with a flight of --max-flight or more does not)" : "");
  if (std::isfinite(a.settings.max_flight_s) && a.settings.replicate_key.empty())
    t += fmt::format("  --max-flight {:g} s: {} of the {} walked points left out for a flight phase that long or longer\n",
                     a.settings.max_flight_s, a.flew, a.walked);
  t += "  V_TO m/s  walked  feasible S (m)   S* (m)        E_m* J/(kg m)  V at S* m/s\n";
  std::string notes;
  for (const auto& L : a.lines) {
    const std::string feas = L.feasible_step_lengths_m.empty()
                                 ? "none"
                                 : fmt::format("{:.3f} – {:.3f}", L.feasible_step_lengths_m.front(),
                                               L.feasible_step_lengths_m.back());
    std::string s_star = "—", e_star = "—", v_star = "—";
    if (L.has_optimum) {
      s_star = fmt::format("{:.4f}{}{}", L.optimum.step_length_m, L.optimum.refined ? " p" : "",
                           L.optimum.at_edge ? " e" : "");
      e_star = fmt_or_dash(L.optimum.E_m, "{:.3f}");
      v_star = fmt_or_dash(L.optimum.mean_speed_m_per_s, "{:.3f}");
    }
    t += fmt::format("  {:<8.3f}  {:>3}/{:<3} {:<16} {:<13} {:<14} {}\n", L.push_off_speed_m_per_s, L.walked - L.flew,
                     L.points, feas, s_star, e_star, v_star);
    if (!L.note.empty()) notes += fmt::format("    V_TO {:.3f}: {}\n", L.push_off_speed_m_per_s, L.note);
  }
  t += "  (p: refined by a parabola through the minimum and its neighbours; e: minimum at the edge of the walked range)\n";
  if (!notes.empty()) t += "  notes:\n" + notes;
  if (a.fit.valid)
    t += fmt::format("  fit S* = a V + b: a = {:.4f}, b = {:.4f} m, r² = {} over {} lines (paper: a = {}, b = {})\n",
                     a.fit.a, a.fit.b, fmt_or_dash(a.fit.r2, "{:.4f}"), a.fit.n, analysis::kPaperFitA,
                     analysis::kPaperFitB);
  else
    t += fmt::format("  fit S* = a V + b: none ({}) (paper: a = {}, b = {})\n", a.fit.note, analysis::kPaperFitA,
                     analysis::kPaperFitB);
  t += written ? fmt::format("  written to {}:/analysis\n", file) : fmt::format("  not written: {}\n", write_note);
  return t;
}

}  // namespace

int run_analyze(const AnalyzeArgs& a) {
  // 1. the file
  std::error_code ec;
  if (!fs::exists(a.file, ec)) {
    std::fprintf(stderr, "biped analyze: '%s' does not exist\n", a.file.c_str());
    return kExitBadInput;
  }
  store::SweepFileContent c;
  std::vector<analysis::GridPoint> pts;  // the analysis's points (cells of replicates with --replicates)
  analysis::AnalysisSettings settings;
  settings.max_flight_s = a.max_flight_s;
  settings.replicate_key = a.replicates;
  settings.min_walked_fraction = a.min_walked_fraction;
  try {
    c = store::read_sweep_file(a.file);
    pts = analysis::grid_points(c, settings);
    if (!pts.empty()) settings.replicates = pts.front().replicates;
  } catch (const store::StoreError& e) {
    std::fprintf(stderr, "biped analyze: '%s' is not a readable sweep file: %s\n", a.file.c_str(), e.what());
    return kExitBadInput;
  } catch (const analysis::AnalysisInputError& e) {
    std::fprintf(stderr, "biped analyze: %s: %s\n", a.file.c_str(), e.what());
    return kExitBadInput;
  }

  // 2. the analysis
  if (std::isfinite(settings.max_flight_s) &&
      std::none_of(c.points.begin(), c.points.end(),
                   [](const store::PointResult& p) { return std::isfinite(p.figure("longest_flight")); })) {
    std::fprintf(stderr, "biped analyze: %s: --max-flight %g: the file records no flight phases (longest_flight; "
                 "sweeps before flights were recorded): run the sweep again\n", a.file.c_str(), settings.max_flight_s);
    return kExitBadInput;
  }
  const SweepAnalysis res = analysis::analyze(pts, settings);

  // 3. into the file
  bool written = false;
  std::string note;
  if (fs::exists(sweep::journal_path(a.file), ec)) {
    note = fmt::format("the sweep is unfinished ({} of {} points not run) and its journal '{}' is beside it; "
                       "finish it with biped sweep --resume, then analyze",
                       res.not_run, res.points, sweep::journal_path(a.file));
  } else {
    try {
      analysis::write_analysis(a.file, res);
      written = true;
    } catch (const store::StoreError& e) {
      note = e.what();
      std::fprintf(stderr, "biped analyze: cannot write /analysis into '%s': %s\n", a.file.c_str(), e.what());
    }
  }

  // 4. the report
  const std::string text = a.json ? to_json(a.file, res, written, note) : to_table(a.file, res, written, note);
  std::fputs(text.c_str(), stdout);
  if (res.walked == 0) std::fprintf(stderr, "biped analyze: no point walked: no feasible region, no S*\n");
  return (!written && note.rfind("the sweep is unfinished", 0) != 0) ? kExitRunFailed : kExitOk;
}

}  // namespace biped::app
