#include "store/metadata.hpp"

#include <ctime>

#include "biped/version.hpp"

namespace biped::store {

void write_run_metadata(File& f, const RunMetadata& m) {
  f.write_attr_string("program_version", m.program_version.empty() ? kVersion : m.program_version);
  f.write_attr_string("git_commit", m.git_commit.empty() ? kGitCommit : m.git_commit);
  f.write_attr_int64("format_version", m.format_version);
  f.write_attr_string("config_yaml", m.config_yaml);
  f.write_attr_string("config_path", m.config_path);
  f.write_attr_string("created_utc", m.created_utc.empty() ? utc_now_iso8601() : m.created_utc);
  f.write_attr_string("command", m.command);
  write_run_status(f, m.status, m.message);
}

void write_run_status(File& f, const std::string& status, const std::string& message) {
  f.write_attr_string("status", status);
  f.write_attr_string("message", message);
}

RunMetadata read_run_metadata(const File& f) {
  RunMetadata m;
  m.program_version = f.read_attr_string("program_version");
  m.git_commit = f.read_attr_string("git_commit");
  m.format_version = f.read_attr_int64("format_version");
  m.config_yaml = f.read_attr_string("config_yaml");
  m.config_path = f.read_attr_string("config_path");
  m.created_utc = f.read_attr_string("created_utc");
  m.command = f.read_attr_string("command");
  m.status = f.read_attr_string("status");
  m.message = f.read_attr_string("message");
  return m;
}

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  const std::size_t n = std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return std::string(buf, n);
}

namespace {
// Characters a POSIX shell leaves alone in an unquoted word.
bool shell_safe(const std::string& s) {
  if (s.empty()) return false;
  for (char ch : s) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    std::string("_-+=/.,:@%").find(ch) != std::string::npos;
    if (!ok) return false;
  }
  return true;
}
}  // namespace

std::string command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i] ? argv[i] : "";
    if (i) out += ' ';
    if (shell_safe(a)) {
      out += a;
    } else {
      out += '\'';
      for (char ch : a) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      out += '\'';
    }
  }
  return out;
}

}  // namespace biped::store
