// libFuzzer entry point for the pcap reader (libpcap through PcapReader::open_memory) and the
// Ethernet/IPv4/UDP unwrapping the Livox replay applies to every record. Invariants:
//  - a record's frame lies in the capture's bounds and snapped records are skipped, not returned;
//  - rewind() gives the same records again, and so does the file PcapWriter makes of them;
//  - an unwrapped UDP payload lies inside its frame, and re-wrapping it (build_udp_frame) gives a
//    frame that unwraps to the same endpoints and payload.
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "fuzz_check.hpp"
#include "irbl/hal/replay/pcap_file.hpp"
#include "irbl/hal/replay/udp_frame.hpp"

namespace rp = irbl::hal::replay;

namespace {
constexpr std::size_t kMaxRecords = 256;  // bounds the work per input; seeds hold a few records

bool same(const rp::UdpEndpoints& a, const rp::UdpEndpoints& b) {
  return a.src_mac == b.src_mac && a.dst_mac == b.dst_mac && a.src_ip == b.src_ip && a.dst_ip == b.dst_ip &&
         a.src_port == b.src_port && a.dst_port == b.dst_port;
}

void check_frame(std::span<const std::uint8_t> frame) {
  rp::UdpEndpoints ep;
  std::span<const std::uint8_t> payload;
  if (rp::parse_udp_frame(frame, ep, payload) != rp::FrameStatus::kOk) return;
  IRBL_FUZZ_CHECK(payload.data() >= frame.data() && payload.data() + payload.size() <= frame.data() + frame.size());
  static std::array<std::uint8_t, 65536 + rp::kUdpFrameOverhead> buf;
  const std::size_t n = rp::build_udp_frame(ep, 1, payload, buf);
  IRBL_FUZZ_CHECK(n == rp::kUdpFrameOverhead + payload.size());
  rp::UdpEndpoints ep2;
  std::span<const std::uint8_t> payload2;
  IRBL_FUZZ_CHECK(rp::parse_udp_frame(std::span(buf.data(), n), ep2, payload2) == rp::FrameStatus::kOk);
  IRBL_FUZZ_CHECK(same(ep, ep2) && std::equal(payload.begin(), payload.end(), payload2.begin(), payload2.end()));
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> capture(data, size);
  // Every frame on its own, as it would arrive in a record (also reached when libpcap refuses).
  check_frame(capture);

  rp::PcapReader reader;
  if (!reader.open_memory(capture)) return 0;
  std::vector<std::int64_t> stamps;
  std::vector<std::vector<std::uint8_t>> frames;
  std::int64_t stamp = 0;
  std::span<const std::uint8_t> frame;
  while (frames.size() < kMaxRecords && reader.next(stamp, frame)) {
    IRBL_FUZZ_CHECK(frame.size() <= size);
    stamps.push_back(stamp);
    frames.emplace_back(frame.begin(), frame.end());
    check_frame(frame);
  }
  IRBL_FUZZ_CHECK(reader.rewind());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    IRBL_FUZZ_CHECK(reader.next(stamp, frame));
    IRBL_FUZZ_CHECK(stamp == stamps[i] && std::equal(frame.begin(), frame.end(), frames[i].begin(), frames[i].end()));
  }

  // The writer only takes a path: a memory file (memfd), emptied for every input.
  static const int fd = memfd_create("fuzz_pcap_reader", 0);
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  IRBL_FUZZ_CHECK(fd >= 0 && ftruncate(fd, 0) == 0);
  rp::PcapWriter writer;
  IRBL_FUZZ_CHECK(writer.open(path));
  for (std::size_t i = 0; i < frames.size(); ++i) writer.write(stamps[i], frames[i]);
  writer.close();
  rp::PcapReader back;
  IRBL_FUZZ_CHECK(back.open(path));
  for (std::size_t i = 0; i < frames.size(); ++i) {
    IRBL_FUZZ_CHECK(back.next(stamp, frame));
    IRBL_FUZZ_CHECK(stamp == stamps[i] && std::equal(frame.begin(), frame.end(), frames[i].begin(), frames[i].end()));
  }
  IRBL_FUZZ_CHECK(!back.next(stamp, frame));
  return 0;
}
