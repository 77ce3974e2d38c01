// A full or stuck disk under the flight log: failed writes drop their records with a counter and
// leave the file a dense run of good frames (the gap in the writer's sequence numbers says how
// many), writing resumes when space returns, and producers never wait for the disk. The disk is
// a pwrite stand-in switched by the test; opening a log on /dev/full fails with its error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <thread>

#include "flight_log_reader.hpp"
#include "irbl/hal/linux/file_log_writer.hpp"

namespace {

using irbl::hal::LogRecord;
using irbl::hal::linux_backend::FileLogWriter;
using irbl::hal::linux_backend::FileLogWriterOptions;

enum class Disk { kOk, kFull, kPartialThenFull, kStuck };
std::atomic<Disk> g_disk{Disk::kOk};
std::atomic<int> g_stuck_calls{0};

ssize_t test_disk(int fd, const void* buf, std::size_t n, off_t off) {
  switch (g_disk.load()) {
    case Disk::kOk: return ::pwrite(fd, buf, n, off);
    case Disk::kPartialThenFull:  // one frame and part of the next fit, then the disk is full
      g_disk.store(Disk::kFull);
      return ::pwrite(fd, buf, std::min<std::size_t>(n, 200), off);
    case Disk::kFull: errno = ENOSPC; return -1;
    case Disk::kStuck:
      g_stuck_calls.fetch_add(1);
      while (g_disk.load() == Disk::kStuck) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return test_disk(fd, buf, n, off);
  }
  return -1;
}

FileLogWriterOptions test_options() {
  FileLogWriterOptions o;
  o.write_at = &test_disk;
  return o;
}

std::string temp_path(const char* name) { return (std::filesystem::temp_directory_path() / name).string(); }

void push(FileLogWriter::Channel* ch, std::uint32_t from, std::uint32_t n) {
  for (std::uint32_t i = from; i < from + n; ++i) {
    LogRecord r;
    r.seq = i;
    r.stamp_ns = i;
    ASSERT_TRUE(ch->write(r)) << i;
  }
}

// Waits (bounded) until the writer has dealt with `n` records, written or dropped.
void settle(const FileLogWriter& w, std::uint64_t n) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (w.written() + w.disk_dropped() < n && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_EQ(w.written() + w.disk_dropped(), n);
}

TEST(FileLogWriterFullDisk, FailedWritesDropCountAndWritingResumes) {
  const std::string path = temp_path("irbl_log_full.bin");
  g_disk.store(Disk::kOk);
  FileLogWriter w(test_options());
  ASSERT_EQ(w.open(path, "full disk"), "");
  FileLogWriter::Channel* ch = w.add_channel();
  w.start();
  push(ch, 0, 100);
  settle(w, 100);
  g_disk.store(Disk::kPartialThenFull);
  push(ch, 100, 200);
  settle(w, 300);
  EXPECT_EQ(w.written(), 101u);  // the one whole frame that fitted
  EXPECT_EQ(w.disk_dropped(), 199u);
  EXPECT_GE(w.write_errors(), 1u);
  EXPECT_EQ(w.last_write_errno(), ENOSPC);
  g_disk.store(Disk::kOk);
  push(ch, 300, 100);
  w.stop();
  EXPECT_EQ(w.written(), 201u);
  EXPECT_EQ(w.disk_dropped(), 199u);
  EXPECT_EQ(w.dropped(), 0u);  // no ring ever filled: the producer never felt the disk

  irbl::app::FlightLog log;
  ASSERT_TRUE(irbl::app::read_flight_log(path, log).ok());
  ASSERT_EQ(log.records.size(), 201u);
  for (std::size_t i = 0; i < log.records.size(); ++i) {
    const std::uint32_t want = i <= 100 ? static_cast<std::uint32_t>(i) : static_cast<std::uint32_t>(i + 199);
    EXPECT_EQ(log.records[i].record.seq, want);
    EXPECT_EQ(log.records[i].seq, want);  // the dropped frames' sequence numbers were used
  }
  // The partial frame was overwritten by the next batch: no damage, only the gap.
  EXPECT_EQ(log.damage.corrupt_spans, 0u);
  EXPECT_EQ(log.damage.torn_tail_bytes, 0u);
  ASSERT_EQ(log.damage.gaps.size(), 1u);
  EXPECT_EQ(log.damage.gaps[0].first, 101u);
  EXPECT_EQ(log.damage.gaps[0].count, 199u);
  std::filesystem::remove(path);
}

TEST(FileLogWriterFullDisk, DiskFullToTheEndLeavesNoPartialFrame) {
  const std::string path = temp_path("irbl_log_full_end.bin");
  g_disk.store(Disk::kOk);
  FileLogWriter w(test_options());
  ASSERT_EQ(w.open(path, "full at the end"), "");
  FileLogWriter::Channel* ch = w.add_channel();
  w.start();
  push(ch, 0, 10);
  settle(w, 10);
  g_disk.store(Disk::kPartialThenFull);
  push(ch, 10, 50);
  w.stop();
  EXPECT_EQ(w.written(), 11u);
  EXPECT_EQ(w.disk_dropped(), 49u);
  irbl::app::FlightLog log;
  ASSERT_TRUE(irbl::app::read_flight_log(path, log).ok());
  EXPECT_EQ(log.records.size(), 11u);
  EXPECT_TRUE(log.damage.clean());  // the 72 bytes of the partial frame were cut off at stop()
  EXPECT_EQ(std::filesystem::file_size(path),
            irbl::hal::encode_flight_log_header("full at the end").size() + 11 * sizeof(irbl::hal::LogFrame));
  std::filesystem::remove(path);
}

TEST(FileLogWriterFullDisk, ProducersNeverWaitForAStuckDisk) {
  const std::string path = temp_path("irbl_log_stuck.bin");
  g_disk.store(Disk::kOk);
  g_stuck_calls.store(0);
  FileLogWriter w(test_options());
  ASSERT_EQ(w.open(path, "stuck"), "");
  FileLogWriter::Channel* ch = w.add_channel();
  w.start();
  g_disk.store(Disk::kStuck);
  // The writer blocks in its first write; the producer goes on: its ring fills, then it drops.
  std::uint64_t accepted = 0;
  for (std::uint32_t i = 0; i < 3000; ++i) {
    LogRecord r;
    r.seq = i;
    accepted += ch->write(r);
    if (i == 10) {
      const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      while (g_stuck_calls.load() == 0 && std::chrono::steady_clock::now() < until) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      ASSERT_GT(g_stuck_calls.load(), 0);
    }
  }
  // Every push returned while the disk was still stuck.
  EXPECT_EQ(g_disk.load(), Disk::kStuck);
  EXPECT_GE(accepted, FileLogWriter::kRingDepth);
  EXPECT_LE(accepted, FileLogWriter::kRingDepth + FileLogWriter::kBatchFrames);
  EXPECT_EQ(ch->dropped(), 3000 - accepted);
  g_disk.store(Disk::kOk);
  w.stop();
  EXPECT_EQ(w.written(), accepted);
  EXPECT_EQ(w.disk_dropped(), 0u);
  std::filesystem::remove(path);
}

TEST(FileLogWriterFullDisk, OpenOnDevFullFailsWithItsError) {
  if (access("/dev/full", W_OK) != 0) GTEST_SKIP() << "no writable /dev/full";
  FileLogWriter w;
  const std::string e = w.open("/dev/full", "header");
  EXPECT_NE(e.find("No space left on device"), std::string::npos) << e;
  EXPECT_EQ(w.add_channel() != nullptr, true);  // a channel still works: its records go nowhere
  w.stop();
}

}  // namespace
