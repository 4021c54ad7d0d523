#include "analysis/optimal_step.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace biped::analysis {

namespace {

using store::PointStatus;

bool usable(const GridPoint& p, const AnalysisSettings& s) { return feasible(p, s) && std::isfinite(p.E_m); }

// Linear interpolation of y(x) at xq between (x0, y0) and (x1, y1).
double lerp(double x0, double y0, double x1, double y1, double xq) {
  if (x1 == x0) return y0;
  const double t = (xq - x0) / (x1 - x0);
  return y0 + t * (y1 - y0);
}

}  // namespace

bool flew(const GridPoint& p, const AnalysisSettings& s) {
  return p.status == PointStatus::kWalked && p.longest_flight_s >= s.max_flight_s;  // false for NaN
}

bool feasible(const GridPoint& p, const AnalysisSettings& s) { return p.status == PointStatus::kWalked && !flew(p, s); }

bool parabola_vertex(double x0, double y0, double x1, double y1, double x2, double y2, double& xv, double& yv) {
  // Newton form: y = y0 + d01 (x − x0) + c (x − x0)(x − x1), c the second divided difference
  const double d01 = (y1 - y0) / (x1 - x0);
  const double d12 = (y2 - y1) / (x2 - x1);
  const double c = (d12 - d01) / (x2 - x0);
  if (!(c > 0) || !std::isfinite(c)) return false;
  // y' = d01 + c (2x − x0 − x1) = 0
  xv = 0.5 * (x0 + x1) - d01 / (2.0 * c);
  yv = y0 + d01 * (xv - x0) + c * (xv - x0) * (xv - x1);
  return std::isfinite(xv) && std::isfinite(yv);
}

LinearFit fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  LinearFit f;
  f.n = std::min(x.size(), y.size());
  if (f.n < 2) {
    f.note = fmt::format("{} line{} with an optimal step length; a fit needs 2", f.n, f.n == 1 ? "" : "s");
    return f;
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < f.n; ++i) mx += x[i], my += y[i];
  mx /= static_cast<double>(f.n);
  my /= static_cast<double>(f.n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxy += (x[i] - mx) * (y[i] - my);
    syy += (y[i] - my) * (y[i] - my);
  }
  if (!(sxx > 0)) {
    f.note = "every optimum has the same walking speed: no line through them";
    return f;
  }
  f.valid = true;
  f.a = sxy / sxx;
  f.b = my - f.a * mx;
  double ss_res = 0;
  for (std::size_t i = 0; i < f.n; ++i) {
    const double r = y[i] - (f.a * x[i] + f.b);
    ss_res += r * r;
  }
  if (syy > 0) f.r2 = 1.0 - ss_res / syy;
  else f.note = "every optimal step length is the same: r² undefined";
  return f;
}

LineAnalysis analyze_line(double push_off_speed, std::vector<GridPoint> pts, const AnalysisSettings& settings) {
  LineAnalysis L;
  L.push_off_speed_m_per_s = push_off_speed;
  std::stable_sort(pts.begin(), pts.end(),
                   [](const GridPoint& a, const GridPoint& b) { return a.step_length_m < b.step_length_m; });
  L.points = pts.size();
  std::vector<std::size_t> usable_idx;  // indices into pts of walked points with a finite E_m
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const GridPoint& p = pts[i];
    L.walked += p.status == PointStatus::kWalked;
    L.fell += p.status == PointStatus::kFell;
    L.failed += p.status == PointStatus::kFailed;
    L.not_run += p.status == PointStatus::kNotRun;
    L.flew += flew(p, settings);
    if (feasible(p, settings)) {
      L.feasible_step_lengths_m.push_back(p.step_length_m);
      L.E_m.push_back(p.E_m);
      L.mean_speed.push_back(p.mean_speed);
      L.stride_frequency.push_back(p.stride_frequency);
    }
    if (usable(p, settings)) usable_idx.push_back(i);
  }
  if (usable_idx.size() < 2) {
    L.note = fmt::format("{} walked point{} with an E_m; an optimum needs 2", usable_idx.size(),
                         usable_idx.size() == 1 ? "" : "s");
    return L;
  }
  // the grid minimum (the first of equal minima)
  std::size_t m = usable_idx.front();
  for (std::size_t i : usable_idx)
    if (pts[i].E_m < pts[m].E_m) m = i;
  Optimum& o = L.optimum;
  L.has_optimum = true;
  o.grid_step_length_m = pts[m].step_length_m;
  o.step_length_m = pts[m].step_length_m;
  o.E_m = pts[m].E_m;
  o.mean_speed_m_per_s = pts[m].mean_speed;
  o.at_edge = (m == usable_idx.front() || m == usable_idx.back());

  // refinement: the parabola through the minimum and its two grid neighbours on the line
  if (m == 0 || m + 1 >= pts.size()) {
    L.note = "not refined: the minimum is at the end of the grid line";
    return L;
  }
  const GridPoint& lo = pts[m - 1];
  const GridPoint& hi = pts[m + 1];
  if (!usable(lo, settings) || !usable(hi, settings)) {
    L.note = "not refined: a grid neighbour of the minimum did not walk";
    return L;
  }
  double xv = 0, yv = 0;
  if (!parabola_vertex(lo.step_length_m, lo.E_m, pts[m].step_length_m, pts[m].E_m, hi.step_length_m, hi.E_m, xv, yv)) {
    L.note = "not refined: the minimum and its neighbours are collinear";
    return L;
  }
  o.refined = true;
  o.step_length_m = xv;
  o.E_m = yv;
  // the walking speed at S*: linear between the walked grid points that bracket it
  const GridPoint& a = xv < pts[m].step_length_m ? lo : pts[m];
  const GridPoint& b = xv < pts[m].step_length_m ? pts[m] : hi;
  o.mean_speed_m_per_s = lerp(a.step_length_m, a.mean_speed, b.step_length_m, b.mean_speed, xv);
  return L;
}

SweepAnalysis analyze(const std::vector<GridPoint>& points, const AnalysisSettings& settings) {
  SweepAnalysis A;
  A.settings = settings;
  std::map<double, std::vector<GridPoint>> lines;  // by V_TO, increasing
  for (const auto& p : points) {
    lines[p.push_off_speed_m_per_s].push_back(p);
    ++A.points;
    A.walked += p.status == PointStatus::kWalked;
    A.fell += p.status == PointStatus::kFell;
    A.failed += p.status == PointStatus::kFailed;
    A.not_run += p.status == PointStatus::kNotRun;
    A.flew += flew(p, settings);
  }
  std::vector<double> v, s;
  for (auto& [vto, pts] : lines) {
    A.lines.push_back(analyze_line(vto, std::move(pts), settings));
    const LineAnalysis& L = A.lines.back();
    if (L.has_optimum && std::isfinite(L.optimum.mean_speed_m_per_s)) {
      v.push_back(L.optimum.mean_speed_m_per_s);
      s.push_back(L.optimum.step_length_m);
    }
  }
  A.fit = fit_line(v, s);
  return A;
}

}  // namespace biped::analysis
