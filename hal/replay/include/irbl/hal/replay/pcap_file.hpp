#pragma once
// pcap files through libpcap (Debian libpcap-dev), nanosecond time stamps, Ethernet link type.
// Used offline (synthesiser, replay init and tools); the replay's per-record read does not
// allocate (libpcap reuses its buffer).
#include <cstdint>
#include <span>
#include <string>

struct pcap;
struct pcap_dumper;

namespace irbl::hal::replay {

class PcapWriter {
 public:
  PcapWriter() = default;
  ~PcapWriter();
  PcapWriter(const PcapWriter&) = delete;
  PcapWriter& operator=(const PcapWriter&) = delete;
  /// Ethernet (DLT_EN10MB), snaplen 65535, nanosecond precision. false + *error on failure.
  bool open(const std::string& path, std::string* error = nullptr);
  /// `stamp_ns` in [0, 2^32 s): the file's seconds are 32-bit.
  void write(std::int64_t stamp_ns, std::span<const std::uint8_t> frame);
  void close();
  [[nodiscard]] std::uint64_t records() const { return records_; }

 private:
  pcap* dead_ = nullptr;
  pcap_dumper* dumper_ = nullptr;
  std::uint64_t records_ = 0;
};

class PcapReader {
 public:
  PcapReader() = default;
  ~PcapReader();
  PcapReader(const PcapReader&) = delete;
  PcapReader& operator=(const PcapReader&) = delete;
  /// Opens a pcap (micro- or nanosecond file; stamps are always given in ns). Ethernet only.
  bool open(const std::string& path, std::string* error = nullptr);
  /// Same on a capture in memory (fuzzing, captures held by the caller). libpcap reads it as it
  /// goes: `capture` must stay valid while the reader is open.
  bool open_memory(std::span<const std::uint8_t> capture, std::string* error = nullptr);
  /// Next record: true with `stamp_ns` and `frame` (valid until the next call); false at the end
  /// of the file or on a read error or a corrupt record time stamp (error() tells which).
  bool next(std::int64_t& stamp_ns, std::span<const std::uint8_t>& frame);
  /// Back to the first record (reopens the file or the memory).
  bool rewind();
  [[nodiscard]] const std::string& error() const { return error_; }
  [[nodiscard]] std::uint64_t truncated_records() const { return truncated_; }

 private:
  bool open_handle(pcap* p, const char* err, const std::string& name, std::string* error);

  pcap* p_ = nullptr;
  std::string path_, error_;
  std::span<const std::uint8_t> memory_;
  std::uint64_t truncated_ = 0;
};

}  // namespace irbl::hal::replay
