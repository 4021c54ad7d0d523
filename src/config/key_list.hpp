#pragma once
// The key list: a visitor (see config/binding.hpp) that lists every key of a config with its
// type, unit, allowed values, default and doc, for the README table and `--help`-style docs.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "config/schema.hpp"
#include "model/body.hpp"

namespace biped::config {

struct KeyDoc {
  std::string key;            // dotted: "joints.left_knee.stiffness"
  std::string type;           // "number", "integer", "bool", "choice", "[x, y]", "list of 9", ...
  std::string unit;           // "N m/rad"; "" when dimensionless
  std::string allowed;        // "≥ 0", "one of: standing", ...
  std::string default_value;  // as YAML text; "—" for input-only keys
  std::string doc;
};

class KeyLister {
 public:
  template <class F>
  void list_root(F&& fn) {
    fn(*this);
  }
  const std::vector<KeyDoc>& keys() const { return keys_; }

  // ---- the visitor interface (see binding.hpp) ----
  void field(const char* key, double& x, Unit u, Range r, const char* doc);
  void field(const char* key, int& x, Range r, const char* doc);
  void field(const char* key, bool& x, const char* doc);
  void field(const char* key, std::string& x, const char* doc);  // text (a path, a name)
  void field(const char* key, model::Vec2d& p, Unit u, Range r, const char* doc);
  template <std::size_t N>
  void field(const char* key, std::array<double, N>& xs, const std::array<Unit, N>& units, Range r,
             const char* doc) {
    list(key, xs.data(), units.data(), N, r, doc, true);
  }
  template <std::size_t N>
  void optional_field(const char* key, bool& given, std::array<double, N>& xs,
                      const std::array<Unit, N>& units, Range r, const char* doc) {
    list(key, xs.data(), units.data(), N, r, doc, given);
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
      help += std::string("; ") + c.name + ": " + c.doc;
    }
    add(key, "choice", "", expected_choice(names), value, help);
  }

  template <class F>
  void section_fn(const char* key, const char* doc, F&& fn) {
    path_.emplace_back(key);
    fn(*this);
    path_.pop_back();
  }
  template <class T>
  void section(const char* key, T& obj, const char* doc) {
    section_fn(key, doc, [&](auto& v) { visit(v, obj); });
  }
  template <class T>
  void shared_section(const char* key, const char* doc, T& first, T&) {
    section(key, first, doc);
  }
  template <class T>
  void broadcast_section(const char* key, const char* doc, T& first, T&) {
    add_section(key, doc, "—");
    ++input_only_;
    section(key, first, doc);
    --input_only_;
  }
  template <class F>
  void optional_section(const char* key, bool& present, const char* doc, F&& fn) {
    add_section(key, doc, present ? "given" : "~ (none)");
    section_fn(key, doc, fn);
  }
  template <class T>
  void list_of(const char* key, std::vector<T>& items, const char* doc) {
    add(key, "list of maps", "", "each item a map of the keys below", std::to_string(items.size()) + " items", doc);
    path_.emplace_back(std::string(key) + "[]");
    T item{};
    visit(*this, item);
    path_.pop_back();
  }
  void text(const char* key, std::string& s, bool (*)(const std::string&), const std::string& expected,
            const char* doc) {
    add(key, "name", "", expected, s.empty() ? "—" : s, doc);
  }
  void number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words, Unit u,
                      Range r, const char* doc);
  template <class F>
  void on_load(F&&) {}

 private:
  void add(const char* key, std::string type, std::string unit, std::string allowed,
           std::string default_value, std::string doc);
  void add_section(const char* key, const char* doc, const char* default_value);
  void list(const char* key, const double* xs, const Unit* units, std::size_t n, Range r,
            const char* doc, bool given);

  std::vector<std::string> path_;
  std::vector<KeyDoc> keys_;
  int input_only_ = 0;
};

// The key list as a Markdown table: | key | type | unit | allowed | default | meaning |.
std::string keys_markdown(const std::vector<KeyDoc>& keys);

}  // namespace biped::config
