#include "sweep/journal.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <set>
#include <utility>

namespace biped::sweep {

namespace {

constexpr std::uint32_t kMagic = 0x524A5342u;  // "BSJR" little-endian
constexpr std::uint32_t kHeader = 1, kInvocation = 2, kPoint = 3;
constexpr std::uint32_t kMaxPayload = 16u << 20;

std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[i] = c;
  }
  return t;
}

// ---- encoding ----

void put_u8(std::string& b, std::uint8_t v) { b.push_back(static_cast<char>(v)); }
void put_u32(std::string& b, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) b.push_back(static_cast<char>((v >> (8 * k)) & 0xFFu));
}
void put_u64(std::string& b, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) b.push_back(static_cast<char>((v >> (8 * k)) & 0xFFu));
}
void put_f64(std::string& b, double x) {
  std::uint64_t v = 0;
  std::memcpy(&v, &x, sizeof v);
  put_u64(b, v);
}
void put_str(std::string& b, const std::string& s) {
  put_u32(b, static_cast<std::uint32_t>(s.size()));
  b += s;
}

// ---- decoding (false: the payload is malformed) ----

struct Reader {
  const unsigned char* p;
  std::size_t n, i = 0;
  bool u8(std::uint8_t& v) {
    if (i + 1 > n) return false;
    v = p[i++];
    return true;
  }
  bool u32(std::uint32_t& v) {
    if (i + 4 > n) return false;
    v = 0;
    for (int k = 0; k < 4; ++k) v |= static_cast<std::uint32_t>(p[i + k]) << (8 * k);
    i += 4;
    return true;
  }
  bool u64(std::uint64_t& v) {
    if (i + 8 > n) return false;
    v = 0;
    for (int k = 0; k < 8; ++k) v |= static_cast<std::uint64_t>(p[i + k]) << (8 * k);
    i += 8;
    return true;
  }
  bool f64(double& x) {
    std::uint64_t v = 0;
    if (!u64(v)) return false;
    std::memcpy(&x, &v, sizeof x);
    return true;
  }
  bool str(std::string& s) {
    std::uint32_t len = 0;
    if (!u32(len) || i + len > n) return false;
    s.assign(reinterpret_cast<const char*>(p + i), len);
    i += len;
    return true;
  }
  bool done() const { return i == n; }
};

std::string encode_header(const JournalHeader& h) {
  std::string b;
  put_u32(b, kJournalVersion);
  put_u64(b, h.sweep_hash);
  put_u64(b, h.points);
  put_u32(b, static_cast<std::uint32_t>(h.figure_names.size()));
  for (const auto& f : h.figure_names) put_str(b, f);
  put_str(b, h.created_utc);
  put_str(b, h.git_commit);
  put_str(b, h.program_version);
  return b;
}

bool decode_header(Reader r, JournalHeader& h) {
  std::uint32_t version = 0, k = 0;
  if (!r.u32(version) || version != kJournalVersion) return false;
  if (!r.u64(h.sweep_hash) || !r.u64(h.points) || !r.u32(k) || k > 4096) return false;
  h.figure_names.resize(k);
  for (auto& f : h.figure_names)
    if (!r.str(f)) return false;
  return r.str(h.created_utc) && r.str(h.git_commit) && r.str(h.program_version) && r.done();
}

bool decode_invocation(Reader r, JournalInvocation& v) {
  std::uint8_t resumed = 0;
  if (!r.u32(v.number) || !r.u32(v.threads) || !r.u8(resumed)) return false;
  v.resumed = resumed != 0;
  return r.str(v.started_utc) && r.str(v.command) && r.done();
}

bool decode_point(Reader r, JournalPoint& v) {
  std::uint8_t status = 0;
  std::uint32_t k = 0;
  if (!r.u64(v.index) || !r.u32(v.invocation) || !r.u8(status) || !r.u32(k)) return false;
  const auto s = static_cast<std::int8_t>(status);
  if (s < 0 || s > 2 || k != store::kNumPointFigures) return false;
  v.result.status = static_cast<store::PointStatus>(s);
  for (auto& x : v.result.figures)
    if (!r.f64(x)) return false;
  return r.str(v.result.message) && r.done();
}

std::string errno_text() { return std::strerror(errno); }

// The whole file behind fd, from offset 0.
std::string read_all(int fd, const std::string& path) {
  std::string data;
  char buf[1 << 16];
  off_t off = 0;
  for (;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, off);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw JournalError(fmt::format("cannot read the journal '{}': {}", path, errno_text()));
    }
    if (n == 0) break;
    data.append(buf, static_cast<std::size_t>(n));
    off += n;
  }
  return data;
}

JournalContents parse(const std::string& data, const std::string& path) {
  JournalContents c;
  c.file_bytes = data.size();
  const auto* p = reinterpret_cast<const unsigned char*>(data.data());
  std::size_t i = 0;
  bool have_header = false;
  std::set<std::uint64_t> seen;
  while (i + 12 <= data.size()) {
    Reader head{p + i, 12};
    std::uint32_t magic = 0, type = 0, n = 0;
    head.u32(magic), head.u32(type), head.u32(n);
    if (magic != kMagic || n > kMaxPayload || i + 12 + n + 4 > data.size()) break;
    Reader tail{p + i + 12 + n, 4};
    std::uint32_t crc = 0;
    tail.u32(crc);
    if (crc32(p + i + 4, 8 + n) != crc) break;
    Reader payload{p + i + 12, n};
    bool ok = false;
    if (!have_header) {
      ok = type == kHeader && decode_header(payload, c.header);
      have_header = ok;
      if (!ok) break;
    } else if (type == kInvocation) {
      JournalInvocation v;
      ok = decode_invocation(payload, v);
      if (ok) c.invocations.push_back(std::move(v));
    } else if (type == kPoint) {
      JournalPoint v;
      ok = decode_point(payload, v) && v.index < c.header.points;
      if (ok) {
        if (seen.insert(v.index).second) c.points.push_back(std::move(v));
        else ++c.duplicates;
      }
    }
    if (!ok) break;
    i += 12 + n + 4;
    c.valid_bytes = i;
  }
  if (!have_header)
    throw JournalError(fmt::format("'{}' is not a biped sweep journal (no valid header record)", path));
  return c;
}

}  // namespace

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) {
  static const std::array<std::uint32_t, 256> table = make_crc_table();
  const auto* p = static_cast<const unsigned char*>(data);
  crc = ~crc;
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

JournalContents read_journal(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw JournalError(fmt::format("cannot open the journal '{}': {}", path, errno_text()));
  try {
    const std::string data = read_all(fd, path);
    ::close(fd);
    return parse(data, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
}

Journal::~Journal() { close(); }

Journal::Journal(Journal&& o) noexcept : fd_(std::exchange(o.fd_, -1)), path_(std::move(o.path_)) {}

Journal& Journal::operator=(Journal&& o) noexcept {
  if (this != &o) {
    close();
    fd_ = std::exchange(o.fd_, -1);
    path_ = std::move(o.path_);
  }
  return *this;
}

void Journal::close() {
  if (fd_ >= 0) {
    ::close(fd_);  // releases the flock
    fd_ = -1;
  }
}

namespace {
void lock(int fd, const std::string& path) {
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const bool busy = errno == EWOULDBLOCK;
    const std::string why = errno_text();
    ::close(fd);
    throw JournalError(busy ? fmt::format("'{}' is locked: another biped sweep is writing this output", path)
                            : fmt::format("cannot lock the journal '{}': {}", path, why));
  }
}
}  // namespace

std::string journal_new_path(const std::string& path) { return path + ".new"; }

Journal Journal::create(const std::string& path, const JournalHeader& h) {
  // The journal appears under its name only with its header durable and its lock held: it is
  // written as PATH.new (locked, so two creators cannot share it), then hard-linked to PATH
  // (link() refuses an existing PATH, atomically) and PATH.new unlinked. A kill before the
  // link leaves no journal (PATH.new is reused, truncated, next time); after it, a valid one.
  const std::string tmp = journal_new_path(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw JournalError(fmt::format("cannot create the journal '{}': {}", tmp, errno_text()));
  lock(fd, path);
  Journal j;
  j.fd_ = fd;
  j.path_ = path;
  if (::ftruncate(fd, 0) != 0)
    throw JournalError(fmt::format("cannot create the journal '{}': {}", tmp, errno_text()));
  j.append(kHeader, encode_header(h));
  if (::link(tmp.c_str(), path.c_str()) != 0)
    throw JournalError(fmt::format("cannot create the journal '{}': {}", path, errno_text()));
  ::unlink(tmp.c_str());
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!store::fsync_dir(dir.empty() ? "." : dir.string()))
    throw JournalError(fmt::format("cannot fsync the directory of '{}': {}", path, errno_text()));
  return j;
}

Journal Journal::open_resume(const std::string& path, JournalContents& contents) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) throw JournalError(fmt::format("cannot open the journal '{}': {}", path, errno_text()));
  lock(fd, path);
  Journal j;
  j.fd_ = fd;
  j.path_ = path;
  contents = parse(read_all(fd, path), path);
  if (contents.valid_bytes < contents.file_bytes) {
    // a record cut short by a kill (or damaged): cut it off, so appends follow valid records
    if (::ftruncate(fd, static_cast<off_t>(contents.valid_bytes)) != 0 || ::fdatasync(fd) != 0)
      throw JournalError(fmt::format("cannot cut the damaged tail off the journal '{}': {}", path, errno_text()));
  }
  return j;
}

void Journal::append(std::uint32_t type, const std::string& payload) {
  if (fd_ < 0) throw JournalError("journal: append on a closed journal");
  std::string rec;
  rec.reserve(payload.size() + 16);
  put_u32(rec, kMagic);
  put_u32(rec, type);
  put_u32(rec, static_cast<std::uint32_t>(payload.size()));
  rec += payload;
  put_u32(rec, crc32(rec.data() + 4, rec.size() - 4));
  const off_t end = ::lseek(fd_, 0, SEEK_END);
  if (end < 0) throw JournalError(fmt::format("journal '{}': lseek failed: {}", path_, errno_text()));
  std::size_t done = 0;
  while (done < rec.size()) {
    const ssize_t n = ::pwrite(fd_, rec.data() + done, rec.size() - done, end + static_cast<off_t>(done));
    if (n < 0) {
      if (errno == EINTR) continue;
      throw JournalError(fmt::format("cannot write the journal '{}': {}", path_, errno_text()));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fdatasync(fd_) != 0) throw JournalError(fmt::format("cannot fdatasync the journal '{}': {}", path_, errno_text()));
}

void Journal::append_invocation(const JournalInvocation& v) {
  std::string b;
  put_u32(b, v.number);
  put_u32(b, v.threads);
  put_u8(b, v.resumed ? 1 : 0);
  put_str(b, v.started_utc);
  put_str(b, v.command);
  append(kInvocation, b);
}

std::string encode_point(const JournalPoint& p) {
  std::string b;
  put_u64(b, p.index);
  put_u32(b, p.invocation);
  put_u8(b, static_cast<std::uint8_t>(static_cast<std::int8_t>(p.result.status)));
  put_u32(b, static_cast<std::uint32_t>(p.result.figures.size()));
  for (double x : p.result.figures) put_f64(b, x);
  put_str(b, p.result.message);
  return b;
}

bool decode_point(const std::string& bytes, JournalPoint& p) {
  return decode_point(Reader{reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, p);
}

void Journal::append_point(std::uint64_t index, std::uint32_t invocation, const store::PointResult& r) {
  JournalPoint p;
  p.index = index;
  p.invocation = invocation;
  p.result = r;
  append(kPoint, encode_point(p));
}

}  // namespace biped::sweep
