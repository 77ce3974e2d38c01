// Flight log reader on files built here byte by byte (the layout of flight_log_format.hpp, CRCs
// from irbl::crc32, itself checked against zlib): every whole good record comes back, a torn
// tail, a damaged record and a sequence gap are each named, and what is not a format-2 log is
// refused with its typed error.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "flight_log_reader.hpp"
#include "irbl/support/crc32.hpp"

namespace {

using irbl::app::FlightLog;
using irbl::app::FlightLogError;
using irbl::app::parse_flight_log;
using Bytes = std::vector<std::uint8_t>;

constexpr std::size_t kFrame = 128;

void put(Bytes& b, const void* p, std::size_t n) {
  const auto* c = static_cast<const std::uint8_t*>(p);
  b.insert(b.end(), c, c + n);
}
void put_u32(Bytes& b, std::uint32_t v) { put(b, &v, sizeof v); }

Bytes header(const std::string& text, std::uint32_t frame_size = kFrame, const char* magic = "IRBLLOG2") {
  Bytes b;
  put(b, magic, 8);
  put_u32(b, static_cast<std::uint32_t>(text.size()));
  put(b, text.data(), text.size());
  put_u32(b, frame_size);
  put_u32(b, irbl::crc32(b.data(), b.size()));
  return b;
}

// A record whose every field says which one it is.
irbl::hal::LogRecord record(std::uint32_t i) {
  irbl::hal::LogRecord r;
  r.stamp_ns = 1'000'000 * static_cast<std::int64_t>(i) + 7;
  r.kind = static_cast<std::uint16_t>(1 + i % 4);
  r.robot = 3;
  r.seq = 1000 + i;
  for (int k = 0; k < 12; ++k) r.values[k] = i + 0.25 * k;
  return r;
}

// sync "IRBF" | CRC-32 of bytes 8..127 | u64 seq | record.
Bytes frame(std::uint64_t seq, const irbl::hal::LogRecord& r) {
  Bytes f;
  put(f, "IRBF", 4);
  put_u32(f, 0);
  put(f, &seq, sizeof seq);
  put(f, &r, sizeof r);
  EXPECT_EQ(f.size(), kFrame);
  const std::uint32_t crc = irbl::crc32(f.data() + 8, kFrame - 8);
  std::memcpy(f.data() + 4, &crc, 4);
  return f;
}

Bytes log_with(const std::vector<std::uint64_t>& seqs, const std::string& text = "test build") {
  Bytes b = header(text);
  for (std::uint64_t s : seqs) {
    const Bytes f = frame(s, record(static_cast<std::uint32_t>(s)));
    b.insert(b.end(), f.begin(), f.end());
  }
  return b;
}

std::vector<std::uint64_t> iota(std::uint64_t n) {
  std::vector<std::uint64_t> v;
  for (std::uint64_t i = 0; i < n; ++i) v.push_back(i);
  return v;
}

void expect_record(const irbl::app::FlightLogEntry& e, std::uint64_t seq) {
  EXPECT_EQ(e.seq, seq);
  const irbl::hal::LogRecord want = record(static_cast<std::uint32_t>(seq));
  EXPECT_EQ(std::memcmp(&e.record, &want, sizeof want), 0) << "record of seq " << seq;
}

TEST(FlightLogReader, IntactLogReadsEveryRecord) {
  FlightLog log;
  ASSERT_TRUE(parse_flight_log(log_with(iota(20)), log).ok());
  EXPECT_EQ(log.header, "test build");
  ASSERT_EQ(log.records.size(), 20u);
  for (std::uint64_t i = 0; i < 20; ++i) expect_record(log.records[i], i);
  EXPECT_TRUE(log.damage.clean());
  EXPECT_EQ(log.last_seq(), 19u);
  // Header only: a log without records, intact.
  ASSERT_TRUE(parse_flight_log(header("h"), log).ok());
  EXPECT_TRUE(log.records.empty());
  EXPECT_FALSE(log.last_seq().has_value());
  EXPECT_TRUE(log.damage.clean());
}

TEST(FlightLogReader, TornTailAtEveryByteOffsetOfTheLastRecord) {
  const Bytes whole = log_with(iota(6));
  for (std::size_t keep = 0; keep <= kFrame; ++keep) {
    const Bytes cut(whole.begin(), whole.end() - static_cast<std::ptrdiff_t>(kFrame - keep));
    FlightLog log;
    ASSERT_TRUE(parse_flight_log(cut, log).ok()) << keep;
    const std::size_t n = keep == kFrame ? 6 : 5;
    ASSERT_EQ(log.records.size(), n) << keep;
    for (std::size_t i = 0; i < n; ++i) expect_record(log.records[i], i);
    EXPECT_EQ(log.damage.torn_tail_bytes, keep == kFrame ? 0u : keep) << keep;
    EXPECT_EQ(log.last_seq(), n - 1) << keep;
    EXPECT_EQ(log.damage.corrupt_spans, 0u) << keep;
    EXPECT_EQ(log.damage.skipped_bytes, 0u) << keep;
    EXPECT_TRUE(log.damage.gaps.empty()) << keep;
  }
}

TEST(FlightLogReader, TruncatedHeaderAtEveryLength) {
  const Bytes whole = log_with(iota(2), "irbl-flight 0.1.0 (test)");
  const std::size_t head = header("irbl-flight 0.1.0 (test)").size();
  FlightLog log;
  log.header = "untouched";
  for (std::size_t len = 0; len < head; ++len) {
    const Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(len));
    const irbl::app::FlightLogStatus st = parse_flight_log(cut, log);
    EXPECT_EQ(st.error, FlightLogError::kTruncatedHeader) << len << ": " << st.message;
    EXPECT_NE(st.message.find("truncated header"), std::string::npos) << len;
  }
  EXPECT_EQ(log.header, "untouched");  // a refusal leaves the output alone
  const Bytes at_head(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(head));
  EXPECT_TRUE(parse_flight_log(at_head, log).ok());
}

TEST(FlightLogReader, WrongRecordSizeIsRefused) {
  for (std::uint32_t size : {112u, 127u, 129u, 256u, 0u}) {
    Bytes b = header("x", size);
    const Bytes f = frame(0, record(0));
    b.insert(b.end(), f.begin(), f.end());
    FlightLog log;
    const irbl::app::FlightLogStatus st = parse_flight_log(b, log);
    EXPECT_EQ(st.error, FlightLogError::kFrameSizeMismatch) << size;
    EXPECT_NE(st.message.find("record size " + std::to_string(size)), std::string::npos) << st.message;
  }
}

TEST(FlightLogReader, OldForeignAndDamagedHeadersAreRefused) {
  FlightLog log;
  // Format 1 (stdio records without CRC or sequence numbers): named, not misread.
  Bytes v1 = {'I', 'R', 'B', 'L', 'L', 'O', 'G', '1', 3, 0, 0, 0, 'a', 'b', 'c', 112, 0, 0, 0};
  v1.resize(v1.size() + 112);
  irbl::app::FlightLogStatus st = parse_flight_log(v1, log);
  EXPECT_EQ(st.error, FlightLogError::kUnsupportedFormat);
  EXPECT_NE(st.message.find("format 1"), std::string::npos) << st.message;
  const std::string foreign = "not a log at all, just some text";
  st = parse_flight_log(Bytes(foreign.begin(), foreign.end()), log);
  EXPECT_EQ(st.error, FlightLogError::kBadMagic);
  EXPECT_EQ(parse_flight_log(Bytes{'I', 'R', 'B', 'L', 'L', 'O', 'G', 'x', 0, 0, 0, 0}, log).error,
            FlightLogError::kBadMagic);
  Bytes flipped = log_with(iota(3));
  flipped[13] ^= 0x01;  // inside the header text
  EXPECT_EQ(parse_flight_log(flipped, log).error, FlightLogError::kBadHeaderCrc);
  Bytes huge;
  put(huge, "IRBLLOG2", 8);
  put_u32(huge, (1u << 20) + 1);
  EXPECT_EQ(parse_flight_log(huge, log).error, FlightLogError::kBadHeaderLength);

  const std::string path = (std::filesystem::temp_directory_path() / "irbl_log_reader_foreign.bin").string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs(foreign.c_str(), f);
  std::fclose(f);
  st = irbl::app::read_flight_log(path, log);
  EXPECT_EQ(st.error, FlightLogError::kBadMagic);
  EXPECT_NE(st.message.find(path), std::string::npos);
  EXPECT_EQ(irbl::app::read_flight_log(path + ".missing", log).error, FlightLogError::kCannotOpen);
  std::filesystem::remove(path);
}

TEST(FlightLogReader, FlippedBitIsCaughtAndTheRecordsAfterItStillRead) {
  const Bytes clean = log_with(iota(8));
  const std::size_t third = header("test build").size() + 3 * kFrame;
  for (std::size_t bit = 0; bit < kFrame * 8; ++bit) {
    Bytes b = clean;
    b[third + bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    FlightLog log;
    ASSERT_TRUE(parse_flight_log(b, log).ok());
    ASSERT_EQ(log.records.size(), 7u) << "bit " << bit;
    for (std::size_t i = 0; i < 7; ++i) expect_record(log.records[i], i < 3 ? i : i + 1);
    EXPECT_EQ(log.damage.corrupt_spans, 1u) << bit;
    EXPECT_EQ(log.damage.corrupt_frames, 1u) << bit;
    EXPECT_EQ(log.damage.skipped_bytes, kFrame) << bit;
    ASSERT_EQ(log.damage.gaps.size(), 1u) << bit;
    EXPECT_EQ(log.damage.gaps[0].first, 3u);
    EXPECT_EQ(log.damage.gaps[0].count, 1u);
    EXPECT_EQ(log.damage.missing_frames, 1u);
    EXPECT_EQ(log.damage.torn_tail_bytes, 0u);
  }
}

TEST(FlightLogReader, SequenceGapsAreReported) {
  FlightLog log;
  ASSERT_TRUE(parse_flight_log(log_with({0, 1, 2, 5, 6, 9}), log).ok());
  EXPECT_EQ(log.records.size(), 6u);
  ASSERT_EQ(log.damage.gaps.size(), 2u);
  EXPECT_EQ(log.damage.gaps[0].first, 3u);
  EXPECT_EQ(log.damage.gaps[0].count, 2u);
  EXPECT_EQ(log.damage.gaps[1].first, 7u);
  EXPECT_EQ(log.damage.gaps[1].count, 2u);
  EXPECT_EQ(log.damage.missing_frames, 4u);
  EXPECT_EQ(log.damage.corrupt_spans, 0u);  // the frames themselves are intact
  EXPECT_EQ(log.last_seq(), 9u);
  // Lost first frames, and a sequence number that goes back.
  ASSERT_TRUE(parse_flight_log(log_with({3, 4, 2, 5}), log).ok());
  ASSERT_EQ(log.damage.gaps.size(), 2u);
  EXPECT_EQ(log.damage.gaps[0].first, 0u);
  EXPECT_EQ(log.damage.gaps[0].count, 3u);
  EXPECT_EQ(log.damage.gaps[1].first, 3u);  // after the 2, 5 skips 3 and 4
  EXPECT_EQ(log.damage.out_of_order, 1u);
  EXPECT_FALSE(log.damage.clean());
}

TEST(FlightLogReader, ResynchronisesAfterInsertedOrMissingBytes) {
  const Bytes clean = log_with(iota(8));
  const std::size_t third = header("test build").size() + 3 * kFrame;
  // Five stray bytes between frames 2 and 3: every record still reads.
  Bytes ins = clean;
  ins.insert(ins.begin() + static_cast<std::ptrdiff_t>(third), {'I', 'R', 'B', 'F', 0});
  FlightLog log;
  ASSERT_TRUE(parse_flight_log(ins, log).ok());
  ASSERT_EQ(log.records.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) expect_record(log.records[i], i);
  EXPECT_EQ(log.damage.skipped_bytes, 5u);
  EXPECT_EQ(log.damage.corrupt_frames, 1u);
  EXPECT_TRUE(log.damage.gaps.empty());
  // Ten bytes cut out of frame 3: that record is lost, the others read.
  Bytes del = clean;
  del.erase(del.begin() + static_cast<std::ptrdiff_t>(third + 40), del.begin() + static_cast<std::ptrdiff_t>(third + 50));
  ASSERT_TRUE(parse_flight_log(del, log).ok());
  ASSERT_EQ(log.records.size(), 7u);
  EXPECT_EQ(log.damage.skipped_bytes, kFrame - 10);
  ASSERT_EQ(log.damage.gaps.size(), 1u);
  EXPECT_EQ(log.damage.gaps[0].first, 3u);
  // A damaged frame then a torn one at the end: one corrupt record, the rest is the torn tail.
  Bytes end = clean;
  end[end.size() - kFrame + 20] ^= 0x10;
  const Bytes extra = frame(8, record(8));
  end.insert(end.end(), extra.begin(), extra.begin() + 60);
  ASSERT_TRUE(parse_flight_log(end, log).ok());
  EXPECT_EQ(log.records.size(), 7u);
  EXPECT_EQ(log.damage.corrupt_frames, 1u);
  EXPECT_EQ(log.damage.skipped_bytes, kFrame);
  EXPECT_EQ(log.damage.torn_tail_bytes, 60u);
  EXPECT_EQ(log.last_seq(), 6u);
}

TEST(FlightLogReader, NoiseAfterTheHeaderIsAccountedFor) {
  std::mt19937 rng(5);
  for (int round = 0; round < 50; ++round) {
    Bytes b = log_with(iota(4));
    const std::size_t head = b.size();
    const std::size_t n = rng() % 5000;
    for (std::size_t i = 0; i < n; ++i) b.push_back(static_cast<std::uint8_t>(rng() % 4 == 0 ? "IRBF"[i % 4] : rng()));
    FlightLog log;
    ASSERT_TRUE(parse_flight_log(b, log).ok());
    ASSERT_GE(log.records.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) expect_record(log.records[i], i);
    EXPECT_EQ(log.records.size() * kFrame + log.damage.skipped_bytes + log.damage.torn_tail_bytes,
              b.size() - head + 4 * kFrame);
  }
}

}  // namespace

// The CSV of one kind: only that kind's records, its field names from the record-kind table as
// columns (the oracle is the layout the flight tasks write: motors = 8 throttles, count, mode).
TEST(FlightLogCsv, OneKindHasTheTableFieldNamesAsColumns) {
  FlightLog log;
  ASSERT_TRUE(parse_flight_log(log_with(iota(8)), log).ok());  // kinds 1, 2, 3, 4, 1, 2, 3, 4
  const irbl::app::LogKindInfo* motors = irbl::app::find_log_kind(std::string_view("motors"));
  ASSERT_NE(motors, nullptr);
  EXPECT_EQ(motors->kind, irbl::app::LogKind::kMotors);
  EXPECT_EQ(irbl::app::find_log_kind(std::uint16_t{4}), motors);
  EXPECT_EQ(irbl::app::find_log_kind(std::uint16_t{99}), nullptr);
  EXPECT_EQ(irbl::app::find_log_kind(std::string_view("no such kind")), nullptr);
  static_assert(irbl::app::log_field(irbl::app::LogKind::kMotors, "mode") == 9);
  static_assert(irbl::app::log_field(irbl::app::LogKind::kCell, "beta") == 8);

  char* buf = nullptr;
  std::size_t len = 0;
  std::FILE* f = open_memstream(&buf, &len);
  ASSERT_NE(f, nullptr);
  irbl::app::write_flight_log_csv(log, f, motors);
  std::fclose(f);
  const std::string csv(buf, len);
  std::free(buf);
  // Records 3 and 7 are the motors ones; values[k] = i + 0.25 k (record() above).
  EXPECT_EQ(csv,
            "log_seq,stamp_ns,robot,seq,throttle0,throttle1,throttle2,throttle3,throttle4,throttle5,throttle6,"
            "throttle7,motor_count,mode\n"
            "3,3000007,3,1003,3,3.25,3.5,3.75,4,4.25,4.5,4.75,5,5.25\n"
            "7,7000007,3,1007,7,7.25,7.5,7.75,8,8.25,8.5,8.75,9,9.25\n");
}
