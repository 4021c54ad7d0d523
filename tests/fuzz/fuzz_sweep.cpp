// libFuzzer target over the sweep file loader (sweep/sweep_spec.hpp), the companion of
// fuzz_config.cpp (which says how to build and run; here: FUZZ_TARGET=sweep scripts/fuzz.sh).
//
// Each input is a sweep file's text, loaded by sweep::load_sweep_text(text, "<fuzz>", DIR)
// with DIR = the repository's sweeps/ folder, so that `base: ../configs/basic_gait.yaml` (the
// seeds in tests/fuzz/corpus/sweep) names a real config. config::ConfigError is expected;
// anything else is a finding (crash, sanitizer report, other exception, hang, leak). A sweep
// that loads must load again to the same hash and points.
//
// Two kinds of input are skipped before loading, because their cost is the design, not a bug
// (both reported to the sweep loader's author):
//   - a grid of more than kMaxPoints points: the loader loads every point's config once
//     (up to its cap of 1e6 points, about a millisecond each under ASan), so a short range
//     such as {from: 1, to: 100000, step: 1} takes minutes;
//   - a `base` outside the repository: the loader refuses what is not a regular file (a
//     FIFO, /dev/zero: tests/sweep/test_sweep_inputs.cpp) but reads a regular one whole.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "config/error.hpp"
#include "sweep/sweep_spec.hpp"

namespace {

namespace fs = std::filesystem;
using biped::config::ConfigError;

constexpr double kMaxPoints = 16;

const std::string kSource = BIPED_SOURCE_DIR;
const std::string kBaseDir = kSource + "/sweeps";

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_sweep: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// An upper estimate of the grid's points (a list: its length; a range: (to − from)/step + 1).
double estimated_points(const YAML::Node& grid) {
  double total = 1;
  if (!grid.IsMap()) return total;
  for (auto it = grid.begin(); it != grid.end(); ++it) {
    const YAML::Node v = it->second;
    double n = 1;
    if (v.IsSequence()) n = static_cast<double>(v.size());
    if (v.IsMap()) {
      double x[3] = {0, 0, 0};
      const char* keys[3] = {"from", "to", "step"};
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        // the first entry of that key (the loader refuses duplicates)
        const std::string key = keys[k];
        bool found = false;
        for (auto r = v.begin(); r != v.end() && !found; ++r)
          if (r->first.IsScalar() && r->first.Scalar() == key && r->second.IsScalar()) {
            x[k] = std::strtod(r->second.Scalar().c_str(), nullptr);
            found = true;
          }
        ok = ok && found;
      }
      if (ok && x[2] > 0 && x[1] >= x[0]) n = std::floor((x[1] - x[0]) / x[2]) + 1;
      if (!std::isfinite(n)) n = 1e300;
    }
    total *= std::max(n, 1.0);
  }
  return total;
}

// True when the input is one of the two skipped kinds (see the top of the file).
bool skipped(const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return false;  // the loader reports it
  }
  if (!root.IsMap()) return false;
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (!it->first.IsScalar()) continue;
    const std::string& key = it->first.Scalar();
    if (key == "grid" && estimated_points(it->second) > kMaxPoints) return true;
    if (key == "base" && it->second.IsScalar()) {
      const fs::path p(it->second.Scalar());
      const fs::path full = (p.is_absolute() ? p : fs::path(kBaseDir) / p).lexically_normal();
      const std::string s = full.string();
      std::error_code ec;
      if (s.rfind(kSource + "/", 0) != 0) return true;
      if (fs::exists(full, ec) && !fs::is_regular_file(full, ec) && !fs::is_directory(full, ec)) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (skipped(text)) return 0;
  biped::sweep::SweepSpec s;
  try {
    s = biped::sweep::load_sweep_text(text, "<fuzz>", kBaseDir);
  } catch (const ConfigError&) {
    return 0;  // expected: bad input is reported as a ConfigError
  }
  std::size_t product = 1;
  for (const auto& a : s.axes) product *= a.size();
  if (s.axes.empty() || s.num_points() != product)
    finding("a loaded sweep has no axes or a wrong point count", text);
  biped::sweep::SweepSpec again;
  try {
    again = biped::sweep::load_sweep_text(text, "<fuzz>", kBaseDir);
  } catch (const ConfigError& e) {
    finding("a sweep that loaded once does not load again", e.what());
  }
  if (again.hash != s.hash || again.num_points() != s.num_points())
    finding("loading the same sweep twice gives another hash", text);
  return 0;
}
