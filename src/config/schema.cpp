#include "config/schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>


namespace biped::config {

const char* unit_symbol(Unit u) {
  switch (u) {
    case Unit::kNone: return "";
    case Unit::kKg: return "kg";
    case Unit::kM: return "m";
    case Unit::kS: return "s";
    case Unit::kHz: return "Hz";
    case Unit::kMPerS: return "m/s";
    case Unit::kMPerS2: return "m/s²";
    case Unit::kKgM2: return "kg m²";
    case Unit::kNPerM: return "N/m";
    case Unit::kNsPerM: return "N s/m";
    case Unit::kNmPerRad: return "N m/rad";
    case Unit::kNmsPerRad: return "N m s/rad";
    case Unit::kDeg: return "deg";
    case Unit::kDegPerS: return "deg/s";
    case Unit::kN: return "N";
    case Unit::kNm: return "N m";
    case Unit::kRadPerS: return "rad/s";
    case Unit::kKgM2PerS: return "kg m²/s";
  }
  return "";
}

double unit_scale(Unit u) {
  return (u == Unit::kDeg || u == Unit::kDegPerS) ? M_PI / 180.0 : 1.0;
}

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lo_open ? !(x > lo) : !(x >= lo)) return false;
  if (hi_open ? !(x < hi) : !(x <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  std::string lo_text, hi_text;
  if (std::isfinite(lo)) lo_text = fmt::format("{} {}", lo_open ? ">" : "≥", lo);
  if (std::isfinite(hi)) hi_text = fmt::format("{} {}", hi_open ? "<" : "≤", hi);
  if (!lo_text.empty() && !hi_text.empty()) return lo_text + " and " + hi_text;
  return lo_text + hi_text;
}

namespace {
// Shortest round-trip text of y; "1e-06" becomes "1.0e-06" so that YAML 1.1 readers
// (PyYAML) see a float too.
std::string shortest(double y) {
  std::string t = fmt::format("{}", y);
  const auto e = t.find('e');
  if (e != std::string::npos && t.find('.') == std::string::npos) t.insert(e, ".0");
  return t;
}
}  // namespace

std::string format_number(double x, Unit u) {
  const double s = unit_scale(u);
  if (!std::isfinite(x)) return x != x ? ".nan" : (x > 0 ? ".inf" : "-.inf");
  if (s == 1.0) return shortest(x);
  // The loader computes x = y × s; find the shortest y that gives x back exactly.
  const double y = x / s;
  for (int digits = 1; digits <= 17; ++digits) {
    const double c = std::strtod(fmt::format("{:.{}g}", y, digits).c_str(), nullptr);
    if (c * s == x) return shortest(c);
  }
  double up = y, down = y;
  for (int k = 0; k < 8; ++k) {
    up = std::nextafter(up, HUGE_VAL);
    down = std::nextafter(down, -HUGE_VAL);
    if (up * s == x) return shortest(up);
    if (down * s == x) return shortest(down);
  }
  return shortest(y);  // not reachable for finite x in practice
}

std::string format_int(int x) { return fmt::format("{}", x); }
std::string format_bool(bool b) { return b ? "true" : "false"; }

std::string format_text(const std::string& s) {
  std::string r = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') r += '\\';
    r += c;
  }
  return r + "\"";
}

std::string format_list(const std::vector<std::string>& items) {
  std::string s = "[";
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += ", ";
    s += items[i];
  }
  return s + "]";
}

namespace {
std::string with_unit(std::string text, Unit u) {
  if (u != Unit::kNone) text += fmt::format(" ({})", unit_symbol(u));
  return text;
}
std::string with_range(std::string text, const Range& r) {
  const std::string d = r.describe();
  if (!d.empty()) text += " " + d;
  return text;
}
}  // namespace

std::string expected_number(Unit u, const Range& r) { return with_unit(with_range("a number", r), u); }

std::string expected_integer(const Range& r) { return with_range("an integer", r); }

std::string expected_bool() { return "true or false"; }
std::string expected_text() { return "text"; }

std::string units_of_list(std::size_t n, const Unit* units) {
  // Runs of equal units: "m" when all agree, else "2 × m, 7 × deg".
  std::vector<std::pair<Unit, int>> runs;
  for (std::size_t i = 0; i < n; ++i) {
    if (!runs.empty() && runs.back().first == units[i]) ++runs.back().second;
    else runs.push_back({units[i], 1});
  }
  if (runs.size() == 1) return unit_symbol(runs[0].first);
  std::string s;
  for (const auto& [u, count] : runs) {
    if (!s.empty()) s += ", ";
    s += fmt::format("{} × {}", count, u == Unit::kNone ? "-" : unit_symbol(u));
  }
  return s;
}

std::string expected_list(std::size_t n, const Unit* units, const Range& r) {
  std::string s = fmt::format("a list of {} numbers", n);
  const std::string d = r.describe();
  if (!d.empty()) s += ", each " + d;
  const std::string us = units_of_list(n, units);
  if (!us.empty()) s += " (" + us + ")";
  return s;
}

std::string expected_interval(Unit u, const Range& r) {
  std::string s = "a list [min, max] of 2 numbers with min < max";
  const std::string d = r.describe();
  if (!d.empty()) s += ", each " + d;
  return with_unit(s, u);
}

std::string expected_choice(const std::vector<std::string>& names) {
  std::string s = "one of: ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) s += ", ";
    s += names[i];
  }
  return s;
}

int edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const int cost = (a[i - 1] == b[j - 1]) ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  }
  return d[n][m];
}

}  // namespace biped::config
