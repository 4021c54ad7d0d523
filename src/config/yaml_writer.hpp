#pragma once
// The YAML writer: a visitor (see config/binding.hpp) that writes a config struct as YAML
// text with every key, in visit order, in the YAML units (degrees for angles). Numbers carry
// the fewest digits that load back to the same double, so writing and loading again gives
// the same struct. With docs, each key is preceded by a comment line with its meaning, unit
// and allowed values (configs/defaults.yaml is this output).
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "model/body.hpp"

namespace biped::config {

class YamlWriter {
 public:
  explicit YamlWriter(bool with_docs = false) : docs_(with_docs) {}

  template <class F>
  void write_root(F&& fn) {
    fn(*this);
  }
  const std::string& str() const { return out_; }

  // ---- the visitor interface (see binding.hpp) ----
  void field(const char* key, double& x, Unit u, Range r, const char* doc);
  void field(const char* key, int& x, Range r, const char* doc);
  void field(const char* key, bool& x, const char* doc);
  void field(const char* key, std::string& x, const char* doc);  // text (a path, a name)
  void field(const char* key, model::Vec2d& p, Unit u, Range r, const char* doc);
  template <std::size_t N>
  void field(const char* key, std::array<double, N>& xs, const std::array<Unit, N>& units, Range r,
             const char* doc) {
    write_list(key, xs.data(), units.data(), N, r, doc, true);
  }
  template <std::size_t N>
  void optional_field(const char* key, bool& given, std::array<double, N>& xs,
                      const std::array<Unit, N>& units, Range r, const char* doc) {
    write_list(key, xs.data(), units.data(), N, r, doc, given);
  }
  void interval(const char* key, double& lo, double& hi, Unit u, Range r, const char* doc);
  void optional_number(const char* key, std::optional<double>& x, Unit u, Range r, const char* doc);
  template <class E>
  void choice(const char* key, E& x, const Choices<E>& choices, const char* doc) {
    std::vector<std::string> names;
    std::string value = "~";
    std::string help = doc;
    for (const auto& c : choices) {
      names.emplace_back(c.name);
      if (c.value == x) value = c.name;
      help += fmt_choice(c.name, c.doc);
    }
    put(key, value, help, "", expected_choice(names));
  }

  template <class F>
  void section_fn(const char* key, const char* doc, F&& fn) {
    const std::size_t at = open(key, doc);
    fn(*this);
    close(at);
  }
  template <class T>
  void section(const char* key, T& obj, const char* doc) {
    section_fn(key, doc, [&](auto& v) { visit(v, obj); });
  }
  // Written from the first struct (the format holds one value for both legs).
  template <class T>
  void shared_section(const char* key, const char* doc, T& first, T&) {
    section(key, first, doc);
  }
  // Input only: its effect is in the per-side sections, which are written in full.
  template <class T>
  void broadcast_section(const char* key, const char* doc, T&, T&) {
    note(key, doc);
  }
  template <class F>
  void optional_section(const char* key, bool& present, const char* doc, F&& fn) {
    if (present) {
      section_fn(key, doc, fn);
    } else {
      put(key, "~", doc, "", "a map, or ~ for none");
    }
  }
  template <class T>
  void list_of(const char* key, std::vector<T>& items, const char* doc) {
    if (items.empty()) {
      put(key, "[]", doc, "", "a list of maps");
      return;
    }
    const std::size_t at = open(key, doc);
    for (auto& item : items) {
      YamlWriter w(false);
      visit(w, item);
      item_lines(w.str());
    }
    close(at);
  }
  void text(const char* key, std::string& s, bool (*)(const std::string&), const std::string& expected,
            const char* doc) {
    put(key, s, doc, "", expected);
  }
  void number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words, Unit u,
                      Range r, const char* doc);
  template <class F>
  void on_load(F&&) {}

 private:
  void item_lines(const std::string& item_yaml);  // one list item: "- " before its first line
  static std::string fmt_choice(const char* name, const char* doc);
  void put(const char* key, const std::string& value, const std::string& doc, const std::string& unit,
           const std::string& allowed);
  void write_list(const char* key, const double* xs, const Unit* units, std::size_t n, Range r,
                  const char* doc, bool given);
  void note(const char* key, const char* doc);
  std::size_t open(const char* key, const char* doc);
  void close(std::size_t header_end);
  std::string indent() const { return std::string(2 * depth_, ' '); }

  bool docs_;
  int depth_ = 0;
  std::string out_;
};

}  // namespace biped::config
