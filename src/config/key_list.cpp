#include "config/key_list.hpp"

#include <fmt/format.h>

#include "config/yaml_reader.hpp"

namespace biped::config {

void KeyLister::add(const char* key, std::string type, std::string unit, std::string allowed,
                    std::string default_value, std::string doc) {
  auto p = path_;
  p.emplace_back(key);
  const std::string k = dotted(p);
  for (const auto& e : keys_)
    if (e.key == k) return;  // listed already (a section visited for two structs)
  if (input_only_ > 0) default_value = "—";
  keys_.push_back({k, std::move(type), std::move(unit), std::move(allowed), std::move(default_value),
                   std::move(doc)});
}

void KeyLister::add_section(const char* key, const char* doc, const char* default_value) {
  add(key, "section", "", "a map", default_value, doc);
}

void KeyLister::field(const char* key, double& x, Unit u, Range r, const char* doc) {
  add(key, "number", unit_symbol(u), r.describe(), format_number(x, u), doc);
}

void KeyLister::optional_number(const char* key, std::optional<double>& x, Unit u, Range r, const char* doc) {
  add(key, "number or ~", unit_symbol(u), r.describe(), x ? format_number(*x, u) : std::string("~"), doc);
}

void KeyLister::field(const char* key, int& x, Range r, const char* doc) {
  add(key, "integer", "", r.describe(), format_int(x), doc);
}

void KeyLister::field(const char* key, bool& x, const char* doc) {
  add(key, "bool", "", "true, false", format_bool(x), doc);
}

void KeyLister::field(const char* key, std::string& x, const char* doc) {
  add(key, "text", "", "", format_text(x), doc);
}

void KeyLister::field(const char* key, model::Vec2d& p, Unit u, Range r, const char* doc) {
  const double xy[2] = {p.x, p.y};
  const Unit units[2] = {u, u};
  list(key, xy, units, 2, r, doc, true);
}

void KeyLister::list(const char* key, const double* xs, const Unit* units, std::size_t n, Range r,
                     const char* doc, bool given) {
  std::vector<std::string> items;
  for (std::size_t i = 0; i < n; ++i) items.push_back(format_number(xs[i], units[i]));
  std::string allowed = r.describe().empty() ? "" : "each " + r.describe();
  if (!given) allowed += allowed.empty() ? "~ for none" : "; ~ for none";
  add(key, n == 2 ? "[x, y]" : fmt::format("list of {}", n), units_of_list(n, units), allowed,
      given ? format_list(items) : "~", doc);
}

void KeyLister::interval(const char* key, double& lo, double& hi, Unit u, Range r, const char* doc) {
  std::string allowed = "min < max";
  if (!r.describe().empty()) allowed += ", each " + r.describe();
  add(key, "[min, max]", unit_symbol(u), allowed,
      format_list({format_number(lo, u), format_number(hi, u)}), doc);
}

std::string keys_markdown(const std::vector<KeyDoc>& keys) {
  auto cell = [](const std::string& s) {
    std::string out;
    for (char c : s) {
      if (c == '|') out += "\\|";
      else out += c;
    }
    return out.empty() ? std::string(" ") : out;
  };
  std::string s = "| key | type | unit | allowed | default | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& k : keys)
    s += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", k.key, cell(k.type), cell(k.unit),
                     cell(k.allowed), cell(k.default_value), cell(k.doc));
  return s;
}

void KeyLister::number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words,
                               Unit u, Range r, const char* doc) {
  std::string allowed = r.describe();
  for (const auto& w : words) allowed += (allowed.empty() ? "" : " or ") + w;
  const bool is_word = word >= 0 && word < static_cast<int>(words.size());
  add(key, "number or word", unit_symbol(u), allowed,
      is_word ? words[static_cast<std::size_t>(word)] : format_number(x, u), doc);
}

}  // namespace biped::config
