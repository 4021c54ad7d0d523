#include "config/yaml_writer.hpp"

#include <fmt/format.h>

namespace biped::config {

std::string YamlWriter::fmt_choice(const char* name, const char* doc) {
  return fmt::format("; {}: {}", name, doc);
}

void YamlWriter::put(const char* key, const std::string& value, const std::string& doc,
                     const std::string& unit, const std::string& allowed) {
  if (docs_) {
    std::string what = unit;
    if (!allowed.empty()) what += (what.empty() ? "" : "; ") + allowed;
    out_ += fmt::format("{}# {}{}\n", indent(), doc, what.empty() ? "" : " [" + what + "]");
    out_ += fmt::format("{}{}: {}\n", indent(), key, value);
  } else {
    out_ += fmt::format("{}{}: {}{}\n", indent(), key, value, unit.empty() ? "" : "  # " + unit);
  }
}

void YamlWriter::field(const char* key, double& x, Unit u, Range r, const char* doc) {
  put(key, format_number(x, u), doc, unit_symbol(u), r.describe());
}

void YamlWriter::optional_number(const char* key, std::optional<double>& x, Unit u, Range r, const char* doc) {
  put(key, x ? format_number(*x, u) : std::string("~"), doc, unit_symbol(u), r.describe() + ", or ~");
}

void YamlWriter::field(const char* key, int& x, Range r, const char* doc) {
  put(key, format_int(x), doc, "", expected_integer(r));
}

void YamlWriter::field(const char* key, bool& x, const char* doc) {
  put(key, format_bool(x), doc, "", expected_bool());
}

void YamlWriter::field(const char* key, std::string& x, const char* doc) {
  put(key, format_text(x), doc, "", expected_text());
}

void YamlWriter::field(const char* key, model::Vec2d& p, Unit u, Range r, const char* doc) {
  const double xy[2] = {p.x, p.y};
  const Unit units[2] = {u, u};
  write_list(key, xy, units, 2, r, doc, true);
}

void YamlWriter::write_list(const char* key, const double* xs, const Unit* units, std::size_t n,
                            Range r, const char* doc, bool given) {
  const std::string unit = units_of_list(n, units);
  std::string allowed = r.describe();
  if (!allowed.empty()) allowed = "each " + allowed;
  if (!given) {
    put(key, "~", doc, unit, allowed.empty() ? "~ for none" : allowed + "; ~ for none");
    return;
  }
  std::vector<std::string> items;
  for (std::size_t i = 0; i < n; ++i) items.push_back(format_number(xs[i], units[i]));
  put(key, format_list(items), doc, unit, allowed);
}

void YamlWriter::interval(const char* key, double& lo, double& hi, Unit u, Range r, const char* doc) {
  std::string allowed = "min < max";
  if (!r.describe().empty()) allowed += ", each " + r.describe();
  put(key, format_list({format_number(lo, u), format_number(hi, u)}), doc, unit_symbol(u), allowed);
}

void YamlWriter::note(const char* key, const char* doc) {
  if (docs_) out_ += fmt::format("{}# {}: (input only) {}\n", indent(), key, doc);
}

std::size_t YamlWriter::open(const char* key, const char* doc) {
  if (docs_) {
    if (depth_ == 0 && !out_.empty()) out_ += "\n";
    out_ += fmt::format("{}# {}\n", indent(), doc);
  }
  out_ += fmt::format("{}{}:\n", indent(), key);
  ++depth_;
  return out_.size();
}

void YamlWriter::close(std::size_t header_end) {
  --depth_;
  // A section with nothing written in it is an empty map, not null.
  if (out_.size() == header_end) out_.insert(out_.size() - 1, " {}");
}

void YamlWriter::item_lines(const std::string& item_yaml) {
  std::size_t start = 0;
  bool first = true;
  while (start < item_yaml.size()) {
    std::size_t end = item_yaml.find('\n', start);
    if (end == std::string::npos) end = item_yaml.size();
    out_ += indent() + (first ? "- " : "  ") + item_yaml.substr(start, end - start) + "\n";
    first = false;
    start = end + 1;
  }
}

void YamlWriter::number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words,
                                Unit u, Range r, const char* doc) {
  std::string allowed = r.describe();
  for (const auto& w : words) allowed += (allowed.empty() ? "" : " or ") + w;
  const bool is_word = word >= 0 && word < static_cast<int>(words.size());
  put(key, is_word ? words[static_cast<std::size_t>(word)] : format_number(x, u), doc, is_word ? "" : unit_symbol(u),
      allowed);
}

}  // namespace biped::config
