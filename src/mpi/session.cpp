#include "mpi/session.hpp"

#include <fmt/format.h>
#include <pthread.h>
#include <time.h>

namespace biped::mpi {

namespace {

std::string error_text(int code) {
  char buf[MPI_MAX_ERROR_STRING];
  int n = 0;
  if (MPI_Error_string(code, buf, &n) != MPI_SUCCESS) return fmt::format("MPI error {}", code);
  return std::string(buf, static_cast<std::size_t>(n));
}

void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw MpiError(fmt::format("{} failed: {}", what, error_text(code)));
}

}  // namespace

Session::Session() {
  sigemptyset(&blocked_);
  sigaddset(&blocked_, SIGTERM);
  sigaddset(&blocked_, SIGINT);
  sigaddset(&blocked_, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &blocked_, &old_mask_);
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (initialized) {
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    throw MpiError("MPI is initialized already: one biped::mpi::Session per process");
  }
  int provided = MPI_THREAD_SINGLE;
  const int rc = MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  if (rc != MPI_SUCCESS) {
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    throw MpiError(fmt::format("MPI_Init_thread failed: {}", error_text(rc)));
  }
  try {
    if (provided < MPI_THREAD_FUNNELED)
      throw MpiError(fmt::format("this MPI library gives thread level {}; biped sweep needs MPI_THREAD_FUNNELED "
                                 "(OpenMP threads compute while the main thread talks MPI)",
                                 provided));
    check(MPI_Comm_dup(MPI_COMM_WORLD, &comm_), "MPI_Comm_dup");
    check(MPI_Comm_rank(comm_, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(comm_, &size_), "MPI_Comm_size");
    char name[MPI_MAX_PROCESSOR_NAME];
    int n = 0;
    check(MPI_Get_processor_name(name, &n), "MPI_Get_processor_name");
    host_.assign(name, static_cast<std::size_t>(n));
  } catch (...) {
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
    MPI_Finalize();
    pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
    throw;
  }
}

Session::~Session() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized) {
    if (comm_ != MPI_COMM_NULL) MPI_Comm_free(&comm_);
    MPI_Finalize();
  }
  pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr);
}

std::string Session::where() const { return fmt::format("rank {} on {}", rank_, host_); }

int Session::pending_signal() const {
  const timespec zero{0, 0};
  const int s = sigtimedwait(&blocked_, nullptr, &zero);
  return s > 0 ? s : 0;
}

void Session::release_signals() { pthread_sigmask(SIG_SETMASK, &old_mask_, nullptr); }

bool Session::all(bool ok) const {
  int in = ok ? 1 : 0, out = 0;
  check(MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_LAND, comm_), "MPI_Allreduce");
  return out != 0;
}

int Session::broadcast(int v) const {
  check(MPI_Bcast(&v, 1, MPI_INT, 0, comm_), "MPI_Bcast");
  return v;
}

std::string Session::broadcast(const std::string& s) const {
  std::uint64_t n = s.size();
  check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_), "MPI_Bcast");
  std::string out = rank_ == 0 ? s : std::string(n, '\0');
  if (n > 0) check(MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, comm_), "MPI_Bcast");
  return out;
}

std::vector<int> Session::gather(int v) const {
  std::vector<int> all(rank_ == 0 ? static_cast<std::size_t>(size_) : 0);
  check(MPI_Gather(&v, 1, MPI_INT, all.data(), 1, MPI_INT, 0, comm_), "MPI_Gather");
  return all;
}

}  // namespace biped::mpi
