#pragma once
// Binary flight log: fixed-size hal::LogRecord records pushed by RT code into one lock-free SPSC
// ring per producer (rate group), drained to a file by a non-RT writer thread. A full ring drops
// the record and counts it: the RT path never blocks on storage.
//
// File format (little-endian, host layout): "IRBLLOG1" | u32 header_len | header text (build
// identity) | u32 record_size | records... Convert with `irbl-logconv FILE.bin > FILE.csv`.
#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "irbl/hal/log_sink.hpp"
#include "irbl/support/spsc_queue.hpp"

namespace irbl::hal::linux_backend {

inline constexpr char kFlightLogMagic[8] = {'I', 'R', 'B', 'L', 'L', 'O', 'G', '1'};

class FileLogWriter {
 public:
  static constexpr std::size_t kMaxChannels = 8;
  static constexpr std::size_t kRingDepth = 1024;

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

  FileLogWriter() = default;
  FileLogWriter(const FileLogWriter&) = delete;
  FileLogWriter& operator=(const FileLogWriter&) = delete;
  ~FileLogWriter();

  /// Opens the file and writes the header. Empty string on success, else the error.
  std::string open(const std::string& path, const std::string& header_text);
  /// Init only: a new producer channel (nullptr when all are taken).
  Channel* add_channel();
  void start();
  /// Drains every ring, then closes the file.
  void stop();

  [[nodiscard]] std::uint64_t written() const { return written_.load(); }
  [[nodiscard]] std::uint64_t dropped() const;

 private:
  std::size_t drain();

  std::FILE* file_ = nullptr;
  std::array<std::unique_ptr<Channel>, kMaxChannels> channels_{};
  std::size_t channel_count_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> written_{0};
  std::thread thread_;
};

}  // namespace irbl::hal::linux_backend
