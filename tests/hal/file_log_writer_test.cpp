// Flight log round trip: records pushed from two producer threads come back from the file in
// per-channel order, none lost while the rings keep up, the writer's sequence numbers consecutive;
// a full ring counts its drops; drained records are in the file while the writer still runs.
#include <gtest/gtest.h>

#include <chrono>
#include <algorithm>
#include <filesystem>
#include <thread>
#include <vector>

#include "alloc_guard.hpp"
#include "flight_log_reader.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"

namespace {

using irbl::hal::LogRecord;
using irbl::hal::linux_backend::FileLogWriter;

std::string temp_path(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

TEST(FileLogWriter, RoundTripTwoProducers) {
  const std::string path = temp_path("irbl_log_test.bin");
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
  EXPECT_EQ(w.written(), 2 * kEach);
  EXPECT_EQ(w.disk_dropped(), 0u);
  EXPECT_EQ(w.write_errors(), 0u);
  irbl::app::FlightLog log;
  ASSERT_TRUE(irbl::app::read_flight_log(path, log).ok());
  EXPECT_EQ(log.header, "header: test build");
  ASSERT_EQ(log.records.size(), 2 * kEach);
  EXPECT_TRUE(log.damage.clean());
  std::uint32_t next[3] = {0, 0, 0};
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const LogRecord& r = log.records[i].record;
    EXPECT_EQ(log.records[i].seq, i);
    ASSERT_TRUE(r.robot == 1 || r.robot == 2);
    EXPECT_EQ(r.seq, next[r.robot]++);
    EXPECT_DOUBLE_EQ(r.values[0], r.seq * 0.5);
  }
  // Exactly the header and whole frames: no stdio buffer, no partial frame left at close.
  EXPECT_EQ(std::filesystem::file_size(path),
            irbl::hal::encode_flight_log_header("header: test build").size() + 2 * kEach * sizeof(irbl::hal::LogFrame));
  std::filesystem::remove(path);
}

TEST(FileLogWriter, FullRingDropsAndCounts) {
  const std::string path = temp_path("irbl_log_drop.bin");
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

TEST(FileLogWriter, DrainedRecordsAreInTheFileWithin100ms) {
  // What another process reads while the writer runs is what a kill -9 would leave: each record
  // must be there within 100 ms of its push (20 ms drain period).
  const std::string path = temp_path("irbl_log_live.bin");
  FileLogWriter w;
  ASSERT_EQ(w.open(path, "live"), "");
  FileLogWriter::Channel* ch = w.add_channel();
  w.start();
  using Clock = std::chrono::steady_clock;
  double worst_ms = 0;
  for (std::uint32_t i = 0; i < 20; ++i) {
    LogRecord r;
    r.seq = i;
    ASSERT_TRUE(ch->write(r));
    const Clock::time_point pushed = Clock::now();
    irbl::app::FlightLog log;
    while (!(irbl::app::read_flight_log(path, log).ok() && log.records.size() == i + 1) &&
           Clock::now() - pushed < std::chrono::seconds(2)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(log.records.size(), i + 1);
    EXPECT_EQ(log.records.back().record.seq, i);
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - pushed).count());
  }
  w.stop();
  std::printf("worst push-to-file latency %.1f ms\n", worst_ms);
  EXPECT_LT(worst_ms, 100.0);
  std::filesystem::remove(path);
}

}  // namespace
