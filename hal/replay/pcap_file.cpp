#include "irbl/hal/replay/pcap_file.hpp"

#include <pcap/pcap.h>

#include <cstdio>

namespace irbl::hal::replay {

PcapWriter::~PcapWriter() { close(); }

bool PcapWriter::open(const std::string& path, std::string* error) {
  close();
  dead_ = pcap_open_dead_with_tstamp_precision(DLT_EN10MB, 65535, PCAP_TSTAMP_PRECISION_NANO);
  if (dead_ == nullptr) {
    if (error) *error = "pcap_open_dead failed";
    return false;
  }
  dumper_ = pcap_dump_open(dead_, path.c_str());
  if (dumper_ == nullptr) {
    if (error) *error = std::string("cannot write ") + path + ": " + pcap_geterr(dead_);
    pcap_close(dead_);
    dead_ = nullptr;
    return false;
  }
  return true;
}

void PcapWriter::write(std::int64_t stamp_ns, std::span<const std::uint8_t> frame) {
  if (dumper_ == nullptr) return;
  pcap_pkthdr h{};
  h.ts.tv_sec = static_cast<decltype(h.ts.tv_sec)>(stamp_ns / 1'000'000'000);
  h.ts.tv_usec = static_cast<decltype(h.ts.tv_usec)>(stamp_ns % 1'000'000'000);  // ns: nano file
  h.caplen = static_cast<bpf_u_int32>(frame.size());
  h.len = h.caplen;
  pcap_dump(reinterpret_cast<u_char*>(dumper_), &h, frame.data());
  ++records_;
}

void PcapWriter::close() {
  if (dumper_ != nullptr) pcap_dump_close(dumper_);
  if (dead_ != nullptr) pcap_close(dead_);
  dumper_ = nullptr;
  dead_ = nullptr;
}

PcapReader::~PcapReader() {
  if (p_ != nullptr) pcap_close(p_);
}

bool PcapReader::open(const std::string& path, std::string* error) {
  char err[PCAP_ERRBUF_SIZE] = {0};
  path_ = path;
  memory_ = {};
  return open_handle(pcap_open_offline_with_tstamp_precision(path.c_str(), PCAP_TSTAMP_PRECISION_NANO, err), err, path,
                     error);
}

bool PcapReader::open_memory(std::span<const std::uint8_t> capture, std::string* error) {
  char err[PCAP_ERRBUF_SIZE] = {0};
  path_.clear();
  memory_ = capture;
  // libpcap reads from a FILE*; fmemopen gives one over the bytes (read only: "rb" never writes
  // through the pointer, whatever its constness). pcap_close() closes it.
  std::FILE* f = capture.empty() ? nullptr : fmemopen(const_cast<std::uint8_t*>(capture.data()), capture.size(), "rb");
  pcap* p = nullptr;
  if (f == nullptr) {
    std::snprintf(err, sizeof err, "%s", capture.empty() ? "empty capture" : "fmemopen failed");
  } else {
    p = pcap_fopen_offline_with_tstamp_precision(f, PCAP_TSTAMP_PRECISION_NANO, err);
    if (p == nullptr) std::fclose(f);
  }
  return open_handle(p, err, "capture in memory", error);
}

bool PcapReader::open_handle(pcap* p, const char* err, const std::string& name, std::string* error) {
  if (p_ != nullptr) pcap_close(p_);
  p_ = p;
  if (p_ == nullptr) {
    error_ = "cannot read " + name + ": " + err;
    if (error) *error = error_;
    return false;
  }
  if (pcap_datalink(p_) != DLT_EN10MB) {
    error_ = name + ": not an Ethernet capture (link type " + std::to_string(pcap_datalink(p_)) + ")";
    if (error) *error = error_;
    pcap_close(p_);
    p_ = nullptr;
    return false;
  }
  return true;
}

bool PcapReader::next(std::int64_t& stamp_ns, std::span<const std::uint8_t>& frame) {
  if (p_ == nullptr) return false;
  pcap_pkthdr* h = nullptr;
  const u_char* data = nullptr;
  for (;;) {
    const int r = pcap_next_ex(p_, &h, &data);
    if (r == 1) {
      if (h->caplen < h->len) {  // snapped record: the datagram is incomplete, count and skip
        ++truncated_;
        continue;
      }
      // The file holds unsigned 32-bit seconds (libpcap hands them over sign-extended from int32)
      // and a fraction below one second; any other fraction is a corrupt record header.
      const auto fraction_ns = static_cast<std::int64_t>(h->ts.tv_usec);
      if (fraction_ns < 0 || fraction_ns >= 1'000'000'000) {
        error_ = "corrupt record time stamp (fraction of a second: " + std::to_string(fraction_ns) + " ns)";
        return false;
      }
      stamp_ns = static_cast<std::int64_t>(static_cast<std::uint32_t>(h->ts.tv_sec)) * 1'000'000'000 + fraction_ns;
      frame = std::span<const std::uint8_t>(data, h->caplen);
      return true;
    }
    if (r == PCAP_ERROR) error_ = pcap_geterr(p_);
    return false;
  }
}

bool PcapReader::rewind() { return path_.empty() ? open_memory(memory_) : open(path_); }

}  // namespace irbl::hal::replay
