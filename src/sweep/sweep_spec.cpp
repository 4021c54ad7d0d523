#include "sweep/sweep_spec.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "config/error.hpp"
#include "config/key_list.hpp"
#include "config/schema.hpp"
#include "config/yaml_reader.hpp"

namespace biped::sweep {

namespace {

namespace fs = std::filesystem;
using config::ConfigError;

// The most points one sweep may hold (a typo such as step 1e-9 is caught here, before any
// value is expanded). Loading checks every point's config, about 0.4 ms each: 1e6 points take
// some minutes to load (and weeks to walk).
constexpr double kMaxPoints = 1e6;

const char* kRootKeys[] = {"description", "base", "set", "grid", "store_trajectories"};
const char* kRangeKeys[] = {"from", "to", "step"};

std::string at(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return file;
  return fmt::format("{}:{}:{}", file, m.line + 1, m.column + 1);
}

std::string shorten(const std::string& s) { return s.size() <= 60 ? s : s.substr(0, 57) + "..."; }

std::string describe(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar: return fmt::format("\"{}\"", shorten(n.Scalar()));
    case YAML::NodeType::Sequence: return fmt::format("a list of {} items", n.size());
    case YAML::NodeType::Map: return "a map";
  }
  return "a value";
}

// A plain decimal as YAML writes it, kept exactly: value = ±digits × 10^(−scale).
struct Decimal {
  bool negative = false;
  std::string digits;  // no leading zeros ("" for zero)
  int scale = 0;       // may be negative (1e3: digits "1", scale −3)
  double value = 0.0;
};

bool parse_decimal(const YAML::Node& n, Decimal& d) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  const std::string& s = n.Scalar();
  std::size_t i = 0;
  d = Decimal{};
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) d.negative = s[i++] == '-';
  std::string digits;
  std::size_t count = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) digits += s[i++], ++count;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) digits += s[i++], ++count, ++d.scale;
  }
  if (count == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    bool neg = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
    std::size_t e_digits = 0;
    long e = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) {
      if (e < 100000) e = e * 10 + (s[i] - '0');
      ++i, ++e_digits;
    }
    if (e_digits == 0) return false;
    d.scale -= static_cast<int>(neg ? -e : e);
  }
  if (i != s.size()) return false;
  const std::size_t nz = digits.find_first_not_of('0');
  d.digits = nz == std::string::npos ? "" : digits.substr(nz);
  d.value = std::strtod(s.c_str(), nullptr);
  return std::isfinite(d.value);
}

// d × 10^scale as an exact integer below 2^53, if it is one.
bool scaled_integer(const Decimal& d, int scale, std::int64_t& out) {
  if (d.digits.empty()) return out = 0, true;
  const int zeros = scale - d.scale;
  if (zeros < 0) return false;  // never: scale is the largest
  if (d.digits.size() + static_cast<std::size_t>(zeros) > 15) return false;
  std::int64_t v = 0;
  for (char c : d.digits) v = v * 10 + (c - '0');
  for (int k = 0; k < zeros; ++k) v *= 10;
  out = d.negative ? -v : v;
  return true;
}

std::string number_text(double x) { return fmt::format("{}", x); }

// The config key table, for units and docs of the axes.
const std::vector<config::KeyDoc>& key_docs() {
  static const std::vector<config::KeyDoc> docs = config::run_config_keys();
  return docs;
}

bool valid_key(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  char prev = '.';
  for (char c : key) {
    if (c == '.' && prev == '.') return false;
    if (c != '.' && !std::isalnum(static_cast<unsigned char>(c)) && c != '_') return false;
    prev = c;
  }
  return true;
}

// True if a is b or a section above it ("gait" and "gait.step_length").
bool covers(const std::string& a, const std::string& b) {
  return a == b || (b.size() > a.size() && b.compare(0, a.size(), a) == 0 && b[a.size()] == '.');
}

std::string yaml_text(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

std::string read_text(const std::string& path, bool& ok, std::string& why) {
  std::string text;
  ok = config::read_text_file(path, text, why);  // a FIFO or a device is refused, never read
  return text;
}

// Keys of a map, checked: scalar keys, no duplicates, each one of `known` (if given).
struct Entry {
  std::string key;
  YAML::Node key_node, value;
};

std::vector<Entry> entries(const YAML::Node& map, const std::string& file, const std::string& prefix,
                           const std::vector<std::string>& known) {
  std::vector<Entry> out;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(at(file, it->first.Mark()), prefix, fmt::format("got {} as a key; expected a key name",
                                                                         describe(it->first)));
    Entry e{it->first.Scalar(), it->first, it->second};
    const std::string dotted_key = prefix.empty() ? e.key : prefix + "." + e.key;
    for (const auto& prev : out)
      if (prev.key == e.key)
        throw ConfigError(at(file, e.key_node.Mark()), dotted_key,
                          fmt::format("duplicate key (first given at line {}, column {})",
                                      prev.key_node.Mark().line + 1, prev.key_node.Mark().column + 1));
    if (!known.empty()) {
      bool ok = false;
      for (const auto& k : known) ok = ok || k == e.key;
      if (!ok) {
        std::string best, all;
        int best_d = 3;
        for (const auto& k : known) {
          const int d = config::edit_distance(e.key, k);
          if (d < best_d) best_d = d, best = k;
          all += (all.empty() ? "" : ", ") + k;
        }
        throw ConfigError(at(file, e.key_node.Mark()), dotted_key,
                          best.empty() ? fmt::format("unknown key; the keys here are: {}", all)
                                       : fmt::format("unknown key; did you mean \"{}\"?", best));
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

constexpr std::size_t kBaseOnly = static_cast<std::size_t>(-1);

// A ConfigError from loading a point's config (point kBaseOnly: the base with `set` alone),
// moved to where the sweep file caused it.
ConfigError relocate(const ConfigError& e, const SweepSpec& s, std::size_t point) {
  const std::string& w = e.where();
  if (w.rfind("--set ", 0) == 0) {
    const std::string arg = w.substr(6);
    for (std::size_t k = 0; k < s.set_overrides.size(); ++k)
      if (s.set_overrides[k] == arg)
        return ConfigError(s.set_where[k], "set", fmt::format("{}: {}", e.key().empty() ? arg : e.key(), e.problem()));
    const auto idx = point == kBaseOnly ? std::vector<std::size_t>() : s.axis_indices(point);
    for (std::size_t a = 0; a < idx.size(); ++a) {
      const GridAxis& ax = s.axes[a];
      if (ax.key + "=" + ax.texts[idx[a]] == arg) {
        const std::string key = e.key().empty() ? ax.key : e.key();
        if (e.problem().rfind("unknown key", 0) == 0)
          return ConfigError(ax.key_where, "grid." + ax.key, fmt::format("not a config key: {}: {}", key, e.problem()));
        return ConfigError(ax.where[idx[a]], "grid." + ax.key,
                           fmt::format("value {} (point {}): {}: {}", ax.texts[idx[a]], point, key, e.problem()));
      }
    }
  }
  // an error of the base file itself, or of the combination (e.g. three gait descriptors)
  const std::string sweep = s.path.empty() ? "<text>" : s.path;
  if (point == kBaseOnly)
    return ConfigError(e.where(), e.key(), fmt::format("{} (the base config of sweep {})", e.problem(), sweep));
  std::string combo;
  const auto idx = s.axis_indices(point);
  for (std::size_t a = 0; a < s.axes.size(); ++a)
    combo += fmt::format("{}{}={}", combo.empty() ? "" : ", ", s.axes[a].key, s.axes[a].texts[idx[a]]);
  return ConfigError(e.where(), e.key(), fmt::format("{} (sweep {}, point {}: {})", e.problem(), sweep, point, combo));
}

// sweep_hash in two parts: the number of points and store_trajectories, then each point.
std::uint64_t hash_prefix(const SweepSpec& s, std::uint64_t n) {
  const std::uint8_t traj = s.store_trajectories ? 1 : 0;
  std::uint64_t h = fnv1a(&n, sizeof n, kFnvOffset);
  return fnv1a(&traj, 1, h);
}
std::uint64_t hash_point(const std::string& y, std::uint64_t h) {
  const std::uint64_t len = y.size();
  h = fnv1a(&len, sizeof len, h);
  return fnv1a(y.data(), y.size(), h);
}

GridAxis read_axis(const Entry& e, const std::string& file) {
  GridAxis ax;
  ax.key = e.key;
  ax.key_where = at(file, e.key_node.Mark());
  const std::string gk = "grid." + e.key;
  if (!valid_key(e.key))
    throw ConfigError(ax.key_where, gk, "bad key; expected a dotted config key, e.g. gait.step_length");
  if (e.value.IsMap()) {
    // a range {from, to, step}
    ax.is_range = true;
    const auto es = entries(e.value, file, gk, {"from", "to", "step"});
    const YAML::Node* v[3] = {nullptr, nullptr, nullptr};
    for (const auto& x : es)
      for (int k = 0; k < 3; ++k)
        if (x.key == kRangeKeys[k]) v[k] = &x.value;
    for (int k = 0; k < 3; ++k)
      if (!v[k])
        throw ConfigError(at(file, e.value.Mark()), gk,
                          fmt::format("missing \"{}\"; a range is {{from, to, step}}", kRangeKeys[k]));
    std::string texts[3];
    for (int k = 0; k < 3; ++k) {
      Decimal d;
      if (!parse_decimal(*v[k], d))
        throw ConfigError(at(file, v[k]->Mark()), gk + "." + kRangeKeys[k],
                          fmt::format("got {}; expected a number", describe(*v[k])));
      texts[k] = v[k]->Scalar();
    }
    ax.numbers = expand_range(texts[0], texts[1], texts[2], at(file, e.value.Mark()), gk);
    for (double x : ax.numbers) {
      ax.texts.push_back(number_text(x));
      ax.where.push_back(at(file, e.value.Mark()));
    }
  } else if (e.value.IsSequence()) {
    if (e.value.size() == 0) throw ConfigError(at(file, e.value.Mark()), gk, "an empty list; expected at least one value");
    for (std::size_t i = 0; i < e.value.size(); ++i) {
      const YAML::Node item = e.value[i];
      if (!item.IsScalar() || item.Scalar().empty())
        throw ConfigError(at(file, item.Mark()), fmt::format("{}[{}]", gk, i),
                          fmt::format("got {}; expected a single value (a number, a name, true/false)",
                                      describe(item)));
      Decimal d;
      if (parse_decimal(item, d)) {
        ax.numbers.push_back(d.value);
      } else {
        ax.numeric = false;
      }
      ax.texts.push_back(item.Scalar());
      ax.where.push_back(at(file, item.Mark()));
    }
    if (!ax.numeric) ax.numbers.clear();
    for (std::size_t i = 0; i < ax.size(); ++i)
      for (std::size_t j = 0; j < i; ++j) {
        const bool same = ax.numeric ? ax.numbers[i] == ax.numbers[j] : ax.texts[i] == ax.texts[j];
        if (same)
          throw ConfigError(ax.where[i], fmt::format("{}[{}]", gk, i),
                            fmt::format("the value {} is given twice (also item {})", ax.texts[i], j));
      }
    // numbers as --set text in their shortest exact form, as ranges are
    if (ax.numeric)
      for (std::size_t i = 0; i < ax.size(); ++i) ax.texts[i] = number_text(ax.numbers[i]);
  } else {
    throw ConfigError(at(file, e.value.IsNull() ? e.key_node.Mark() : e.value.Mark()), gk,
                      fmt::format("got {}; expected a range {{from, to, step}} or a list of values",
                                  describe(e.value)));
  }
  for (const auto& k : key_docs())
    if (k.key == ax.key) ax.units = k.unit, ax.doc = k.doc;
  return ax;
}

}  // namespace

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}

std::vector<double> expand_range(const std::string& from_text, const std::string& to_text,
                                 const std::string& step_text, const std::string& where,
                                 const std::string& key) {
  Decimal d[3];
  const std::string names[3] = {"from", "to", "step"};
  const std::string texts[3] = {from_text, to_text, step_text};
  for (int k = 0; k < 3; ++k)
    if (!parse_decimal(YAML::Node(texts[k]), d[k]))
      throw ConfigError(where, key + "." + names[k], fmt::format("got \"{}\"; expected a number", texts[k]));
  const double from = d[0].value, to = d[1].value, step = d[2].value;
  if (!(step > 0))
    throw ConfigError(where, key + ".step", fmt::format("got {}; expected a step > 0", step_text));
  if (!(to >= from))
    throw ConfigError(where, key, fmt::format("from {} is above to {}; expected from ≤ to", from_text, to_text));
  const double n_real = (to - from) / step;
  if (n_real + 1 > kMaxPoints)
    throw ConfigError(where, key,
                      fmt::format("(to − from)/step = {:.6g}: more than {:.0f} values; expected a larger step",
                                  n_real, kMaxPoints));

  // exact decimal arithmetic: all three as integers × 10^(−scale)
  const int scale = std::max({d[0].scale, d[1].scale, d[2].scale, 0});
  std::int64_t F = 0, T = 0, S = 0;
  if (scale <= 22 && scaled_integer(d[0], scale, F) && scaled_integer(d[1], scale, T) &&
      scaled_integer(d[2], scale, S)) {
    const std::int64_t span = T - F;
    const std::int64_t n = span / S;
    if (n * S != span) {
      // not an exact multiple: allowed within 1e-9 relative (never, for decimals; kept for
      // symmetry with the double path)
      throw ConfigError(where, key,
                        fmt::format("step {} does not divide the range {} to {}: (to − from)/step = {:.10g}; "
                                    "expected a whole number",
                                    step_text, from_text, to_text, n_real));
    }
    double p10 = 1.0;
    for (int k = 0; k < scale; ++k) p10 *= 10.0;  // exact for scale ≤ 22
    std::vector<double> v;
    v.reserve(static_cast<std::size_t>(n + 1));
    for (std::int64_t i = 0; i <= n; ++i) v.push_back(static_cast<double>(F + i * S) / p10);
    return v;
  }
  // too many digits for exact integers: doubles, the end point set to `to`
  const double n_round = std::round(n_real);
  if (std::fabs(n_real - n_round) > 1e-9 * std::max(1.0, std::fabs(n_real)))
    throw ConfigError(where, key,
                      fmt::format("step {} does not divide the range {} to {}: (to − from)/step = {:.10g}; "
                                  "expected a whole number",
                                  step_text, from_text, to_text, n_real));
  const auto n = static_cast<std::int64_t>(n_round);
  std::vector<double> v;
  for (std::int64_t i = 0; i <= n; ++i) v.push_back(i == n ? to : from + static_cast<double>(i) * step);
  return v;
}

std::size_t SweepSpec::num_points() const {
  std::size_t n = axes.empty() ? 0 : 1;
  for (const auto& a : axes) n *= a.size();
  return n;
}

std::vector<std::size_t> SweepSpec::axis_indices(std::size_t p) const {
  std::vector<std::size_t> idx(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    idx[k] = p % axes[k].size();
    p /= axes[k].size();
  }
  return idx;
}

std::vector<std::string> SweepSpec::point_overrides(std::size_t p) const {
  std::vector<std::string> o = set_overrides;
  const auto idx = axis_indices(p);
  for (std::size_t k = 0; k < axes.size(); ++k) o.push_back(axes[k].key + "=" + axes[k].texts[idx[k]]);
  return o;
}

config::RunConfig SweepSpec::point_config(std::size_t p) const {
  try {
    return config::load_run_config_text(base_text, base_path, point_overrides(p));
  } catch (const ConfigError& e) {
    throw relocate(e, *this, p);
  }
}

std::uint64_t sweep_hash(const SweepSpec& s, const std::vector<std::string>& point_yamls) {
  std::uint64_t h = hash_prefix(s, point_yamls.size());
  for (const auto& y : point_yamls) h = hash_point(y, h);
  return h;
}

SweepSpec load_sweep_text(const std::string& text, const std::string& source_name, const std::string& base_dir) {
  SweepSpec s;
  s.path = source_name;
  s.text = text;
  const std::string& file = source_name.empty() ? std::string("<sweep>") : source_name;
  config::Document doc = config::parse_yaml_text(text, file);
  if (!doc.root.IsMap())
    throw ConfigError(file, "", "an empty sweep file; expected base and grid (see src/sweep/sweep_spec.hpp)");
  const auto es = entries(doc.root, file, "", std::vector<std::string>(std::begin(kRootKeys), std::end(kRootKeys)));

  const Entry* base = nullptr;
  const Entry* grid = nullptr;
  const Entry* set = nullptr;
  for (const auto& e : es) {
    if (e.key == "description") {
      if (!e.value.IsScalar())
        throw ConfigError(at(file, e.value.Mark()), "description", fmt::format("got {}; expected text", describe(e.value)));
      s.description = e.value.Scalar();
    } else if (e.key == "base") {
      base = &e;
    } else if (e.key == "grid") {
      grid = &e;
    } else if (e.key == "set") {
      set = &e;
    } else if (e.key == "store_trajectories") {
      const std::string v = e.value.IsScalar() && e.value.Tag() != "!" ? e.value.Scalar() : "";
      if (v == "true" || v == "True" || v == "TRUE") s.store_trajectories = true;
      else if (v == "false" || v == "False" || v == "FALSE") s.store_trajectories = false;
      else
        throw ConfigError(at(file, e.value.IsNull() ? e.key_node.Mark() : e.value.Mark()), "store_trajectories",
                          fmt::format("got {}; expected true or false", describe(e.value)));
    }
  }

  // base: a run config, relative to the sweep file
  if (!base) throw ConfigError(file, "base", "missing; expected the path of a run config (relative to the sweep file)");
  if (!base->value.IsScalar() || base->value.Scalar().empty())
    throw ConfigError(at(file, base->value.IsNull() ? base->key_node.Mark() : base->value.Mark()), "base",
                      fmt::format("got {}; expected the path of a run config", describe(base->value)));
  s.base_given = base->value.Scalar();
  const fs::path bp(s.base_given);
  s.base_path = (bp.is_absolute() || base_dir.empty()) ? bp.string() : (fs::path(base_dir) / bp).lexically_normal().string();
  {
    bool ok = true;
    std::string why;
    s.base_text = read_text(s.base_path, ok, why);
    if (!ok)
      throw ConfigError(at(file, base->value.Mark()), "base",
                        fmt::format("cannot read the base config '{}' ({})", s.base_path, why));
  }

  // set: overrides of the base
  if (set && !set->value.IsNull()) {
    if (!set->value.IsMap())
      throw ConfigError(at(file, set->value.Mark()), "set",
                        fmt::format("got {}; expected a map of config keys to values", describe(set->value)));
    for (const auto& e : entries(set->value, file, "set", {})) {
      if (!valid_key(e.key))
        throw ConfigError(at(file, e.key_node.Mark()), "set." + e.key,
                          "bad key; expected a dotted config key, e.g. gait.cycles");
      // `key: ~` is a valid override (e.g. gait.step_time: ~)
      s.set_overrides.push_back(e.key + "=" + (e.value.IsNull() ? std::string("~") : yaml_text(e.value)));
      s.set_where.push_back(at(file, e.key_node.Mark()));
    }
  }

  // grid: the axes
  if (!grid) throw ConfigError(file, "grid", "missing; expected a map of config keys to ranges or lists");
  if (!grid->value.IsMap() || grid->value.size() == 0)
    throw ConfigError(at(file, grid->value.IsNull() ? grid->key_node.Mark() : grid->value.Mark()), "grid",
                      fmt::format("got {}; expected a map of config keys to {{from, to, step}} or lists",
                                  describe(grid->value)));
  for (const auto& e : entries(grid->value, file, "grid", {})) {
    GridAxis ax = read_axis(e, file);
    for (const auto& prev : s.axes)
      if (covers(prev.key, ax.key) || covers(ax.key, prev.key))
        throw ConfigError(ax.key_where, "grid." + ax.key,
                          fmt::format("overlaps the axis {} (given at {}); expected distinct keys", prev.key,
                                      prev.key_where));
    for (std::size_t k = 0; k < s.set_overrides.size(); ++k) {
      const std::string sk = s.set_overrides[k].substr(0, s.set_overrides[k].find('='));
      if (covers(sk, ax.key) || covers(ax.key, sk))
        throw ConfigError(ax.key_where, "grid." + ax.key,
                          fmt::format("also set by set.{} (at {}); expected it in one place", sk, s.set_where[k]));
    }
    s.axes.push_back(std::move(ax));
  }
  double total = 1;
  for (const auto& a : s.axes) total *= static_cast<double>(a.size());
  if (total > kMaxPoints)
    throw ConfigError(at(file, grid->value.Mark()), "grid", fmt::format("{:.0f} points; expected at most {:.0f} (fewer or shorter axes)", total, kMaxPoints));

  // the base with `set` alone, then every point: a bad value is found now, not half-way
  try {
    s.resolved_base_yaml = config::load_run_config_text(s.base_text, s.base_path, s.set_overrides).resolved_yaml;
  } catch (const ConfigError& e) {
    throw relocate(e, s, kBaseOnly);
  }
  // the hash of sweep_hash, computed point by point: no point's YAML is kept (at the cap,
  // 1e6 points of about 10 kB each would be 10 GB)
  std::uint64_t h = hash_prefix(s, s.num_points());
  for (std::size_t p = 0; p < s.num_points(); ++p) {
    const config::RunConfig c = s.point_config(p);
    if (c.controller.type != config::ControllerType::kQdmc)
      throw ConfigError(at(file, base->value.Mark()), "base",
                        fmt::format("point {}: controller.type is not qdmc; a sweep walks: set controller.type: "
                                    "qdmc in the base config or in set",
                                    p));
    h = hash_point(c.resolved_yaml, h);
  }
  s.hash = h;
  return s;
}

SweepSpec load_sweep_file(const std::string& path) {
  bool ok = true;
  std::string why;
  const std::string text = read_text(path, ok, why);
  if (!ok) throw ConfigError(path, "", fmt::format("cannot read the sweep file ({})", why));
  const fs::path dir = fs::path(path).parent_path();
  return load_sweep_text(text, path, dir.string());
}

}  // namespace biped::sweep
