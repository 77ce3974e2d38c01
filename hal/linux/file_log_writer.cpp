#include "irbl/hal/linux/file_log_writer.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace irbl::hal::linux_backend {

FileLogWriter::FileLogWriter(FileLogWriterOptions opt) : opt_(opt) {
  if (!opt_.write_at) opt_.write_at = &::pwrite;
  if (opt_.drain_period_ns <= 0) opt_.drain_period_ns = FileLogWriterOptions{}.drain_period_ns;
}

FileLogWriter::~FileLogWriter() { stop(); }

std::string FileLogWriter::open(const std::string& path, const std::string& header_text) {
  if (fd_ >= 0) return path + ": log already open";
  if (header_text.size() > kMaxFlightLogHeaderText) return path + ": header text too long";
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) return path + ": " + std::strerror(errno);
  const std::string head = encode_flight_log_header(header_text);
  std::size_t done = 0;
  while (done < head.size()) {
    const ssize_t r = opt_.write_at(fd_, head.data() + done, head.size() - done, static_cast<off_t>(done));
    if (r > 0) {
      done += static_cast<std::size_t>(r);
    } else if (r < 0 && errno == EINTR) {
      continue;
    } else {
      const int e = r < 0 ? errno : EIO;
      ::close(fd_);
      fd_ = -1;
      return path + ": header write failed: " + std::strerror(e);
    }
  }
  end_ = static_cast<off_t>(head.size());
  return {};
}

FileLogWriter::Channel* FileLogWriter::add_channel() {
  if (running_.load() || channel_count_ >= kMaxChannels) return nullptr;
  channels_[channel_count_] = std::make_unique<Channel>();
  return channels_[channel_count_++].get();
}

std::size_t FileLogWriter::drain() {
  std::size_t n = 0, total = 0;
  for (std::size_t i = 0; i < channel_count_; ++i) {
    // At most one ring's depth per channel per drain: a producer cannot keep the writer here.
    LogRecord rec;
    for (std::size_t k = 0; k < kRingDepth && channels_[i]->ring_.try_pop(rec) == ContainerStatus::kOk; ++k) {
      batch_[n++] = make_log_frame(next_seq_++, rec);
      if (n == kBatchFrames) {
        flush(n);
        total += n;
        n = 0;
      }
    }
  }
  if (n > 0) flush(n);
  return total + n;
}

void FileLogWriter::flush(std::size_t frames) {
  if (fd_ < 0) {
    disk_dropped_.fetch_add(frames);
    return;
  }
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(batch_.data());
  const std::size_t want = frames * sizeof(LogFrame);
  std::size_t done = 0;
  while (done < want) {
    const ssize_t r = opt_.write_at(fd_, bytes + done, want - done, end_ + static_cast<off_t>(done));
    if (r > 0) {
      done += static_cast<std::size_t>(r);
      continue;
    }
    if (r < 0 && errno == EINTR) continue;
    write_errors_.fetch_add(1);
    last_write_errno_.store(r < 0 ? errno : EIO);
    break;
  }
  // Whole frames stay; a partial one is overwritten by the next batch (or cut off at stop()).
  const std::size_t whole = done / sizeof(LogFrame);
  end_ += static_cast<off_t>(whole * sizeof(LogFrame));
  written_.fetch_add(whole);
  disk_dropped_.fetch_add(frames - whole);
}

void FileLogWriter::sync() {
  if (fd_ >= 0 && ::fdatasync(fd_) != 0) sync_errors_.fetch_add(1);
}

void FileLogWriter::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "irbl-log");
    using Clock = std::chrono::steady_clock;
    const std::chrono::nanoseconds period(opt_.drain_period_ns);
    const std::chrono::nanoseconds sync_period(opt_.sync_period_ns);
    Clock::time_point next = Clock::now() + period;
    Clock::time_point last_sync = Clock::now();
    while (running_.load()) {
      std::this_thread::sleep_until(next);
      drain();
      const Clock::time_point now = Clock::now();
      if (opt_.sync_period_ns > 0 && now - last_sync >= sync_period) {
        sync();
        last_sync = now;
      }
      next += period;
      if (next <= now) next = now + period;  // a late drain is not followed by a burst of them
    }
  });
}

void FileLogWriter::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
  drain();
  if (fd_ >= 0) {
    if (::ftruncate(fd_, end_) != 0) write_errors_.fetch_add(1);
    sync();
    ::close(fd_);
    fd_ = -1;
  }
}

std::uint64_t FileLogWriter::dropped() const {
  std::uint64_t d = 0;
  for (std::size_t i = 0; i < channel_count_; ++i) d += channels_[i]->dropped();
  return d;
}

}  // namespace irbl::hal::linux_backend
