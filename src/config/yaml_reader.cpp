#include "config/yaml_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/parser.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace biped::config {

namespace {

bool is_prefix(const std::vector<std::string>& prefix, const std::vector<std::string>& path) {
  if (prefix.size() > path.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (prefix[i] != path[i]) return false;
  return true;
}

bool is_plain(const YAML::Node& n) { return n.IsScalar() && n.Tag() != "!"; }

// A decimal number as YAML writes it: [+-] digits [. digits] [e [+-] digits]; finite.
bool parse_number(const YAML::Node& n, double& out) {
  if (!is_plain(n)) return false;
  const std::string& s = n.Scalar();
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exp_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exp_digits;
    if (exp_digits == 0) return false;
  }
  if (i != s.size()) return false;
  out = std::strtod(s.c_str(), nullptr);
  return std::isfinite(out);
}

bool parse_int(const YAML::Node& n, int& out) {
  if (!is_plain(n)) return false;
  const std::string& s = n.Scalar();
  std::size_t i = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (i == s.size()) return false;
  for (std::size_t k = i; k < s.size(); ++k)
    if (!std::isdigit(static_cast<unsigned char>(s[k]))) return false;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), nullptr, 10);
  if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return false;
  out = static_cast<int>(v);
  return true;
}

bool parse_bool(const YAML::Node& n, bool& out) {
  if (!is_plain(n)) return false;
  const std::string& s = n.Scalar();
  if (s == "true" || s == "True" || s == "TRUE") return out = true, true;
  if (s == "false" || s == "False" || s == "FALSE") return out = false, true;
  return false;
}

std::string shorten(const std::string& s) {
  return s.size() <= 60 ? s : s.substr(0, 57) + "...";
}

// How a value the user gave reads in a message: "-5" (quoted as text), a map, a list, ...
std::string describe_value(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar:
      if (n.Tag() == "!") return fmt::format("the quoted string \"{}\"", shorten(n.Scalar()));
      return fmt::format("\"{}\"", shorten(n.Scalar()));
    case YAML::NodeType::Sequence: {
      bool all_scalars = n.size() <= 12;
      for (const auto& item : n) all_scalars = all_scalars && item.IsScalar();
      if (all_scalars) {
        std::string s = "[";
        for (std::size_t i = 0; i < n.size(); ++i) s += (i ? ", " : "") + n[i].Scalar();
        return shorten(s + "]");
      }
      return fmt::format("a list of {} item{}", n.size(), n.size() == 1 ? "" : "s");
    }
    case YAML::NodeType::Map: return "a map";
  }
  return "a value";
}

std::string position(const YAML::Mark& m) {
  return fmt::format("line {}, column {}", m.line + 1, m.column + 1);
}

const char* kSetHint = "expected key=value with a dotted key, e.g. --set body.mass=70";

// The dotted path of an override key, validated: letters, digits and '_' between dots.
std::vector<std::string> split_key(const std::string& key, const std::string& arg) {
  std::vector<std::string> path;
  std::string part;
  std::istringstream in(key);
  while (std::getline(in, part, '.')) path.push_back(part);
  if (key.empty() || key.back() == '.') path.push_back("");
  for (const auto& p : path) {
    bool ok = !p.empty();
    for (char c : p) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_');
    if (!ok) throw ConfigError("--set " + arg, "", fmt::format("bad key \"{}\"; {}", key, kSetHint));
  }
  return path;
}

// Bounds on an override value's maps, far beyond any config key (the deepest is four keys,
// the whole config a few hundred). An alias can make the value a cycle (`{a: &x {b: *x}}`)
// or repeat a map exponentially often, so without them flatten would not end.
constexpr std::size_t kMaxOverrideDepth = 16;
constexpr std::size_t kMaxOverrideLeaves = 1000;

// Leaves of an override value: a non-empty map contributes each of its keys, recursively.
void flatten(const YAML::Node& value, std::vector<std::string> path, const std::string& arg,
             std::vector<std::pair<std::vector<std::string>, YAML::Node>>& leaves) {
  if (path.size() > kMaxOverrideDepth)
    throw ConfigError("--set " + arg, dotted(path),
                      fmt::format("maps nested more than {} keys deep (a recursive alias?); no "
                                  "config key is that deep",
                                  kMaxOverrideDepth));
  if (leaves.size() >= kMaxOverrideLeaves)
    throw ConfigError("--set " + arg, "",
                      fmt::format("sets more than {} keys (an alias repeating a map?); the whole "
                                  "config has fewer",
                                  kMaxOverrideLeaves));
  if (!value.IsMap() || value.size() == 0) {
    leaves.emplace_back(std::move(path), value);
    return;
  }
  std::vector<std::string> seen;
  for (auto it = value.begin(); it != value.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError("--set " + arg, dotted(path),
                        fmt::format("got {} as a key; expected a key name", describe_value(it->first)));
    const std::string& k = it->first.Scalar();
    auto child = path;
    child.push_back(k);
    for (const auto& s : seen)
      if (s == k) throw ConfigError("--set " + arg, dotted(child), "duplicate key");
    seen.push_back(k);
    flatten(it->second, child, arg, leaves);
  }
}

// Where the documents of a YAML stream start and where their root nodes are, from the
// parser's events. yaml-cpp 0.7's LoadAll loops forever, appending null documents until memory
// runs out, when its parser stops at a token that cannot start a node (a stray ',', as in ",a"
// or "x: 1\n...\n,"): it reports the same document again without consuming anything (yaml-cpp
// issue #1040, fixed in 0.8.0 by PR #1319). parse_text counts the documents with this handler
// instead, three at most: a document that starts where the previous one did is that stuck
// parser, a syntax error.
class DocumentMarks : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;  // OnDocumentStart
  std::vector<YAML::Mark> roots;   // the root node of each document

  void OnDocumentStart(const YAML::Mark& m) override {
    starts.push_back(m);
    want_root_ = true;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& m) {
    if (want_root_) roots.push_back(m);
    want_root_ = false;
  }
  bool want_root_ = false;
};

Document parse_text(const std::string& text, const std::string& name) {
  Document doc;
  doc.origin.file = name;
  DocumentMarks marks;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    // three documents at most: a second one is an error, unless it is the stuck parser's
    // (the third then starts at the same place)
    while (marks.starts.size() < 3 && parser.HandleNextDocument(marks)) {
      const auto& s = marks.starts;
      const std::size_t n = s.size();
      if (n >= 2 && s[n - 1].pos == s[n - 2].pos) {
        const std::size_t at = static_cast<std::size_t>(s[n - 1].pos);
        throw ConfigError(fmt::format("{}:{}:{}", name, s[n - 1].line + 1, s[n - 1].column + 1), "",
                          at < text.size() ? fmt::format("YAML syntax error: unexpected '{}'", text[at])
                                           : std::string("YAML syntax error"));
      }
    }
    if (!marks.starts.empty()) doc.root = YAML::Load(text);  // the first document only
  } catch (const YAML::ParserException& e) {
    const std::string where = e.mark.is_null()
                                  ? name
                                  : fmt::format("{}:{}:{}", name, e.mark.line + 1, e.mark.column + 1);
    throw ConfigError(where, "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name, "", std::string("YAML error: ") + e.what());
  }
  if (marks.starts.size() > 1)
    throw ConfigError(doc.origin.where({}, marks.roots.size() > 1 ? marks.roots[1] : marks.starts[1]), "",
                      "a second YAML document (after ---); a config file holds one");
  if (!doc.root.IsNull() && !doc.root.IsMap())
    throw ConfigError(doc.origin.where({}, doc.root.Mark()), "",
                      fmt::format("got {}; expected a map of sections (body, joints, ...)",
                                  describe_value(doc.root)));
  return doc;
}

}  // namespace

std::string dotted(const std::vector<std::string>& path) {
  std::string s;
  for (const auto& p : path) {
    if (!s.empty() && (p.empty() || p[0] != '[')) s += '.';
    s += p;
  }
  return s;
}

std::string Origin::where(const std::vector<std::string>& path, const YAML::Mark& mark) const {
  // A value set by an override (its key, or below it) is named by the override.
  for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
    if (!path.empty() && is_prefix(it->path, path)) return "--set " + it->arg;
  // A node with no position was created by an override (a section on the way to its key).
  if (mark.is_null()) {
    for (auto it = overrides.rbegin(); it != overrides.rend(); ++it)
      if (is_prefix(path, it->path)) return "--set " + it->arg;
    return file;
  }
  return fmt::format("{}:{}:{}", file, mark.line + 1, mark.column + 1);
}

bool read_text_file(const std::string& path, std::string& text, std::string& why) {
  text.clear();
  // O_NONBLOCK: opening a FIFO without a writer would wait; it is refused below instead
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    why = std::strerror(errno);
    ::close(fd);
    return false;
  }
  if (!S_ISREG(st.st_mode)) {
    why = S_ISDIR(st.st_mode)    ? "it is a directory"
          : S_ISFIFO(st.st_mode) ? "it is not a regular file (a FIFO)"
          : S_ISCHR(st.st_mode)  ? "it is not a regular file (a character device)"
          : S_ISBLK(st.st_mode)  ? "it is not a regular file (a block device)"
          : S_ISSOCK(st.st_mode) ? "it is not a regular file (a socket)"
                                 : "it is not a regular file";
    ::close(fd);
    return false;
  }
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      why = std::string("read error: ") + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    text.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

Document parse_yaml_file(const std::string& path) {
  std::string text, why;
  if (!read_text_file(path, text, why)) throw ConfigError(path, "", fmt::format("cannot read the config file ({})", why));
  return parse_text(text, path);
}

Document parse_yaml_text(const std::string& text, const std::string& source_name) {
  return parse_text(text, source_name);
}

void apply_overrides(Document& doc, const std::vector<std::string>& overrides) {
  for (const auto& arg : overrides) {
    const auto eq = arg.find('=');
    if (eq == std::string::npos) throw ConfigError("--set " + arg, "", kSetHint);
    const std::string key = arg.substr(0, eq);
    const std::vector<std::string> path = split_key(key, arg);
    YAML::Node value;
    const std::string text = arg.substr(eq + 1);
    try {
      value = YAML::Load(text);
    } catch (const YAML::ParserException& e) {
      throw ConfigError("--set " + arg, key, "YAML syntax error in the value: " + e.msg);
    }
    if (value.IsNull()) {
      // yaml-cpp reads a lone ',' (or ',,', ', ') as nothing: say what was written, not "null"
      const auto b = text.find_first_not_of(" \t");
      const std::string t = b == std::string::npos ? "" : text.substr(b, text.find_last_not_of(" \t") - b + 1);
      if (!t.empty() && t != "~" && t != "null" && t != "Null" && t != "NULL" && t.front() != '#')
        throw ConfigError("--set " + arg, key,
                          fmt::format("got \"{}\", which is not a YAML value; expected a value, e.g. --set {}=1 "
                                      "(a list: [1, 2]; text with commas: quoted, '\"a,b\"'; none: ~)",
                                      t, key));
    }
    std::vector<std::pair<std::vector<std::string>, YAML::Node>> leaves;
    flatten(value, path, arg, leaves);
    for (auto& [leaf_path, leaf] : leaves) {
      if (!doc.root.IsMap()) doc.root = YAML::Node(YAML::NodeType::Map);
      YAML::Node cur;
      cur.reset(doc.root);
      for (std::size_t i = 0; i + 1 < leaf_path.size(); ++i) {
        YAML::Node child = cur[leaf_path[i]];
        if (!child.IsMap()) {
          cur[leaf_path[i]] = YAML::Node(YAML::NodeType::Map);
          child.reset(cur[leaf_path[i]]);
        }
        cur.reset(child);
      }
      // An empty map sets no key: it only checks that the section exists.
      const YAML::Node& existing = static_cast<const YAML::Node&>(cur)[leaf_path.back()];
      if (leaf.IsMap() && leaf.size() == 0 && existing.IsDefined() && existing.IsMap()) continue;
      // Remove, then insert: assigning to an existing value would also change every alias
      // (*anchor) of it elsewhere in the file.
      cur.remove(leaf_path.back());
      cur[leaf_path.back()] = leaf;
      doc.origin.overrides.push_back({leaf_path, arg});
    }
  }
}

// ---- YamlReader ----

YamlReader::YamlReader(const Document& doc) : root_(doc.root), origin_(doc.origin) {
  stack_.reserve(16);
}

std::vector<std::string> YamlReader::path_of(const char* key) const {
  auto p = stack_.back().path;
  p.emplace_back(key);
  return p;
}

void YamlReader::fail(const std::vector<std::string>& path, const YAML::Mark& mark,
                      const std::string& problem) const {
  throw ConfigError(origin_.where(path, mark), dotted(path), problem);
}

void YamlReader::fail_value(const std::vector<std::string>& path, const Entry& e,
                            const std::string& expected) const {
  // A null value has no useful position of its own (yaml-cpp puts it on the next line).
  const YAML::Mark mark = e.value.IsNull() ? e.key_node.Mark() : e.value.Mark();
  fail(path, mark, fmt::format("got {}; expected {}", describe_value(e.value), expected));
}

std::vector<YamlReader::Entry> YamlReader::entries_of(const YAML::Node& map,
                                                      const std::vector<std::string>& path) const {
  std::vector<Entry> entries;
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (!it->first.IsScalar())
      fail(path, it->first.Mark(),
           fmt::format("got {} as a key; expected a key name", describe_value(it->first)));
    Entry e{it->first.Scalar(), it->first, it->second};
    for (const auto& prev : entries) {
      if (prev.key == e.key) {
        auto p = path;
        p.push_back(e.key);
        fail(p, e.key_node.Mark(),
             fmt::format("duplicate key (first given at {})", position(prev.key_node.Mark())));
      }
    }
    entries.push_back(std::move(e));
  }
  return entries;
}

void YamlReader::open_root() {
  Frame f;
  f.node = root_;
  if (root_.IsMap()) {
    f.entries = entries_of(root_, {});
  } else if (!root_.IsNull()) {
    fail({}, root_.Mark(),
         fmt::format("got {}; expected a map of sections (body, joints, ...)", describe_value(root_)));
  }
  stack_.push_back(std::move(f));
}

const YamlReader::Entry* YamlReader::take(const char* key) {
  Frame& f = stack_.back();
  bool known = false;
  for (const auto& k : f.known) known = known || k == key;
  if (!known) f.known.emplace_back(key);
  for (const auto& e : f.entries)
    if (e.key == key) return &e;
  return nullptr;
}

YamlReader::Opened YamlReader::open_section(const char* key) {
  const Entry* e = take(key);
  Frame f;
  f.path = path_of(key);
  Opened o = Opened::kAbsent;
  if (e) {
    f.node = e->value;
    if (e->value.IsMap()) {
      f.entries = entries_of(e->value, f.path);
      o = Opened::kMap;
    } else if (e->value.IsNull()) {
      o = Opened::kNull;
    } else {
      f.probe = true;
      o = Opened::kWrongType;
    }
  }
  stack_.push_back(std::move(f));
  return o;
}

void YamlReader::fail_not_a_map() {
  const Frame& f = stack_.back();
  std::string keys;
  for (const auto& k : f.known) keys += (keys.empty() ? "" : ", ") + k;
  fail(f.path, f.node.Mark(),
       fmt::format("got {}; expected a map (a section with keys: {})", describe_value(f.node), keys));
}

void YamlReader::close_section() {
  const Frame& f = stack_.back();
  for (const auto& e : f.entries) {
    bool known = false;
    for (const auto& k : f.known) known = known || k == e.key;
    if (known) continue;
    std::string best;
    int best_d = 3;
    for (const auto& k : f.known) {
      const int d = edit_distance(e.key, k);
      if (d < best_d) best_d = d, best = k;
    }
    auto p = f.path;
    p.push_back(e.key);
    if (!best.empty()) fail(p, e.key_node.Mark(), fmt::format("unknown key; did you mean \"{}\"?", best));
    std::string keys;
    for (const auto& k : f.known) keys += (keys.empty() ? "" : ", ") + k;
    fail(p, e.key_node.Mark(),
         keys.empty() ? std::string("unknown key; this section takes no keys")
                      : fmt::format("unknown key; the keys here are: {}", keys));
  }
  stack_.pop_back();
}

void YamlReader::field(const char* key, double& x, Unit u, Range r, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  double y = 0.0;
  if (!parse_number(e->value, y) || !r.contains(y)) fail_value(path_of(key), *e, expected_number(u, r));
  x = y * unit_scale(u);
}

void YamlReader::optional_number(const char* key, std::optional<double>& x, Unit u, Range r, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  if (e->value.IsNull()) {
    x.reset();
    return;
  }
  double y = 0.0;
  if (!parse_number(e->value, y) || !r.contains(y))
    fail_value(path_of(key), *e, expected_number(u, r) + ", or ~ for none");
  x = y * unit_scale(u);
}

void YamlReader::field(const char* key, int& x, Range r, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  int y = 0;
  if (!parse_int(e->value, y) || !r.contains(y)) fail_value(path_of(key), *e, expected_integer(r));
  x = y;
}

void YamlReader::field(const char* key, bool& x, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  bool y = false;
  if (!parse_bool(e->value, y)) fail_value(path_of(key), *e, expected_bool());
  x = y;
}

void YamlReader::field(const char* key, std::string& x, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  if (!e->value.IsScalar()) fail_value(path_of(key), *e, expected_text());
  x = e->value.Scalar();
}

void YamlReader::field(const char* key, model::Vec2d& p, Unit u, Range r, const char*) {
  double xy[2] = {p.x, p.y};
  const Unit units[2] = {u, u};
  read_list(key, xy, units, 2, r, nullptr);
  p.x = xy[0];
  p.y = xy[1];
}

void YamlReader::read_list(const char* key, double* xs, const Unit* units, std::size_t n, Range r,
                           bool* given) {
  const Entry* e = take(key);
  if (!e) return;
  if (given && e->value.IsNull()) {
    *given = false;
    return;
  }
  const auto path = path_of(key);
  std::string expected = expected_list(n, units, r);
  if (given) expected += ", or ~ for none";
  if (!e->value.IsSequence() || e->value.size() != n) fail_value(path, *e, expected);
  std::vector<double> ys(n);
  for (std::size_t i = 0; i < n; ++i) {
    const YAML::Node item = e->value[i];
    if (!parse_number(item, ys[i]) || !r.contains(ys[i])) {
      auto p = path;
      p.push_back(fmt::format("[{}]", i));
      fail(p, item.Mark(),
           fmt::format("got {}; expected {}", describe_value(item), expected_number(units[i], r)));
    }
  }
  for (std::size_t i = 0; i < n; ++i) xs[i] = ys[i] * unit_scale(units[i]);
  if (given) *given = true;
}

void YamlReader::interval(const char* key, double& lo, double& hi, Unit u, Range r, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  const auto path = path_of(key);
  const std::string expected = expected_interval(u, r);
  double y[2] = {0.0, 0.0};
  if (!e->value.IsSequence() || e->value.size() != 2) fail_value(path, *e, expected);
  for (std::size_t i = 0; i < 2; ++i) {
    const YAML::Node item = e->value[i];
    if (!parse_number(item, y[i]) || !r.contains(y[i])) {
      auto p = path;
      p.push_back(fmt::format("[{}]", i));
      fail(p, item.Mark(), fmt::format("got {}; expected {}", describe_value(item), expected_number(u, r)));
    }
  }
  if (!(y[0] < y[1])) fail_value(path, *e, expected);
  lo = y[0] * unit_scale(u);
  hi = y[1] * unit_scale(u);
}

int YamlReader::read_choice(const char* key, const std::vector<std::string>& names) {
  const Entry* e = take(key);
  if (!e) return -1;
  if (e->value.IsScalar())
    for (std::size_t i = 0; i < names.size(); ++i)
      if (e->value.Scalar() == names[i]) return static_cast<int>(i);
  fail_value(path_of(key), *e, expected_choice(names));
}

std::ptrdiff_t YamlReader::open_list(const char* key) {
  const Entry* e = take(key);
  if (!e) return -1;
  const auto path = path_of(key);
  if (!e->value.IsNull() && !e->value.IsSequence()) fail_value(path, *e, "a list of maps (- key: value ...)");
  lists_.push_back({path, e->value});
  return e->value.IsNull() ? 0 : static_cast<std::ptrdiff_t>(e->value.size());
}

void YamlReader::open_item(std::size_t i) {
  const ListFrame& l = lists_.back();
  Frame f;
  f.path = l.path;
  f.path.push_back("[" + std::to_string(i) + "]");
  f.node = l.node[i];
  if (!f.node.IsMap())
    fail(f.path, f.node.Mark(), fmt::format("got {}; expected a map (an item of the list)", describe_value(f.node)));
  f.entries = entries_of(f.node, f.path);
  stack_.push_back(std::move(f));
}

void YamlReader::text(const char* key, std::string& s, bool (*valid)(const std::string&),
                      const std::string& expected, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  if (!e->value.IsScalar() || !valid(e->value.Scalar())) fail_value(path_of(key), *e, expected);
  s = e->value.Scalar();
}

void YamlReader::number_or_word(const char* key, double& x, int& word, const std::vector<std::string>& words,
                                Unit u, Range r, const char*) {
  const Entry* e = take(key);
  if (!e) return;
  if (e->value.IsScalar())
    for (std::size_t i = 0; i < words.size(); ++i)
      if (e->value.Scalar() == words[i]) {
        word = static_cast<int>(i);
        return;
      }
  double y = 0.0;
  if (!parse_number(e->value, y) || !r.contains(y)) {
    std::string w;
    for (const auto& s : words) w += (w.empty() ? "" : " or ") + ("\"" + s + "\"");
    fail_value(path_of(key), *e, expected_number(u, r) + (w.empty() ? "" : ", or " + w));
  }
  x = y * unit_scale(u);
  word = -1;
}

}  // namespace biped::config
