#pragma once
// The strict YAML loader: a visitor (see config/binding.hpp) that reads a parsed YAML tree
// into a config struct. Loading follows the order of the visit function, not the order of
// the keys in the file; a key absent from the file keeps the struct's value (its default).
// Every problem throws ConfigError with file:line:column (or the --set argument), the dotted
// key, the value given and what was expected:
//   unknown key (with the closest known key when the edit distance is ≤ 2), duplicate key,
//   wrong type (a string for a number, a map for a list, a list of the wrong length, ...),
//   out-of-range number, invalid choice, YAML syntax error, missing or unreadable file.
#include <yaml-cpp/yaml.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/error.hpp"
#include "config/schema.hpp"
#include "model/body.hpp"

namespace biped::config {

// Where the values in a tree came from: a file (positions from the YAML marks) and the
// --set overrides merged into it (named by their argument).
struct Origin {
  struct Override {
    std::vector<std::string> path;  // dotted key, split
    std::string arg;                // "key=value" as given
  };
  std::string file;  // the path as the user gave it, or a name such as "<defaults>"
  std::vector<Override> overrides;

  // "--set k=v" when the value at `path` came from an override, else "file:line:col".
  std::string where(const std::vector<std::string>& path, const YAML::Mark& mark) const;
};

// A parsed config document: the tree (a map or null) and where it came from.
struct Document {
  YAML::Node root;
  Origin origin;
};

// The whole text of a regular file (symbolic links followed). false with `why` ("No such file
// or directory", "it is a directory", "it is not a regular file (a FIFO)", ...) otherwise:
// a FIFO, a device or a socket is refused before anything is read, so /dev/zero or a pipe
// without a writer can never stall a load.
bool read_text_file(const std::string& path, std::string& text, std::string& why);

// Read and parse one YAML document. Throws ConfigError: missing or unreadable file, YAML
// syntax error (file:line:col), more than one document, a root that is not a map.
Document parse_yaml_file(const std::string& path);
Document parse_yaml_text(const std::string& text, const std::string& source_name);

// Merge `--set key=value` overrides into the tree, in order (a later one wins). The value is
// parsed as YAML; a map value sets each of its keys (so `--set body={mass: 70}` is
// `--set body.mass=70`), any other value replaces what the file had at that key. Unknown
// keys and bad values are found when the tree is read, and are named by the argument.
void apply_overrides(Document& doc, const std::vector<std::string>& overrides);

class YamlReader {
 public:
  explicit YamlReader(const Document& doc);

  // Read the root map with fn(*this) and check it for unknown keys.
  template <class F>
  void read_root(F&& fn) {
    open_root();
    fn(*this);
    close_section();
  }

  // ---- the visitor interface (see binding.hpp) ----
  void field(const char* key, double& x, Unit u, Range r, const char* doc);
  void field(const char* key, int& x, Range r, const char* doc);
  void field(const char* key, bool& x, const char* doc);
  void field(const char* key, std::string& x, const char* doc);  // text (a path, a name)
  void field(const char* key, model::Vec2d& p, Unit u, Range r, const char* doc);
  template <std::size_t N>
  void field(const char* key, std::array<double, N>& xs, const std::array<Unit, N>& units, Range r,
             const char* doc) {
    read_list(key, xs.data(), units.data(), N, r, nullptr);
  }
  template <std::size_t N>
  void optional_field(const char* key, bool& given, std::array<double, N>& xs,
                      const std::array<Unit, N>& units, Range r, const char* doc) {
    read_list(key, xs.data(), units.data(), N, r, &given);
  }
  void interval(const char* key, double& lo, double& hi, Unit u, Range r, const char* doc);
  void optional_number(const char* key, std::optional<double>& x, Unit u, Range r, const char* doc);
  template <class E>
  void choice(const char* key, E& x, const Choices<E>& choices, const char* doc) {
    std::vector<std::string> names;
    for (const auto& c : choices) names.emplace_back(c.name);
    const int i = read_choice(key, names);
    if (i >= 0) x = choices[static_cast<std::size_t>(i)].value;
  }

  template <class F>
  void section_fn(const char* key, const char* doc, F&& fn) {
    const Opened o = open_section(key);
    fn(*this);
    if (o == Opened::kWrongType) fail_not_a_map();
    close_section();
  }
  template <class T>
  void section(const char* key, T& obj, const char* doc) {
    section_fn(key, doc, [&](auto& v) { visit(v, obj); });
  }
  // One YAML section for two equal structs (a thigh for both legs): loaded into both.
  template <class T>
  void shared_section(const char* key, const char* doc, T& first, T& second) {
    section_fn(key, doc, [&](auto& v) { visit(v, first); visit(v, second); });
  }
  // An input-only section that sets two structs (joints.all_hips): loaded into both.
  template <class T>
  void broadcast_section(const char* key, const char* doc, T& first, T& second) {
    shared_section(key, doc, first, second);
  }
  // A section whose presence is itself a setting (present = true); null or ~ means absent.
  template <class F>
  void optional_section(const char* key, bool& present, const char* doc, F&& fn) {
    const Opened o = open_section(key);
    if (o == Opened::kNull) present = false;
    if (o == Opened::kMap) present = true;
    if (o == Opened::kMap || o == Opened::kWrongType) fn(*this);
    if (o == Opened::kWrongType) fail_not_a_map();
    close_section();
  }
  // A list of maps (v.list_of): each item starts from T{} and is read with visit(v, item);
  // absent keeps `items`, null or [] empties it, anything else replaces it whole.
  template <class T>
  void list_of(const char* key, std::vector<T>& items, const char* doc) {
    const std::ptrdiff_t n = open_list(key);
    if (n < 0) return;
    std::vector<T> read;
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      open_item(static_cast<std::size_t>(i));
      T item{};
      visit(*this, item);
      close_section();
      read.push_back(std::move(item));
    }
    lists_.pop_back();
    items = std::move(read);
  }
  // A name (a string) that valid() accepts; `expected` says what is.
  void text(const char* key, std::string& s, bool (*valid)(const std::string&), const std::string& expected,
            const char* doc);
  // A number (in unit u, range r) or one of `words` (word = its index; -1: a number was given).
  void number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words, Unit u,
                      Range r, const char* doc);
  // Runs now, in visit order, while loading only (derived values, e.g. scaling the body).
  template <class F>
  void on_load(F&& fn) {
    fn();
  }

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  struct Frame {
    std::vector<std::string> path;
    std::vector<Entry> entries;
    std::vector<std::string> known;  // keys the visit function asked for
    YAML::Node node;                 // the section's node (probe frames: the offending value)
    bool probe = false;              // wrong type: only collecting the known keys
  };
  enum class Opened { kAbsent, kNull, kMap, kWrongType };

  struct ListFrame {
    std::vector<std::string> path;
    YAML::Node node;
  };
  std::ptrdiff_t open_list(const char* key);  // items in the list; -1 when absent
  void open_item(std::size_t i);
  void open_root();
  Opened open_section(const char* key);
  void close_section();
  [[noreturn]] void fail_not_a_map();
  const Entry* take(const char* key);
  void read_list(const char* key, double* xs, const Unit* units, std::size_t n, Range r, bool* given);
  int read_choice(const char* key, const std::vector<std::string>& names);
  std::vector<Entry> entries_of(const YAML::Node& map, const std::vector<std::string>& path) const;
  std::vector<std::string> path_of(const char* key) const;
  [[noreturn]] void fail(const std::vector<std::string>& path, const YAML::Mark& mark,
                         const std::string& problem) const;
  [[noreturn]] void fail_value(const std::vector<std::string>& path, const Entry& e,
                               const std::string& expected) const;

  YAML::Node root_;
  Origin origin_;
  std::vector<Frame> stack_;
  std::vector<ListFrame> lists_;
};

// Dotted form of a path: {"joints", "left_knee", "range", "[1]"} → "joints.left_knee.range[1]".
std::string dotted(const std::vector<std::string>& path);

}  // namespace biped::config
