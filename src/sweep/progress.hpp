#pragma once
// Progress of a sweep on stderr. On a terminal (isatty) one line, rewritten in place as
// points finish:
//   sweep  37/288 (12.8%)  0.41 points/s  ETA 10m12s  fell 5  failed 0
// otherwise (a log file, a pipe) the same text as plain lines, one every few points (about
// twenty over the sweep, and at least every minute), so that logs stay short. The rate is
// over the points this invocation computed (not those a --resume found done), per second of
// wall time since it started.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <string>

namespace biped::sweep {

class Progress {
 public:
  // total: points in the sweep; already: done before this invocation, of which already_fell
  // fell and already_failed failed (the counts shown are over the whole grid). out == nullptr:
  // silent.
  Progress(std::size_t total, std::size_t already, std::size_t already_fell, std::size_t already_failed,
           std::FILE* out, bool terminal);
  // One more point finished (fell, failed: its outcome).
  void point_done(bool fell, bool failed);
  // The last line (and a newline on a terminal).
  void finish();
  // The current line's text (without "\r" or "\n").
  std::string line() const;

 private:
  using clock = std::chrono::steady_clock;
  std::size_t total_, already_, done_ = 0, fell_ = 0, failed_ = 0;
  std::size_t every_;
  std::size_t last_printed_ = 0;
  std::FILE* out_;
  bool terminal_;
  clock::time_point start_, last_time_;
};

// "1h02m", "10m12s", "42s".
std::string format_duration(double seconds);

}  // namespace biped::sweep
