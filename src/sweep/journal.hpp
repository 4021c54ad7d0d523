#pragma once
// The sweep's journal, OUT.h5.journal: an append-only file of checksummed records, the
// source of truth for which points are done (the whole crash-safety scheme is described in
// store/sweep_file.hpp).
//
// Record (all integers little-endian):
//   u32 magic 0x524A5342 ("BSJR")   u32 type   u32 n (payload bytes)   payload   u32 CRC-32
// The CRC-32 (IEEE 802.3, reflected 0xEDB88320) covers type, n and the payload. Strings in a
// payload are u32 length + UTF-8 bytes; doubles are their IEEE 754 bits as u64 (so a result
// reads back bit for bit).
//   type 1 header (the first record, once):  u32 version (1), u64 sweep hash, u64 points,
//          u32 k, k × string figure names (store::point_figures() order), string created_utc,
//          string git_commit, string program_version
//   type 2 invocation (one per `biped sweep` that appends): u32 number, u32 threads,
//          u8 resumed, string started_utc, string command
//   type 3 point (one per finished point): u64 index, u32 invocation, i8 status, u32 k,
//          k × f64 figures, string message
// Each record is written with one write() and made durable with fdatasync() before
// append_* returns. Reading stops at the first record that is short, has a bad magic, an
// implausible length, a bad CRC or an unparsable payload: everything before it is valid,
// everything from it on is dropped (a kill can only cut the last record short). A point
// index recorded twice keeps its first record (never written so: the runner journals only
// points it had no record of).
//
// While a sweep appends, it holds an exclusive flock() on the journal; a second process
// opening it for appending is refused, so two sweeps never write one output.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "store/sweep_file.hpp"

namespace biped::sweep {

class JournalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::uint32_t kJournalVersion = 1;

struct JournalHeader {
  std::uint64_t sweep_hash = 0;
  std::uint64_t points = 0;
  std::vector<std::string> figure_names;  // store::point_figures() names when written
  std::string created_utc, git_commit, program_version;
};

struct JournalInvocation {
  std::uint32_t number = 0;
  std::uint32_t threads = 1;
  bool resumed = false;
  std::string started_utc, command;
};

struct JournalPoint {
  std::uint64_t index = 0;
  std::uint32_t invocation = 0;
  store::PointResult result;
};

struct JournalContents {
  JournalHeader header;
  std::vector<JournalInvocation> invocations;
  std::vector<JournalPoint> points;  // in the order written, the first record of each index
  std::size_t duplicates = 0;        // point records of an index already recorded (ignored)
  std::uint64_t valid_bytes = 0;     // end of the last valid record
  std::uint64_t file_bytes = 0;      // size of the file; more than valid_bytes: a tail dropped
};

// Where Journal::create writes the header before linking the journal into place (PATH.new).
std::string journal_new_path(const std::string& path);

// CRC-32 (IEEE), continuing from crc (start with 0).
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

// A point record's payload (type 3 above) and back: the bytes an MPI worker sends rank 0 for a
// finished point (mpi/sweep_mpi.hpp), so that the result journaled there is the worker's bit
// for bit. decode: false when the bytes are not one well-formed point payload.
std::string encode_point(const JournalPoint& p);
bool decode_point(const std::string& bytes, JournalPoint& p);

// Reads a journal. Throws JournalError when it cannot be read or does not start with a valid
// header record.
JournalContents read_journal(const std::string& path);

// An open journal, locked, appending. Move-only; closing releases the lock.
class Journal {
 public:
  Journal() = default;
  ~Journal();
  Journal(Journal&& o) noexcept;
  Journal& operator=(Journal&& o) noexcept;
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // A new journal at path (refused if it exists) holding the header record; it appears under
  // its name complete (written as journal_new_path(path), then linked), so a kill never
  // leaves a journal without a header.
  static Journal create(const std::string& path, const JournalHeader& h);
  // An existing journal: locked, read into `contents`, cut back to its valid records.
  static Journal open_resume(const std::string& path, JournalContents& contents);

  void append_invocation(const JournalInvocation& inv);
  void append_point(std::uint64_t index, std::uint32_t invocation, const store::PointResult& r);
  void close();
  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }

 private:
  void append(std::uint32_t type, const std::string& payload);
  int fd_ = -1;
  std::string path_;
};

}  // namespace biped::sweep
