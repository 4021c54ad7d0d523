#include "mpi/sweep_mpi.hpp"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <exception>
#include <filesystem>
#include <functional>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

#include "sweep/journal.hpp"

namespace biped::mpi {

namespace {

namespace fs = std::filesystem;
using clock_type = std::chrono::steady_clock;
using store::PointResult;

enum Tag : int { kReady = 1, kAssign = 2, kFatal = 3, kDone = 4 };
constexpr std::int64_t kNone = -1;
constexpr auto kIdle = std::chrono::milliseconds(1);  // a loop with nothing to do sleeps this long

double seconds_since(clock_type::time_point t) { return std::chrono::duration<double>(clock_type::now() - t).count(); }

void say(std::FILE* log, const std::string& s) {
  if (log) {
    std::fprintf(log, "biped sweep: %s\n", s.c_str());
    std::fflush(log);
  }
}

// Errors of MPI calls abort the job (MPI_ERRORS_ARE_FATAL, the default on the communicator);
// the return codes are checked all the same.
void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw MpiError(fmt::format("{} failed (MPI error {})", what, code));
}

void send_bytes(const Session& s, int to, int tag, const std::string& b) {
  check(MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, to, tag, s.comm()), "MPI_Send");
}

// The next message from anyone (from: MPI_ANY_SOURCE) with tag `tag` (MPI_ANY_TAG), if one is
// there: true and its source, tag and bytes.
bool poll(const Session& s, int from, int tag, int& source, int& got_tag, std::string& bytes) {
  int flag = 0;
  MPI_Status st;
  check(MPI_Iprobe(from, tag, s.comm(), &flag, &st), "MPI_Iprobe");
  if (!flag) return false;
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  bytes.assign(static_cast<std::size_t>(n), '\0');
  check(MPI_Recv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, s.comm(), MPI_STATUS_IGNORE), "MPI_Recv");
  source = st.MPI_SOURCE;
  got_tag = st.MPI_TAG;
  return true;
}

// An index travels as its 8 bytes (every rank runs the same binary, so the same byte order).
void assign(const Session& s, int to, std::int64_t index) {
  std::string b(sizeof index, '\0');
  std::memcpy(b.data(), &index, sizeof index);
  send_bytes(s, to, kAssign, b);
}

const char* signal_name(int sig) {
  switch (sig) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

std::string list_points(const std::vector<std::size_t>& v) {
  std::string t;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k == 20) return t + fmt::format(", … ({} in all)", v.size());
    t += fmt::format("{}{}", k ? ", " : "", v[k]);
  }
  return t;
}

// `threads` OpenMP threads computing points from next() until it has none, each point exactly
// as the single-process sweep computes it (sweep::compute_point), handing each to deliver();
// false from deliver: the sweep stopped, compute no more. Nothing leaves the parallel region.
void compute_team(const sweep::SweepSpec& spec, const std::string& output, int threads,
                  const std::function<bool(std::size_t&)>& next,
                  const std::function<bool(std::size_t, PointResult&&)>& deliver) {
  Eigen::setNbThreads(1);  // one thread per point: the same arithmetic whatever the team
#pragma omp parallel num_threads(threads)
  {
    std::size_t p = 0;
    bool go = true;
    while (go) {
      try {
        go = next(p) && deliver(p, sweep::compute_point(spec, p, output));
      } catch (...) {
        go = false;  // not expected (compute_point never throws); the slot ends
      }
    }
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// rank 0

Master::Master(const Session& s, const sweep::SweepSpec& spec, std::string output, std::FILE* log)
    : s_(s), spec_(spec), output_(std::move(output)), log_(log) {}

sweep::PointExecutor Master::executor() {
  return [this](const std::vector<std::size_t>& todo, int threads, const sweep::DeliverPoint& deliver) {
    serve(todo, threads, deliver);
  };
}

void Master::die(int sig) {
  std::map<int, std::vector<std::size_t>> by_rank;
  {
    std::lock_guard<std::mutex> l(in_flight_mutex_);
    for (const auto& [p, r] : in_flight_) by_rank[r].push_back(p);
  }
  std::string where;
  for (const auto& [r, v] : by_rank)
    where += fmt::format("{}point{} {} on rank {}", where.empty() ? "" : "; ", v.size() == 1 ? "" : "s", list_points(v), r);
  std::size_t n = 0, written = 0;
  for (const auto& kv : by_rank) n += kv.second.size();
  {
    std::lock_guard<std::mutex> l(stats_mutex_);
    written = stats_.remote_results + stats_.local_results;
  }
  say(log_, fmt::format("terminated by {} (mpirun and srun send it when a rank died or the job was cancelled): "
                        "every finished point is in the journal '{}' ({} this run); {} point{} in flight {} lost{}; "
                        "`biped sweep --resume` computes {} again",
                        signal_name(sig), sweep::journal_path(output_), written, n,
                        n == 1 ? "" : "s", n == 1 ? "is" : "are", n ? " (" + where + ")" : "",
                        n == 1 ? "it" : "them"));
  std::fflush(nullptr);
  std::_Exit(128 + sig);
}

void Master::serve(const std::vector<std::size_t>& todo, int threads, const sweep::DeliverPoint& deliver) {
  const auto t0 = clock_type::now();
  std::atomic<std::size_t> next{0}, delivered{0};
  std::atomic<bool> stopping{false};
  // the one queue, shared by this rank's threads and the other ranks' requests
  auto take = [&](std::size_t& p, int rank) {
    if (stopping.load()) return false;
    const std::size_t k = next.fetch_add(1);
    if (k >= todo.size()) return false;
    p = todo[k];
    std::lock_guard<std::mutex> l(in_flight_mutex_);
    in_flight_[p] = rank;
    return true;
  };
  // every result, local or remote, goes through run_sweep's writer
  auto give = [&](std::size_t p, PointResult&& r, bool remote) {
    const auto w0 = clock_type::now();
    const bool ok = deliver(p, std::move(r));
    {
      std::lock_guard<std::mutex> l(stats_mutex_);
      stats_.writer_s += seconds_since(w0);
      ++(remote ? stats_.remote_results : stats_.local_results);
    }
    {
      std::lock_guard<std::mutex> l(in_flight_mutex_);
      in_flight_.erase(p);
    }
    if (ok)
      ++delivered;
    else
      stopping.store(true);
    return ok;
  };

  std::atomic<bool> local_done{false};
  std::thread local([&] {
    compute_team(
        spec_, output_, std::max(1, threads), [&](std::size_t& p) { return take(p, 0); },
        [&](std::size_t p, PointResult&& r) { return give(p, std::move(r), false); });
    local_done.store(true);
  });
  struct Join {
    std::thread& t;
    std::atomic<bool>& stop;
    ~Join() {
      stop.store(true);
      if (t.joinable()) t.join();
    }
  } join{local, stopping};

  std::string fatal;
  std::string bytes;
  while (!(local_done.load() && (stopping.load() || delivered.load() == todo.size()))) {
    if (const int sig = s_.pending_signal()) die(sig);
    int from = 0, tag = 0;
    const auto r0 = clock_type::now();
    if (!poll(s_, MPI_ANY_SOURCE, MPI_ANY_TAG, from, tag, bytes)) {
      std::this_thread::sleep_for(kIdle);
      continue;
    }
    if (tag == kReady) {
      if (!bytes.empty()) {
        sweep::JournalPoint jp;
        bool known = false;
        if (sweep::decode_point(bytes, jp)) {
          std::lock_guard<std::mutex> l(in_flight_mutex_);
          const auto it = in_flight_.find(jp.index);
          known = it != in_flight_.end() && it->second == from;
        }
        stats_.receive_s += seconds_since(r0);
        if (!known) {
          if (fatal.empty())
            fatal = fmt::format("rank {} sent a result that is not one of its points in flight ({} bytes)", from,
                                bytes.size());
          stopping.store(true);
        } else {
          give(static_cast<std::size_t>(jp.index), std::move(jp.result), true);
        }
      }
      std::size_t p = 0;
      assign(s_, from, take(p, from) ? static_cast<std::int64_t>(p) : kNone);
    } else if (tag == kFatal) {
      if (fatal.empty()) fatal = fmt::format("rank {}: {}", from, bytes);
      stopping.store(true);
    } else if (tag == kDone) {
      ++workers_done_;
    }
  }
  local.join();
  stats_.wall_s += seconds_since(t0);
  if (!fatal.empty()) throw std::runtime_error(fatal);
}

void Master::release() noexcept {
  if (released_) return;
  released_ = true;
  try {
    std::string bytes;
    while (workers_done_ < s_.size() - 1) {
      if (const int sig = s_.pending_signal()) die(sig);
      int from = 0, tag = 0;
      if (!poll(s_, MPI_ANY_SOURCE, MPI_ANY_TAG, from, tag, bytes)) {
        std::this_thread::sleep_for(kIdle);
        continue;
      }
      if (tag == kReady) {
        if (!bytes.empty()) {
          sweep::JournalPoint jp;
          if (sweep::decode_point(bytes, jp))
            say(log_, fmt::format("rank {} finished point {} after the sweep stopped: not journaled "
                                  "(--resume computes it again)",
                                  from, jp.index));
        }
        assign(s_, from, kNone);
      } else if (tag == kFatal) {
        say(log_, fmt::format("rank {}: {}", from, bytes));
      } else if (tag == kDone) {
        ++workers_done_;
      }
    }
  } catch (const std::exception& e) {
    say(log_, fmt::format("error while releasing the other ranks: {}", e.what()));
    MPI_Abort(s_.comm(), 1);
  }
}

std::string Master::stats_text() const {
  const Stats& x = stats_;
  const std::size_t n = x.remote_results + x.local_results;
  if (n == 0) return "rank 0 wrote no results";
  const double per_writer = x.writer_s / static_cast<double>(n);
  const double per_recv = x.remote_results ? x.receive_s / static_cast<double>(x.remote_results) : 0.0;
  const double per = per_writer + per_recv;
  return fmt::format("rank 0 wrote {} results ({} from other ranks): {:.3f} ms each (receive {:.3f} ms, journal "
                     "with fdatasync + snapshots {:.3f} ms): the writer absorbs at most {:.0f} results/s",
                     n, x.remote_results, 1e3 * per, 1e3 * per_recv, 1e3 * per_writer, per > 0 ? 1.0 / per : 0.0);
}

// ---------------------------------------------------------------------------------------------
// the other ranks

void run_worker(const Session& s, const sweep::SweepSpec& spec, const std::string& output, int threads,
                std::FILE* log) {
  const int slots = std::max(1, threads);
  // points handed to this rank, for its compute threads
  std::mutex qm;
  std::condition_variable qcv;
  std::deque<std::size_t> queue;
  bool closed = false;
  // finished points, for the main thread to send
  std::mutex om;
  std::vector<std::pair<std::size_t, PointResult>> outbox;

  auto next = [&](std::size_t& p) {
    std::unique_lock<std::mutex> l(qm);
    qcv.wait(l, [&] { return !queue.empty() || closed; });
    if (queue.empty()) return false;
    p = queue.front();
    queue.pop_front();
    return true;
  };
  auto done = [&](std::size_t p, PointResult&& r) {
    std::lock_guard<std::mutex> l(om);
    outbox.emplace_back(p, std::move(r));
    return true;
  };
  auto close = [&] {
    {
      std::lock_guard<std::mutex> l(qm);
      closed = true;
    }
    qcv.notify_all();
  };
  std::thread team([&] { compute_team(spec, output, slots, next, done); });
  struct Join {
    std::thread& t;
    std::function<void()> close;
    ~Join() {
      close();
      if (t.joinable()) t.join();
    }
  } join{team, close};

  for (int k = 0; k < slots; ++k) send_bytes(s, 0, kReady, "");
  int live = slots;  // slots not yet answered "none"
  std::set<std::size_t> mine;  // points in flight here
  bool checked_runs = !spec.store_trajectories, refuse = false;
  std::vector<std::pair<std::size_t, PointResult>> sending;
  std::string bytes;
  while (live > 0) {
    if (const int sig = s.pending_signal()) {
      say(log, fmt::format("{}: terminated by {}; {} point{} in flight here{} not journaled (--resume computes {})",
                           s.where(), signal_name(sig), mine.size(), mine.size() == 1 ? "" : "s",
                           mine.empty() ? "" : " (" + list_points({mine.begin(), mine.end()}) + ")",
                           mine.size() == 1 ? "it" : "them"));
      std::fflush(nullptr);
      std::_Exit(128 + sig);
    }
    bool busy = false;
    {
      std::lock_guard<std::mutex> l(om);
      sending.swap(outbox);
    }
    for (auto& [p, r] : sending) {
      sweep::JournalPoint jp;
      jp.index = p;
      jp.result = std::move(r);
      send_bytes(s, 0, kReady, sweep::encode_point(jp));
      mine.erase(p);
      busy = true;
    }
    sending.clear();
    int from = 0, tag = 0;
    if (poll(s, 0, kAssign, from, tag, bytes)) {
      busy = true;
      std::int64_t v = kNone;
      if (bytes.size() == sizeof v) std::memcpy(&v, bytes.data(), sizeof v);
      if (v < 0) {
        --live;
      } else {
        if (!checked_runs) {  // rank 0 made OUT.h5.runs/ before it handed out the first point
          checked_runs = true;
          std::error_code ec;
          if (!fs::is_directory(sweep::runs_dir(output), ec)) {
            refuse = true;
            send_bytes(s, 0, kFatal,
                       fmt::format("{} cannot see '{}': the sweep stores trajectories, which every rank writes "
                                   "there, so it needs a filesystem all ranks share",
                                   s.where(), sweep::runs_dir(output)));
          }
        }
        if (refuse) {
          send_bytes(s, 0, kReady, "");  // the slot back, the point not computed
        } else {
          mine.insert(static_cast<std::size_t>(v));
          {
            std::lock_guard<std::mutex> l(qm);
            queue.push_back(static_cast<std::size_t>(v));
          }
          qcv.notify_one();
        }
      }
    }
    if (!busy) std::this_thread::sleep_for(kIdle);
  }
  close();
  team.join();
  send_bytes(s, 0, kDone, "");
}

}  // namespace biped::mpi
