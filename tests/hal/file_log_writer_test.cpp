// Flight log round trip: records pushed from two producer threads come back from the file in
// per-channel order, none lost while the rings keep up; a full ring counts its drops.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "flight_log_reader.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"

namespace {

using irbl::hal::LogRecord;
using irbl::hal::linux_backend::FileLogWriter;

TEST(FileLogWriter, RoundTripTwoProducers) {
  const std::string path = (std::filesystem::temp_directory_path() / "irbl_log_test.bin").string();
  FileLogWriter w;
  ASSERT_EQ(w.open(path, "header: test build"), "");
  FileLogWriter::Channel* a = w.add_channel();
  FileLogWriter::Channel* b = w.add_channel();
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  w.start();
  constexpr std::uint32_t kEach = 5000;
  auto produce = [](FileLogWriter::Channel* ch, std::uint16_t robot) {
    irbl::test::AllocGuard guard;
    for (std::uint32_t i = 0; i < kEach; ++i) {
      LogRecord r;
      r.stamp_ns = i;
      r.robot = robot;
      r.seq = i;
      r.values[0] = i * 0.5;
      while (!ch->write(r)) std::this_thread::yield();  // test waits; the RT path would drop
    }
    EXPECT_EQ(guard.allocations(), 0u);
  };
  std::thread ta(produce, a, 1), tb(produce, b, 2);
  ta.join();
  tb.join();
  w.stop();
  irbl::app::FlightLog log;
  ASSERT_EQ(irbl::app::read_flight_log(path, log), "");
  EXPECT_EQ(log.header, "header: test build");
  ASSERT_EQ(log.records.size(), 2 * kEach);
  std::uint32_t next[3] = {0, 0, 0};
  for (const LogRecord& r : log.records) {
    ASSERT_TRUE(r.robot == 1 || r.robot == 2);
    EXPECT_EQ(r.seq, next[r.robot]++);
    EXPECT_DOUBLE_EQ(r.values[0], r.seq * 0.5);
  }
  std::filesystem::remove(path);
}

TEST(FileLogWriter, FullRingDropsAndCounts) {
  const std::string path = (std::filesystem::temp_directory_path() / "irbl_log_drop.bin").string();
  FileLogWriter w;
  ASSERT_EQ(w.open(path, ""), "");
  FileLogWriter::Channel* ch = w.add_channel();
  // Writer thread not started: the ring fills at its depth, the rest is dropped and counted.
  std::uint64_t accepted = 0;
  for (int i = 0; i < 1500; ++i) accepted += ch->write(LogRecord{});
  EXPECT_EQ(accepted, FileLogWriter::kRingDepth);
  EXPECT_EQ(ch->dropped(), 1500 - FileLogWriter::kRingDepth);
  w.stop();
  EXPECT_EQ(w.written(), FileLogWriter::kRingDepth);
  std::filesystem::remove(path);
}

TEST(FlightLogReader, RejectsForeignAndTruncatedFiles) {
  const std::string path = (std::filesystem::temp_directory_path() / "irbl_log_bad.bin").string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fputs("not a log at all", f);
  std::fclose(f);
  irbl::app::FlightLog log;
  EXPECT_NE(irbl::app::read_flight_log(path, log).find("bad magic"), std::string::npos);
  EXPECT_NE(irbl::app::read_flight_log(path + ".missing", log).find("cannot open"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(FlightLogReader, ParsesBytesAndFlagsAPartialLastRecord) {
  // The layout FileLogWriter writes, built by hand: magic, header length, header, record size.
  std::vector<std::uint8_t> b = {'I', 'R', 'B', 'L', 'L', 'O', 'G', '1'};
  auto put = [&b](const void* p, std::size_t n) {
    const auto* c = static_cast<const std::uint8_t*>(p);
    b.insert(b.end(), c, c + n);
  };
  const std::string header = "hdr";
  const auto hlen = static_cast<std::uint32_t>(header.size());
  const auto rsize = static_cast<std::uint32_t>(sizeof(LogRecord));
  put(&hlen, 4);
  put(header.data(), header.size());
  put(&rsize, 4);
  LogRecord r;
  r.stamp_ns = 42;
  r.values[11] = 1.5;
  put(&r, sizeof r);
  put(&r, 10);  // the file ends inside the second record
  irbl::app::FlightLog log;
  ASSERT_EQ(irbl::app::parse_flight_log(b, log), "");
  EXPECT_EQ(log.header, "hdr");
  ASSERT_EQ(log.records.size(), 1u);
  EXPECT_EQ(log.records[0].stamp_ns, 42);
  EXPECT_EQ(log.records[0].values[11], 1.5);
  EXPECT_TRUE(log.truncated);
  // A refusal leaves `out` alone; a header cut short is named.
  b.resize(14);
  EXPECT_EQ(irbl::app::parse_flight_log(b, log), "truncated header");
  EXPECT_EQ(log.records.size(), 1u);
}

}  // namespace
