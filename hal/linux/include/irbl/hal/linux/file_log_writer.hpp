#pragma once
// Binary flight log: fixed-size hal::LogRecord records pushed by RT code into one lock-free SPSC
// ring per producer (rate group), drained by a non-RT writer thread. A full ring drops the record
// and counts it: the RT path never blocks on storage and makes no syscall.
//
// Crash safety: every drain_period_ns (20 ms) the writer pops every ring and hands the frames to
// the kernel with pwrite(2) on a raw fd (no stdio buffer), so a crash of the process (kill -9,
// abort) loses only what was pushed since the last drain: at most one period plus one drain.
// Every sync_period_ns (1 s) it also calls fdatasync(2), which bounds what a power loss or kernel
// crash loses. A failed write (ENOSPC, EFBIG, EIO) drops that batch's frames, counts them, and the
// next batch tries again at the same offset, so the file stays a dense run of whole frames.
// Format: irbl/hal/flight_log_format.hpp. Convert with `irbl-logconv FILE.bin > FILE.csv`.
#include <sys/types.h>

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "irbl/hal/flight_log_format.hpp"
#include "irbl/hal/log_sink.hpp"
#include "irbl/support/spsc_queue.hpp"

namespace irbl::hal::linux_backend {

/// pwrite(2)'s signature: the writer's only way to the file (tests inject a full disk).
using WriteAtFn = ssize_t (*)(int fd, const void* buf, std::size_t n, off_t offset);

struct FileLogWriterOptions {
  std::int64_t drain_period_ns = 20'000'000;     ///< kill -9 loses at most about this much
  std::int64_t sync_period_ns = 1'000'000'000;   ///< fdatasync period (power loss); 0 = only at stop
  WriteAtFn write_at = nullptr;                  ///< nullptr = ::pwrite
};

class FileLogWriter {
 public:
  static constexpr std::size_t kMaxChannels = 8;
  static constexpr std::size_t kRingDepth = 1024;
  /// Frames per pwrite call (16 KiB): the writer's only buffer, a member, never reallocated.
  static constexpr std::size_t kBatchFrames = 128;

  /// One producer's channel: write() is wait-free and allocation-free.
  class Channel final : public LogSink {
   public:
    bool write(const LogRecord& rec) override {
      if (ring_.try_push(rec) == ContainerStatus::kOk) return true;
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    [[nodiscard]] std::uint64_t dropped() const override { return dropped_.load(std::memory_order_relaxed); }

   private:
    friend class FileLogWriter;
    SpscQueue<LogRecord, kRingDepth> ring_;
    std::atomic<std::uint64_t> dropped_{0};
  };

  explicit FileLogWriter(FileLogWriterOptions opt = {});
  FileLogWriter(const FileLogWriter&) = delete;
  FileLogWriter& operator=(const FileLogWriter&) = delete;
  ~FileLogWriter();

  /// Creates (truncates) the file and writes the header. Empty string on success, else the error.
  std::string open(const std::string& path, const std::string& header_text);
  /// Init only: a new producer channel (nullptr when all are taken).
  Channel* add_channel();
  void start();
  /// Drains every ring, cuts off a partial frame a failed write left, syncs and closes the file.
  void stop();

  /// Frames handed to the kernel whole.
  [[nodiscard]] std::uint64_t written() const { return written_.load(); }
  /// Records dropped by full rings (the writer fell behind its producers).
  [[nodiscard]] std::uint64_t dropped() const;
  /// Records dropped because their write failed (full disk, file size limit, I/O error).
  [[nodiscard]] std::uint64_t disk_dropped() const { return disk_dropped_.load(); }
  /// Failed pwrite calls, and errno of the last one (0 while none failed).
  [[nodiscard]] std::uint64_t write_errors() const { return write_errors_.load(); }
  [[nodiscard]] int last_write_errno() const { return last_write_errno_.load(); }
  /// Failed fdatasync calls.
  [[nodiscard]] std::uint64_t sync_errors() const { return sync_errors_.load(); }

 private:
  std::size_t drain();
  void flush(std::size_t frames);
  void sync();

  FileLogWriterOptions opt_;
  int fd_ = -1;
  off_t end_ = 0;  ///< file offset after the last whole frame: where the next batch goes
  std::uint64_t next_seq_ = 0;
  std::array<LogFrame, kBatchFrames> batch_{};
  std::array<std::unique_ptr<Channel>, kMaxChannels> channels_{};
  std::size_t channel_count_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> disk_dropped_{0};
  std::atomic<std::uint64_t> write_errors_{0};
  std::atomic<int> last_write_errno_{0};
  std::atomic<std::uint64_t> sync_errors_{0};
  std::thread thread_;
};

}  // namespace irbl::hal::linux_backend
