#include "analysis/sweep_analysis.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>

#include "biped/version.hpp"
#include "config/error.hpp"
#include "config/run_config.hpp"
#include "store/metadata.hpp"

namespace biped::analysis {

namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class D>
void put(D&& d, const std::string& units, const std::string& description) {
  d.set_units(units);
  d.write_attr_string("description", description);
}

template <class F>
std::vector<double> per_line(const SweepAnalysis& a, F f) {
  std::vector<double> v;
  for (const auto& L : a.lines) v.push_back(f(L));
  return v;
}

template <class F>
std::vector<std::int64_t> per_line_int(const SweepAnalysis& a, F f) {
  std::vector<std::int64_t> v;
  for (const auto& L : a.lines) v.push_back(static_cast<std::int64_t>(f(L)));
  return v;
}

void write_group(store::File& f, const SweepAnalysis& a) {
  if (f.exists("analysis")) f.remove("analysis");
  store::Group g = f.create_group("analysis");
  g.write_attr_string("description",
                      "feasible region, optimal step length S* per push-off speed and the fit S* = a V + b "
                      "(Sect. 3.3.2, Figs. 15-18); written by biped analyze");
  g.write_attr_string("step_length_key", kStepLengthKey);
  g.write_attr_string("push_off_speed_key", kPushOffSpeedKey);
  g.write_attr_string("program_version", kVersion);
  g.write_attr_string("git_commit", kGitCommit);
  g.write_attr_string("created_utc", store::utc_now_iso8601());
  g.write_attr_int64("points_total", static_cast<std::int64_t>(a.points));
  g.write_attr_int64("walked", static_cast<std::int64_t>(a.walked));
  g.write_attr_int64("fell", static_cast<std::int64_t>(a.fell));
  g.write_attr_int64("failed", static_cast<std::int64_t>(a.failed));
  g.write_attr_int64("not_run", static_cast<std::int64_t>(a.not_run));
  g.write_attr_int64("flew", static_cast<std::int64_t>(a.flew));
  g.write_attr_double("max_flight", a.settings.max_flight_s);
  g.write_attr_string("replicate_key", a.settings.replicate_key);
  g.write_attr_int64("replicates", static_cast<std::int64_t>(a.settings.replicates));
  g.write_attr_double("min_walked_fraction", a.settings.min_walked_fraction);
  g.write_attr_int64("lines", static_cast<std::int64_t>(a.lines.size()));
  std::int64_t with = 0;
  for (const auto& L : a.lines) with += L.has_optimum;
  g.write_attr_int64("lines_with_optimum", with);
  g.write_attr_int64("fit_valid", a.fit.valid ? 1 : 0);
  g.write_attr_double("fit_a", a.fit.a);
  g.write_attr_double("fit_b", a.fit.b);
  g.write_attr_double("fit_r2", a.fit.r2);
  g.write_attr_int64("fit_points", static_cast<std::int64_t>(a.fit.n));
  g.write_attr_string("fit_note", a.fit.note);
  g.write_attr_double("paper_fit_a", kPaperFitA);
  g.write_attr_double("paper_fit_b", kPaperFitB);

  store::Group l = g.create_group("lines");
  l.write_attr_string("description", "one entry per push-off speed V_TO, increasing");
  put(l.write_vector("push_off_speed", per_line(a, [](const LineAnalysis& L) { return L.push_off_speed_m_per_s; })),
      "m/s", "V_TO of the line (grid value)");
  put(l.write_vector("points", per_line_int(a, [](const LineAnalysis& L) { return L.points; })), "1",
      "points on the line");
  put(l.write_vector("walked", per_line_int(a, [](const LineAnalysis& L) { return L.walked; })), "1",
      "points on the line that walked");
  put(l.write_vector("flew", per_line_int(a, [](const LineAnalysis& L) { return L.flew; })), "1",
      "walked points left out for a flight phase of max_flight or more (biped analyze --max-flight)");
  put(l.write_vector("feasible_min_step_length", per_line(a, [](const LineAnalysis& L) {
        return L.feasible_step_lengths_m.empty() ? kNaN : L.feasible_step_lengths_m.front();
      })),
      "m", "smallest step length that walked (Fig. 15)");
  put(l.write_vector("feasible_max_step_length", per_line(a, [](const LineAnalysis& L) {
        return L.feasible_step_lengths_m.empty() ? kNaN : L.feasible_step_lengths_m.back();
      })),
      "m", "largest step length that walked (Fig. 15)");
  put(l.write_vector("has_optimum", per_line_int(a, [](const LineAnalysis& L) { return L.has_optimum; })), "1",
      "1: an optimal step length was found (at least 2 walked points)");
  put(l.write_vector("optimal_step_length", per_line(a, [](const LineAnalysis& L) { return L.optimum.step_length_m; })),
      "m", "S*: the step length of least E_m (Fig. 16, 17)");
  put(l.write_vector("optimal_E_m", per_line(a, [](const LineAnalysis& L) { return L.optimum.E_m; })), "J/(kg m)",
      "E_m* = E_m at S* (Fig. 18)");
  put(l.write_vector("speed_at_optimum",
                     per_line(a, [](const LineAnalysis& L) { return L.optimum.mean_speed_m_per_s; })),
      "m/s", "mean walking speed V at S*, interpolated (Fig. 17's abscissa)");
  put(l.write_vector("grid_optimal_step_length",
                     per_line(a, [](const LineAnalysis& L) { return L.optimum.grid_step_length_m; })),
      "m", "step length of the grid point of least E_m");
  put(l.write_vector("refined", per_line_int(a, [](const LineAnalysis& L) { return L.optimum.refined; })), "1",
      "1: S* refined by the parabola through the minimum and its two neighbours");
  put(l.write_vector("at_edge", per_line_int(a, [](const LineAnalysis& L) { return L.optimum.at_edge; })), "1",
      "1: the minimum is at the first or last walked step length of the line");
  std::vector<std::string> notes;
  for (const auto& L : a.lines) notes.push_back(L.note);
  put(l.write_strings("note", notes), "1", "why there is no S*, or why it is not refined");
}

}  // namespace

std::vector<GridPoint> grid_points(const store::SweepFileContent& c, const AnalysisSettings& settings) {
  int s_axis = -1, v_axis = -1, r_axis = -1;
  const std::string& rkey = settings.replicate_key;
  for (std::size_t k = 0; k < c.axes.size(); ++k) {
    const auto& a = c.axes[k];
    if (a.key == kStepLengthKey) s_axis = static_cast<int>(k);
    else if (a.key == kPushOffSpeedKey) v_axis = static_cast<int>(k);
    else if (!rkey.empty() && a.key == rkey) r_axis = static_cast<int>(k);
    else if (a.size() > 1)
      throw AnalysisInputError(fmt::format("the grid varies {} ({} values): the analysis takes a grid over {} and {} "
                                           "only (other axes with one value{})",
                                           a.key, a.size(), kStepLengthKey, kPushOffSpeedKey,
                                           rkey.empty() ? "; --replicates KEY averages over one more" : ""));
  }
  if (!rkey.empty() && (rkey == kStepLengthKey || rkey == kPushOffSpeedKey))
    throw AnalysisInputError(fmt::format("--replicates {}: that is a grid axis of the analysis, not a replicate", rkey));
  if (!rkey.empty() && r_axis < 0)
    throw AnalysisInputError(fmt::format("--replicates {}: the grid has no such axis (its axes: {})", rkey, [&] {
      std::string k;
      for (const auto& a : c.axes) k += (k.empty() ? "" : ", ") + a.key;
      return k;
    }()));
  if (!(settings.min_walked_fraction > 0.0 && settings.min_walked_fraction <= 1.0))
    throw AnalysisInputError(fmt::format("--min-walked-fraction {}: expected a share in (0, 1]",
                                         settings.min_walked_fraction));
  if (s_axis < 0)
    throw AnalysisInputError(fmt::format("the grid has no axis {}: nothing to find an optimal step length over",
                                         kStepLengthKey));
  if (!c.axes[static_cast<std::size_t>(s_axis)].numeric || (v_axis >= 0 && !c.axes[static_cast<std::size_t>(v_axis)].numeric))
    throw AnalysisInputError("the step-length and push-off-speed axes must be numbers");
  std::vector<double> vto;
  if (v_axis >= 0) {
    vto = c.point_numbers(static_cast<std::size_t>(v_axis));
  } else {
    // one line: V_TO from the resolved config
    double v = kNaN;
    try {
      const config::RunConfig rc = config::load_run_config_text(c.config_yaml, "<config_yaml>");
      if (rc.gait.leg[0].push_off_speed_m_per_s) v = *rc.gait.leg[0].push_off_speed_m_per_s;
    } catch (const config::ConfigError& e) {
      throw AnalysisInputError(fmt::format("the file's config_yaml does not load: {}", e.what()));
    }
    if (!std::isfinite(v))
      throw AnalysisInputError(fmt::format("the grid has no axis {} and the config gives none", kPushOffSpeedKey));
    vto.assign(c.points.size(), v);
  }
  const std::vector<double> s = c.point_numbers(static_cast<std::size_t>(s_axis));
  std::vector<GridPoint> pts(c.points.size());
  for (std::size_t p = 0; p < c.points.size(); ++p) {
    GridPoint& g = pts[p];
    g.step_length_m = s[p];
    g.push_off_speed_m_per_s = vto[p];
    g.status = c.points[p].status;
    g.E_m = c.points[p].figure("E_m");
    g.mean_speed = c.points[p].figure("mean_speed");
    g.stride_frequency = c.points[p].figure("stride_frequency");
    g.longest_flight_s = c.points[p].figure("longest_flight");  // NaN in files written before it existed
    g.replicates_walked = g.status == store::PointStatus::kWalked;
  }
  if (r_axis < 0) return pts;
  // the cells: points with equal (S, V_TO), in the order of their first points
  std::vector<std::vector<std::size_t>> cells;
  std::map<std::pair<double, double>, std::size_t> cell_of;
  for (std::size_t p = 0; p < pts.size(); ++p) {
    const auto key = std::make_pair(pts[p].step_length_m, pts[p].push_off_speed_m_per_s);
    const auto [it, fresh] = cell_of.emplace(key, cells.size());
    if (fresh) cells.emplace_back();
    cells[it->second].push_back(p);
  }
  const std::size_t R = cells.empty() ? 0 : cells.front().size();
  std::vector<GridPoint> out;
  out.reserve(cells.size());
  for (const auto& cell : cells) {
    if (cell.size() != R)
      throw AnalysisInputError(fmt::format("--replicates {}: cell S {} m, V_TO {} m/s has {} replicates, others {}", rkey,
                                           pts[cell.front()].step_length_m, pts[cell.front()].push_off_speed_m_per_s,
                                           cell.size(), R));
    GridPoint g = pts[cell.front()];
    g.replicates = R;
    g.replicates_walked = 0;
    double e = 0.0, v = 0.0, f = 0.0, flight = kNaN;
    bool any_not_run = false, any_fell = false;
    for (const std::size_t p : cell) {
      const GridPoint& x = pts[p];
      any_not_run |= x.status == store::PointStatus::kNotRun;
      any_fell |= x.status == store::PointStatus::kFell;
      if (!feasible(x, settings)) continue;  // the flight rule per replicate
      ++g.replicates_walked;
      e += x.E_m;
      v += x.mean_speed;
      f += x.stride_frequency;
      if (std::isfinite(x.longest_flight_s)) flight = std::isfinite(flight) ? std::max(flight, x.longest_flight_s) : x.longest_flight_s;
    }
    const double n = static_cast<double>(g.replicates_walked);
    if (g.replicates_walked >= 1 && n >= settings.min_walked_fraction * static_cast<double>(R) - 1e-12) {
      g.status = store::PointStatus::kWalked;
      g.E_m = e / n;
      g.mean_speed = v / n;
      g.stride_frequency = f / n;
      g.longest_flight_s = flight;
    } else {
      g.status = any_not_run ? store::PointStatus::kNotRun
                             : any_fell ? store::PointStatus::kFell : store::PointStatus::kFailed;
      g.E_m = g.mean_speed = g.stride_frequency = g.longest_flight_s = kNaN;
    }
    out.push_back(g);
  }
  return out;
}

void write_analysis(const std::string& path, const SweepAnalysis& a) {
  const std::string tmp = path + ".analysis.tmp";
  std::error_code ec;
  fs::copy_file(path, tmp, fs::copy_options::overwrite_existing, ec);
  if (ec) throw store::StoreError(fmt::format("analysis: cannot copy '{}' to '{}': {}", path, tmp, ec.message()));
  try {
    store::File f(tmp, store::FileMode::kReadWrite);
    write_group(f, a);
    f.close();
    if (!store::fsync_path(tmp))
      throw store::StoreError(fmt::format("analysis: fsync of '{}' failed: {}", tmp, std::strerror(errno)));
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw store::StoreError(fmt::format("analysis: rename of '{}' to '{}' failed: {}", tmp, path, std::strerror(errno)));
    const fs::path dir = fs::path(path).parent_path();
    store::fsync_dir(dir.string());
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace biped::analysis
