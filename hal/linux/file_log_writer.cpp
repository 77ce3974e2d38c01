#include "irbl/hal/linux/file_log_writer.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>

namespace irbl::hal::linux_backend {

FileLogWriter::~FileLogWriter() { stop(); }

std::string FileLogWriter::open(const std::string& path, const std::string& header_text) {
  file_ = std::fopen(path.c_str(), "wb");
  if (!file_) return path + ": " + std::strerror(errno);
  const auto hlen = static_cast<std::uint32_t>(header_text.size());
  const auto rsize = static_cast<std::uint32_t>(sizeof(LogRecord));
  bool ok = std::fwrite(kFlightLogMagic, 1, sizeof(kFlightLogMagic), file_) == sizeof(kFlightLogMagic);
  ok = ok && std::fwrite(&hlen, sizeof(hlen), 1, file_) == 1;
  ok = ok && std::fwrite(header_text.data(), 1, header_text.size(), file_) == header_text.size();
  ok = ok && std::fwrite(&rsize, sizeof(rsize), 1, file_) == 1;
  if (!ok) return path + ": header write failed";
  return {};
}

FileLogWriter::Channel* FileLogWriter::add_channel() {
  if (running_.load() || channel_count_ >= kMaxChannels) return nullptr;
  channels_[channel_count_] = std::make_unique<Channel>();
  return channels_[channel_count_++].get();
}

std::size_t FileLogWriter::drain() {
  std::size_t n = 0;
  LogRecord rec;
  for (std::size_t i = 0; i < channel_count_; ++i) {
    while (channels_[i]->ring_.try_pop(rec) == ContainerStatus::kOk) {
      if (file_ && std::fwrite(&rec, sizeof(rec), 1, file_) == 1) ++n;
    }
  }
  written_.fetch_add(n);
  return n;
}

void FileLogWriter::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load()) {
      if (drain() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

void FileLogWriter::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
  drain();
  if (file_) {
    std::fclose(file_);
    file_ = nullptr;
  }
}

std::uint64_t FileLogWriter::dropped() const {
  std::uint64_t d = 0;
  for (std::size_t i = 0; i < channel_count_; ++i) d += channels_[i]->dropped();
  return d;
}

}  // namespace irbl::hal::linux_backend
