#pragma once
// Ethernet II / IPv4 / UDP framing of captured datagrams (RFC 894, RFC 791, RFC 768), both ways:
// the capture synthesiser wraps MID-360 payloads into frames with valid IP and UDP checksums
// (so tcpreplay can put them on a wire unchanged), the pcap replay unwraps them. Pure.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::hal::replay {

struct UdpEndpoints {
  std::array<std::uint8_t, 6> src_mac{}, dst_mac{};
  std::uint32_t src_ip = 0, dst_ip = 0;  ///< host order (192.168.1.12 = 0xC0A8010C)
  std::uint16_t src_port = 0, dst_port = 0;
};

inline constexpr std::size_t kEthHeader = 14, kIpv4Header = 20, kUdpHeader = 8;
inline constexpr std::size_t kUdpFrameOverhead = kEthHeader + kIpv4Header + kUdpHeader;

/// Writes the frame into `out`; returns its size, 0 when it does not fit. `ip_id` is the IPv4
/// identification field (a per-sender counter).
std::size_t build_udp_frame(const UdpEndpoints& ep, std::uint16_t ip_id, std::span<const std::uint8_t> payload,
                            std::span<std::uint8_t> out);

enum class FrameStatus : std::uint8_t { kOk = 0, kNotIpv4, kNotUdp, kFragment, kTruncated, kBadIpChecksum };

/// Finds the UDP payload of an Ethernet frame (one 802.1Q tag allowed). The UDP checksum is not
/// verified (the MID-360 payload has its own CRC-32), the IPv4 header checksum is.
[[nodiscard]] FrameStatus parse_udp_frame(std::span<const std::uint8_t> frame, UdpEndpoints& ep,
                                          std::span<const std::uint8_t>& payload);

/// "a.b.c.d" -> host-order address; false on a malformed string.
bool parse_ipv4(const char* text, std::uint32_t& out);

}  // namespace irbl::hal::replay
