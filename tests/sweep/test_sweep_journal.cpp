// The sweep journal (sweep/journal.hpp): results read back bit for bit, a record cut short
// or damaged anywhere is dropped with everything after it, resuming cuts the damage off
// before appending, and a second writer is locked out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "sweep/journal.hpp"
#include "../common/temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using biped::store::PointResult;
using biped::store::PointStatus;
using biped::sweep::Journal;
using biped::sweep::JournalContents;
using biped::sweep::JournalError;
using biped::sweep::JournalHeader;
using biped::sweep::read_journal;

using biped::testing::TempDir;

JournalHeader header() {
  JournalHeader h;
  h.sweep_hash = 0x0123456789abcdefull;
  h.points = 10;
  for (const auto& f : biped::store::point_figures()) h.figure_names.emplace_back(f.name);
  h.created_utc = "2024-01-01T00:00:00Z";
  h.git_commit = "abc";
  h.program_version = "0.1.0";
  return h;
}

PointResult result(int k) {
  PointResult r;
  r.status = static_cast<PointStatus>(k % 3);
  r.message = k % 3 ? "fell at t = " + std::to_string(k) : "";
  for (std::size_t i = 0; i < r.figures.size(); ++i) r.figures[i] = 1.0 / (3.0 + k + static_cast<double>(i));
  r.figures[0] = -0.0;
  r.figures[1] = std::numeric_limits<double>::denorm_min();
  r.figures[2] = std::numeric_limits<double>::quiet_NaN();
  return r;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same(const PointResult& a, const PointResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  for (std::size_t i = 0; i < a.figures.size(); ++i) EXPECT_TRUE(same_bits(a.figures[i], b.figures[i])) << i;
}

std::string slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const std::string& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << data;
}

// A journal with an invocation and points 3, 7, 1.
std::string make(const TempDir& d) {
  const std::string p = d.file("a.h5.journal");
  Journal j = Journal::create(p, header());
  biped::sweep::JournalInvocation inv;
  inv.number = 0;
  inv.threads = 2;
  inv.started_utc = "2024-01-01T00:00:01Z";
  inv.command = "biped sweep x.yaml";
  j.append_invocation(inv);
  for (int k : {3, 7, 1}) j.append_point(static_cast<std::uint64_t>(k), 0, result(k));
  return p;
}

TEST(SweepJournal, ReadsBackBitForBit) {
  TempDir d;
  const std::string p = make(d);
  const JournalContents c = read_journal(p);
  EXPECT_EQ(c.header.sweep_hash, header().sweep_hash);
  EXPECT_EQ(c.header.points, 10u);
  EXPECT_EQ(c.header.figure_names, header().figure_names);
  ASSERT_EQ(c.invocations.size(), 1u);
  EXPECT_EQ(c.invocations[0].threads, 2u);
  EXPECT_EQ(c.invocations[0].command, "biped sweep x.yaml");
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0].index, 3u);
  EXPECT_EQ(c.points[1].index, 7u);
  EXPECT_EQ(c.points[2].index, 1u);
  for (const auto& pt : c.points) expect_same(pt.result, result(static_cast<int>(pt.index)));
  EXPECT_EQ(c.valid_bytes, c.file_bytes);
}

TEST(SweepJournal, ARecordCutShortAnywhereIsDropped) {
  TempDir d;
  const std::string p = make(d);
  const std::string full = slurp(p);
  const JournalContents whole = read_journal(p);
  // the start of the last record: the valid length of the journal without it
  const std::string cut_path = d.file("cut.journal");
  std::uint64_t last_start = 0;
  {
    spit(cut_path, full.substr(0, full.size() - 1));
    last_start = read_journal(cut_path).valid_bytes;
  }
  ASSERT_LT(last_start, whole.valid_bytes);
  for (std::size_t n = last_start; n < full.size(); ++n) {
    spit(cut_path, full.substr(0, n));
    const JournalContents c = read_journal(cut_path);
    EXPECT_EQ(c.points.size(), 2u) << n;
    EXPECT_EQ(c.valid_bytes, last_start) << n;
    EXPECT_EQ(c.file_bytes, n);
  }
}

TEST(SweepJournal, DamageStopsReadingThere) {
  TempDir d;
  const std::string p = make(d);
  std::string data = slurp(p);
  // flip one byte of the second point record's payload: it and the third are dropped
  spit(p, data.substr(0, data.size() - 1));
  const std::uint64_t third = read_journal(p).valid_bytes;
  spit(p, data);
  data[third - 20] ^= 0x10;
  spit(p, data);
  const JournalContents c = read_journal(p);
  EXPECT_EQ(c.points.size(), 1u);
  EXPECT_LT(c.valid_bytes, c.file_bytes);
  // a file that is not a journal
  spit(p, "not a journal at all");
  EXPECT_THROW(read_journal(p), JournalError);
  EXPECT_THROW(read_journal(d.file("missing")), JournalError);
}

TEST(SweepJournal, ResumeCutsTheDamagedTailAndAppendsAfterTheValidRecords) {
  TempDir d;
  const std::string p = make(d);
  const std::string data = slurp(p);
  spit(p, data + std::string("\x42\x53\x4a\x52\x03\x00", 6));  // the start of a record, cut short
  {
    JournalContents c;
    Journal j = Journal::open_resume(p, c);
    EXPECT_EQ(c.points.size(), 3u);
    EXPECT_EQ(c.valid_bytes, data.size());
    EXPECT_EQ(fs::file_size(p), data.size());
    j.append_point(9, 1, result(9));
  }
  const JournalContents c = read_journal(p);
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[3].index, 9u);
  EXPECT_EQ(c.points[3].invocation, 1u);
  expect_same(c.points[3].result, result(9));
  EXPECT_EQ(c.valid_bytes, c.file_bytes);
}

TEST(SweepJournal, ASecondWriterIsLockedOut) {
  TempDir d;
  const std::string p = make(d);
  JournalContents c;
  Journal first = Journal::open_resume(p, c);
  JournalContents c2;
  EXPECT_THROW(Journal::open_resume(p, c2), JournalError);
  first.close();
  EXPECT_NO_THROW(Journal::open_resume(p, c2));
  // create refuses an existing journal
  EXPECT_THROW(Journal::create(p, header()), JournalError);
}

// The point payload an MPI worker sends rank 0 (sweep::encode_point) reads back bit for bit,
// and a payload cut short or with bytes to spare is refused.
TEST(SweepJournal, PointPayloadRoundTrip) {
  for (int k : {0, 1, 2}) {
    biped::sweep::JournalPoint a;
    a.index = 1000u + static_cast<std::uint64_t>(k);
    a.invocation = 3;
    a.result = result(k);
    const std::string b = biped::sweep::encode_point(a);
    biped::sweep::JournalPoint c;
    ASSERT_TRUE(biped::sweep::decode_point(b, c)) << k;
    EXPECT_EQ(c.index, a.index);
    EXPECT_EQ(c.invocation, 3u);
    expect_same(c.result, a.result);
    biped::sweep::JournalPoint x;
    EXPECT_FALSE(biped::sweep::decode_point(b.substr(0, b.size() - 1), x));
    EXPECT_FALSE(biped::sweep::decode_point(b + "x", x));
    EXPECT_FALSE(biped::sweep::decode_point("", x));
  }
}

TEST(SweepJournal, Crc32KnownValue) {
  // the check value of CRC-32/ISO-HDLC
  EXPECT_EQ(biped::sweep::crc32("123456789", 9), 0xCBF43926u);
}

}  // namespace
