#pragma once
// What made a file: the root attributes every file biped writes carries (DESIGN.md,
// "Interface": the resolved config, program version and git commit on the root).
//
//   attribute        type     meaning
//   program_version  string   biped::kVersion of the program that wrote the file
//   git_commit       string   biped::kGitCommit (12 hex digits, or "unknown")
//   format_version   int64    layout version of biped's files (kFileFormatVersion)
//   config_yaml      string   the resolved config, as YAML text
//   config_path      string   the config file it came from ("" when none)
//   created_utc      string   ISO 8601, e.g. "2024-05-01T12:34:56Z"
//   command          string   the command line, shell-quoted
//   status           string   the run's outcome ("running", "walked", "fell", "failed", ...)
//   message          string   a line explaining the status ("" when none)
//
// All strings are variable-length UTF-8 (h5py reads them as str); a variable-length
// attribute is not bound by HDF5's 64 KiB attribute-header limit, so long configs fit.
#include <string>

#include "store/hdf5.hpp"

namespace biped::store {

inline constexpr std::int64_t kFileFormatVersion = 1;

struct RunMetadata {
  std::string program_version;  // empty on write: biped::kVersion
  std::string git_commit;       // empty on write: biped::kGitCommit
  std::int64_t format_version = kFileFormatVersion;
  std::string config_yaml;
  std::string config_path;
  std::string created_utc;      // empty on write: now (utc_now_iso8601)
  std::string command;
  std::string status;
  std::string message;
};

// Writes (replacing) every attribute of the table above on the root of f.
void write_run_metadata(File& f, const RunMetadata& meta);
// Replaces only status and message (the end of a run that began with write_run_metadata).
void write_run_status(File& f, const std::string& status, const std::string& message);
// Reads them back; throws StoreError if one is missing.
RunMetadata read_run_metadata(const File& f);

// The current time, UTC, as "YYYY-MM-DDTHH:MM:SSZ".
std::string utc_now_iso8601();
// argv joined by spaces, each argument single-quoted where a POSIX shell would need it.
std::string command_line(int argc, const char* const* argv);

}  // namespace biped::store
