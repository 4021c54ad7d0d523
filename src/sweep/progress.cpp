#include "sweep/progress.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace biped::sweep {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

Progress::Progress(std::size_t total, std::size_t already, std::size_t already_fell, std::size_t already_failed,
                   std::FILE* out, bool terminal)
    : total_(total), already_(already), fell_(already_fell), failed_(already_failed), out_(out), terminal_(terminal) {
  const std::size_t todo = total > already ? total - already : 0;
  every_ = std::max<std::size_t>(1, todo / 20);
  start_ = last_time_ = clock::now();
  if (out_ && terminal_) {
    std::fprintf(out_, "\r\x1b[K%s", line().c_str());
    std::fflush(out_);
  }
}

std::string Progress::line() const {
  const std::size_t done = already_ + done_;
  const double elapsed = std::chrono::duration<double>(clock::now() - start_).count();
  const double rate = (done_ > 0 && elapsed > 0) ? done_ / elapsed : 0.0;
  const std::size_t left = total_ > done ? total_ - done : 0;
  const std::string eta = left == 0 ? "0s" : (rate > 0 ? format_duration(left / rate) : "?");
  const double pct = total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0;
  return fmt::format("sweep {:>{}}/{} ({:.1f}%)  {:.3g} points/s  ETA {}  fell {}  failed {}", done,
                     fmt::format("{}", total_).size(), total_, pct, rate, eta, fell_, failed_);
}

void Progress::point_done(bool fell, bool failed) {
  ++done_;
  fell_ += fell;
  failed_ += failed;
  if (!out_) return;
  if (terminal_) {
    std::fprintf(out_, "\r\x1b[K%s", line().c_str());
    std::fflush(out_);
    return;
  }
  const auto now = clock::now();
  if (done_ - last_printed_ >= every_ || now - last_time_ >= std::chrono::minutes(1)) {
    std::fprintf(out_, "%s\n", line().c_str());
    std::fflush(out_);
    last_printed_ = done_;
    last_time_ = now;
  }
}

void Progress::finish() {
  if (!out_) return;
  if (terminal_) {
    std::fprintf(out_, "\r\x1b[K%s\n", line().c_str());
  } else if (last_printed_ != done_ || done_ == 0) {
    std::fprintf(out_, "%s\n", line().c_str());
  }
  std::fflush(out_);
}

}  // namespace biped::sweep
