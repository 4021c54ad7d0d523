#pragma once
// JSON, written by hand for the commands' --json output: strings escaped (RFC 8259),
// non-finite numbers as null, numbers in the shortest form that reads back exactly.
#include <fmt/format.h>

#include <cmath>
#include <string>

namespace biped::app::json {

inline std::string string(const std::string& s) {
  std::string out = "\"";
  for (const unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) out += fmt::format("\\u{:04x}", c);
        else out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

inline std::string number(double x) { return std::isfinite(x) ? fmt::format("{}", x) : "null"; }

inline std::string integer(long long x) { return fmt::format("{}", x); }

inline std::string pair(double a, double b) { return fmt::format("[{}, {}]", number(a), number(b)); }

inline std::string boolean(bool b) { return b ? "true" : "false"; }

}  // namespace biped::app::json
