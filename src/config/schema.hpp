#pragma once
// The vocabulary a config binding is written in: the unit of a value (and its conversion
// between the YAML edge and the struct), the allowed range of a number, the choices of an
// enumerated value, and the text forms shared by the loader, the writer and the key list.
// See config/binding.hpp for how a section is bound.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace biped::config {

// The unit of a config value as written in YAML. The struct field holds SI units and
// radians: Unit::kDeg and Unit::kDegPerS are converted (struct = YAML × π/180) on load and
// back on writing; every other unit is stored as given.
enum class Unit {
  kNone,        // dimensionless, counts, booleans
  kKg,          // kg
  kM,           // m
  kS,           // s
  kHz,          // Hz
  kMPerS,       // m/s
  kMPerS2,      // m/s²
  kKgM2,        // kg m²
  kNPerM,       // N/m
  kNsPerM,      // N s/m
  kNmPerRad,    // N m/rad
  kNmsPerRad,   // N m s/rad
  kDeg,         // deg in YAML, rad in the struct
  kDegPerS,     // deg/s in YAML, rad/s in the struct
  kN,           // N
  kNm,          // N m
  kRadPerS,     // rad/s
  kKgM2PerS,    // kg m²/s (angular momentum)
};

const char* unit_symbol(Unit u);  // "kg", "N m/rad", "deg", ...; "" for kNone
double unit_scale(Unit u);        // struct value = YAML value × unit_scale(u)

// Allowed values of a number, in YAML units (degrees for angles). Every number must also be
// finite.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // true: lo itself is excluded
  bool hi_open = false;

  static Range any() { return {}; }
  // (0, max]
  static Range positive(double max = std::numeric_limits<double>::infinity()) {
    return {0.0, max, true, false};
  }
  // [0, max]
  static Range non_negative(double max = std::numeric_limits<double>::infinity()) {
    return {0.0, max, false, false};
  }
  // [lo, hi]
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  // [lo, ∞)
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity(), false, false}; }

  bool contains(double x) const;
  // "≥ 0", "> 0 and ≤ 500", "≥ -180 and ≤ 180"; "" when any finite number is allowed.
  std::string describe() const;
};

// One value of an enumerated setting: its YAML name, its C++ value and a one-line doc.
template <class E>
struct Choice {
  const char* name;
  E value;
  const char* doc;
};
template <class E>
using Choices = std::vector<Choice<E>>;

// ---- text forms shared by the visitors ----

// A number as YAML text, converted from the struct's unit to the YAML unit, with the fewest
// digits that load back to exactly the same double.
std::string format_number(double struct_value, Unit u);
std::string format_int(int x);
std::string format_bool(bool b);
std::string format_text(const std::string& s);  // a double-quoted YAML scalar
// "[a, b, c]" from already formatted items.
std::string format_list(const std::vector<std::string>& items);

// What a value must be, for messages and the key list.
std::string expected_number(Unit u, const Range& r);            // "a number ≥ 0 (N m/rad)"
std::string expected_integer(const Range& r);                   // "an integer ≥ 1"
std::string expected_bool();                                    // "true or false"
std::string expected_text();                                    // "text"
std::string expected_list(std::size_t n, const Unit* units, const Range& r);  // "a list of 2 numbers (m)"
std::string expected_interval(Unit u, const Range& r);          // "a list [min, max] with min < max, ..."
std::string expected_choice(const std::vector<std::string>& names);  // "one of: none, qdmc"
std::string units_of_list(std::size_t n, const Unit* units);    // "m" or "2 × m, 7 × deg"

// Optimal string alignment distance (Levenshtein with adjacent transpositions).
int edit_distance(const std::string& a, const std::string& b);

}  // namespace biped::config
