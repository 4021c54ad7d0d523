// libFuzzer target over the strict run-config loader (config/run_config.hpp).
//
// Build and run (Debian's clang-14 + libclang-rt-14-dev; libFuzzer + ASan + UBSan, the `fuzz`
// CMake preset, build-fuzz/):
//
//   scripts/fuzz.sh [SECONDS]               # fuzz_config, 600 s by default; exit 1 on a finding
//   FUZZ_TARGET=sweep scripts/fuzz.sh       # fuzz_sweep (fuzz_sweep.cpp)
//
// or by hand:
//
//   cmake --preset fuzz && cmake --build --preset fuzz
//   mkdir -p build-fuzz/corpus-config && cd build-fuzz
//   nice -n 10 ./fuzz_config -jobs=1 -max_len=4096 -timeout=10 -max_total_time=600 \
//       -dict=../tests/fuzz/config.dict corpus-config ../tests/fuzz/corpus/config
//   ./fuzz_config crash-<sha1>              # replay one finding
//
// New inputs collect in build-fuzz/corpus-config; the seed corpus tests/fuzz/corpus/config (the
// configs, good and bad test configs, hand-written edge cases edge_*, and what earlier runs
// found) is kept small: new inputs are added only where they cover new edges:
//   build-fuzz/fuzz_config -set_cover_merge=1 -use_counters=0 tests/fuzz/corpus/config build-fuzz/corpus-config
//
// Each input is YAML text and is loaded three ways:
//   1. as a config file:  load_run_config_text(text, "<fuzz>", {});
//   2. as a config file with `--set` overrides taken from the input itself: every comment line
//      "#set key=value" (at most 4; YAML ignores them, so the file is the same), or, when there
//      is none, the first two lines of the input verbatim;
//   3. as the value of one override: "--set body=<first line>" over the built-in defaults.
// config::ConfigError is the loader's documented answer to bad input and is expected. Anything
// else is a finding: a crash, a sanitizer report, an exception of another type (it escapes and
// aborts), a run over -timeout, a leak. One invariant is checked as well: a config that loads
// must load back from its own resolved YAML (what an output file stores) to the same YAML.
// Every finding becomes a test in tests/config/test_config_fuzz_regressions.cpp.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "config/error.hpp"
#include "config/run_config.hpp"

namespace {

using biped::config::ConfigError;
using biped::config::RunConfig;

std::vector<std::string> lines_of(const std::string& text, std::size_t max_lines) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size() && lines.size() < max_lines) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

// The `--set` arguments of way 2.
std::vector<std::string> overrides_of(const std::string& text) {
  std::vector<std::string> sets;
  for (const auto& line : lines_of(text, 10000)) {
    if (line.rfind("#set ", 0) == 0) sets.push_back(line.substr(5));
    if (sets.size() == 4) return sets;
  }
  if (!sets.empty()) return sets;
  return lines_of(text, 2);
}

[[noreturn]] void finding(const char* what, const std::string& detail) {
  std::fprintf(stderr, "fuzz_config: %s\n%s\n", what, detail.c_str());
  std::abort();
}

// Known and reported, not a loader crash: body.mass and body.height accept any positive
// number, and a body so small (mass × height² below about 1e-300) scales to a segment value
// that underflows to 0, which the resolved YAML then states and the strict loader refuses.
// The round-trip check skips such bodies; everything else must round-trip.
bool scaled_body_underflows(const RunConfig& c) {
  for (const auto& s : c.model.body.segment)
    if (!(s.mass_kg > 0) || !(s.length_m > 0) || !(s.inertia_kgm2 > 0)) return true;
  return false;
}

// Loads; a loaded config must round-trip through its resolved YAML.
void load_checked(const std::string& text, const std::vector<std::string>& overrides) {
  RunConfig c;
  try {
    c = biped::config::load_run_config_text(text, "<fuzz>", overrides);
  } catch (const ConfigError&) {
    return;  // expected: bad input is reported as a ConfigError
  }
  if (scaled_body_underflows(c)) return;
  std::string again;
  try {
    again = biped::config::load_run_config_text(c.resolved_yaml, "<resolved>", {}).resolved_yaml;
  } catch (const ConfigError& e) {
    finding("the resolved YAML of a loaded config does not load back", e.what());
  }
  if (again != c.resolved_yaml)
    finding("the resolved YAML does not round-trip", c.resolved_yaml + "\n---- reloaded:\n" + again);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  load_checked(text, {});
  load_checked(text, overrides_of(text));
  load_checked("", {"body=" + lines_of(text, 1).front()});
  return 0;
}
