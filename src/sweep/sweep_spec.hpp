#pragma once
// The sweep file: a base run config, overrides on top of it, and a grid of config values
// whose product is the set of runs (DESIGN.md, "Who uses it": launch a sweep; Sect. 3.3.2's
// grid S × V_TO is sweeps/paper_grid.yaml).
//
//   description: "Figs. 15-18"           # optional, free text
//   base: ../configs/basic_gait.yaml     # required: a run config, relative to this file
//   set:                                 # optional: overrides of the base, dotted keys (or maps)
//     gait.cycles: 4
//   grid:                                # required, at least one axis; each key a config key
//     gait.push_off_speed: {from: 0.8, to: 1.5, step: 0.1}   # a range: from, to, step > 0
//     gait.step_length: [0.60, 0.70, 0.80]                   # or a list of values
//   store_trajectories: false            # optional: also store each run's trajectory
//
// The points are the product of the axes in the order the file lists them, the LAST axis
// varying fastest (row-major, numpy's `ravel` of an `indexing="ij"` mesh): point p has axis
// indices (i_0, ..., i_{k-1}) with p = Σ i_j · Π_{l>j} n_l. Point p's config is the base
// file's text loaded by config::load_run_config_text with, as `--set` overrides in this order,
// every `set` entry (file order) and then `key=value` for each axis. So a point is exactly
//   biped simulate BASE --set <set entries> --set <axis 0>=<v> --set <axis 1>=<w> ...
//
// Ranges include their end point exactly once: n = (to − from)/step + 1 must be an integer
// within 1e-9 relative, and value i is from + i·step evaluated in exact decimal arithmetic
// (from, to and step as the decimals written, scaled to integers by a common power of ten)
// and rounded once to the nearest double — so 0.50..0.85 step 0.01 gives 36 values whose last
// is the double nearest 0.85, as the YAML 0.85 is. Numbers written with more than 15
// significant digits use from + i·step in double precision, the last value set to `to`.
//
// Loading is strict, in the manner of the run config (config/yaml_reader.hpp): an unknown or
// duplicate key, a missing base or grid, a bad range, a step that does not divide its range,
// a grid key that is not a config key or a value the config refuses, a key both in `set` and
// in `grid`: each throws config::ConfigError naming the sweep file's line and column. Every
// point's config is loaded once at load time, so no bad value is found half-way through a
// sweep. (The config visitor of config/binding.hpp binds fixed keys; a sweep's `set` and
// `grid` are maps of arbitrary config keys, so this file reads its own small schema by hand,
// with the same errors.)
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "config/run_config.hpp"

namespace biped::sweep {

// One axis of the grid: a config key and its values.
struct GridAxis {
  std::string key;                  // dotted config key, e.g. "gait.step_length"
  bool numeric = true;              // every value a number (stored as float64; else strings)
  std::vector<double> numbers;      // the values as numbers (numeric axes)
  std::vector<std::string> texts;   // the values as `--set` YAML text (numbers: shortest exact)
  std::vector<std::string> where;   // per value: "file:line:col" of its definition
  std::string key_where;            // "file:line:col" of the key
  bool is_range = false;            // written as {from, to, step}
  std::string units;                // the config key's unit as written in YAML ("m", "deg", "")
  std::string doc;                  // the config key's meaning
  std::size_t size() const { return texts.size(); }
};

struct SweepSpec {
  std::string path;                 // the sweep file as given ("" when loaded from text)
  std::string text;                 // the sweep file's text, verbatim
  std::string description;
  std::string base_given;           // `base` as written
  std::string base_path;            // `base` resolved against the sweep file's directory
  std::string base_text;            // the base config's text, verbatim
  std::vector<std::string> set_overrides;  // "key=value", in file order
  std::vector<std::string> set_where;      // their positions
  std::vector<GridAxis> axes;       // in file order; the last varies fastest
  bool store_trajectories = false;
  std::string resolved_base_yaml;   // the base with `set` applied, every key (no grid values)
  std::uint64_t hash = 0;           // identity of the sweep: see sweep_hash

  std::size_t num_points() const;
  // Axis indices of point p (size axes.size()).
  std::vector<std::size_t> axis_indices(std::size_t p) const;
  // The `--set` overrides that make point p from the base: set entries, then the axes.
  std::vector<std::string> point_overrides(std::size_t p) const;
  // Point p's config (throws config::ConfigError located in the sweep file).
  config::RunConfig point_config(std::size_t p) const;
};

// Reads and checks a sweep file (every point's config is loaded once). Throws ConfigError.
SweepSpec load_sweep_file(const std::string& path);
// The same from text; base paths are resolved against base_dir.
SweepSpec load_sweep_text(const std::string& text, const std::string& source_name,
                          const std::string& base_dir);

// The values of a range axis (the rules above); `where` names the range in messages. The
// arguments are the YAML texts of from, to and step. Throws ConfigError.
std::vector<double> expand_range(const std::string& from, const std::string& to,
                                 const std::string& step, const std::string& where,
                                 const std::string& key);

// What makes two sweeps the same for --resume: a 64-bit FNV-1a hash over the number of
// points, store_trajectories, and every point's resolved config (its YAML with every key),
// in point order. Comments and formatting of the files do not change it; any change to what
// a point would compute (a value, a default of the program) does.
std::uint64_t sweep_hash(const SweepSpec& s, const std::vector<std::string>& point_yamls);

// 64-bit FNV-1a, continuing from h (start with kFnvOffset).
inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;
std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = kFnvOffset);

}  // namespace biped::sweep
