#pragma once
// YAML bindings for config structs (Drake-style visitors).
//
// Each config struct lists its fields ONCE, in a free function template
//
//   template <class V> void visit(V& v, MyStruct& s) {
//     v.field("mass", s.mass_kg, Unit::kKg, Range::positive(500), "segment mass");
//     ...
//   }
//
// and three visitors walk that list: YamlReader (strict loading, config/yaml_reader.hpp),
// YamlWriter (the resolved config as YAML with every key, config/yaml_writer.hpp) and
// KeyLister (the key table for docs, config/key_list.hpp). The YAML key, unit, allowed range
// or choices and one-line doc live in that one place. Angles are degrees in YAML and radians
// in the struct: bind them with Unit::kDeg (or kDegPerS) and the visitors convert.
//
// What a visitor offers (every visitor implements all of these):
//   v.field(key, double&, Unit, Range, doc)                      a number
//   v.field(key, int&, Range, doc)                               an integer
//   v.field(key, bool&, doc)                                     true / false
//   v.field(key, std::string&, doc)                              text ("" when absent)
//   v.field(key, model::Vec2d&, Unit, Range, doc)                [x, y]
//   v.field(key, std::array<double,N>&, std::array<Unit,N>, Range, doc)   a list of N numbers
//   v.optional_field(key, bool& given, std::array<double,N>&, units, Range, doc)
//                                                                the same, or ~ (given = false)
//   v.interval(key, double& lo, double& hi, Unit, Range, doc)    [min, max] with min < max
//   v.optional_number(key, std::optional<double>&, Unit, Range, doc)   a number, or ~ for none
//   v.choice(key, E&, Choices<E>{{"name", E::kX, "doc"}, ...}, doc)  one of some names
//   v.section(key, T& obj, doc)                                  a nested map: visit(v, obj)
//   v.section_fn(key, doc, [&](auto& v) { ... })                 a nested map, fields inline
//   v.shared_section(key, doc, T& a, T& b)       one map loaded into both (written from a)
//   v.broadcast_section(key, doc, T& a, T& b)    input only: loaded into both, never written
//   v.optional_section(key, bool& present, doc, [&](auto& v) { ... })
//                                                a map whose presence is a setting; ~ = none
//   v.on_load([&] { ... })                       runs while loading only, at that point of the
//                                                visit (derived values; e.g. scale the body)
// Loading follows the order of the visit function, never the order of keys in the file, so
// "X applies after Y" is written by visiting Y first. A key absent from the file keeps the
// struct's value: the struct's default member initializers are the documented defaults.
//
// How to add a section (e.g. `gait`):
//   1. Write the settings struct with defaults in place (gait/settings.hpp or here in config/),
//      units in the member names (step_length_m).
//   2. Write `template <class V> void visit(V& v, gait::GaitSettings& s)` in a header under
//      src/config/ (one v.field(...) per member, with unit, range and doc). It must be
//      declared in namespace biped::config, before it is used.
//   3. Add the member to RunConfig (config/run_config.hpp) and one line to
//      visit(V&, RunConfig&): `v.section("gait", c.gait, "Gait descriptors (Sect. 2.2)");`
//   4. Add the keys with their defaults and comments to configs/defaults.yaml (it is the
//      writer's output with docs: see ConfigDefaults tests), and a test of one bad value.
//   Loading, --set overrides, error messages, the resolved YAML and the key list then follow.
//   A file of another kind (a sweep) binds its own root struct the same way and reads it
//   with read_yaml(doc, obj).
#include <string>
#include <vector>

#include "config/error.hpp"
#include "config/key_list.hpp"
#include "config/schema.hpp"
#include "config/yaml_reader.hpp"
#include "config/yaml_writer.hpp"

namespace biped::config {

// Read a parsed document (file and overrides) into obj, strictly.
template <class T>
void read_yaml(const Document& doc, T& obj) {
  try {
    YamlReader r(doc);
    r.read_root([&](auto& v) { visit(v, obj); });
  } catch (const YAML::Exception& e) {
    // Not expected (the reader checks every node before use); a config error all the same.
    throw ConfigError(doc.origin.file.empty() ? "<config>" : doc.origin.file, "",
                      std::string("YAML error: ") + e.what());
  }
}

// obj as YAML text with every key; with_docs adds a comment line above each key.
template <class T>
std::string write_yaml(const T& obj, bool with_docs = false) {
  T copy = obj;
  YamlWriter w(with_docs);
  w.write_root([&](auto& v) { visit(v, copy); });
  return w.str();
}

// Every key of T with its type, unit, allowed values, the value in obj and its doc.
template <class T>
std::vector<KeyDoc> list_keys(const T& obj) {
  T copy = obj;
  KeyLister l;
  l.list_root([&](auto& v) { visit(v, copy); });
  return l.keys();
}

}  // namespace biped::config
