#include "irbl/hal/replay/udp_frame.hpp"

#include <cstdio>
#include <cstring>

namespace irbl::hal::replay {

namespace {
void be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
void be32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}
std::uint16_t rd16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] << 8 | p[1]); }
std::uint32_t rd32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | p[3];
}
// RFC 1071 one's complement sum, folded.
std::uint32_t sum16(const std::uint8_t* p, std::size_t n, std::uint32_t acc = 0) {
  for (; n >= 2; p += 2, n -= 2) acc += static_cast<std::uint32_t>(p[0] << 8 | p[1]);
  if (n) acc += static_cast<std::uint32_t>(p[0] << 8);
  return acc;
}
std::uint16_t fold(std::uint32_t acc) {
  while (acc >> 16) acc = (acc & 0xFFFFu) + (acc >> 16);
  return static_cast<std::uint16_t>(~acc);
}
}  // namespace

std::size_t build_udp_frame(const UdpEndpoints& ep, std::uint16_t ip_id, std::span<const std::uint8_t> payload,
                            std::span<std::uint8_t> out) {
  const std::size_t len = kUdpFrameOverhead + payload.size();
  if (out.size() < len || payload.size() > 65507) return 0;
  std::uint8_t* e = out.data();
  std::memcpy(e, ep.dst_mac.data(), 6);
  std::memcpy(e + 6, ep.src_mac.data(), 6);
  be16(e + 12, 0x0800);  // IPv4
  std::uint8_t* ip = e + kEthHeader;
  ip[0] = 0x45;  // v4, 5 words
  ip[1] = 0;
  be16(ip + 2, static_cast<std::uint16_t>(kIpv4Header + kUdpHeader + payload.size()));
  be16(ip + 4, ip_id);
  be16(ip + 6, 0x4000);  // DF, no fragments
  ip[8] = 64;            // TTL
  ip[9] = 17;            // UDP
  be16(ip + 10, 0);
  be32(ip + 12, ep.src_ip);
  be32(ip + 16, ep.dst_ip);
  be16(ip + 10, fold(sum16(ip, kIpv4Header)));
  std::uint8_t* udp = ip + kIpv4Header;
  const std::uint16_t ulen = static_cast<std::uint16_t>(kUdpHeader + payload.size());
  be16(udp, ep.src_port);
  be16(udp + 2, ep.dst_port);
  be16(udp + 4, ulen);
  be16(udp + 6, 0);
  std::memcpy(udp + kUdpHeader, payload.data(), payload.size());
  // UDP checksum over the pseudo-header (src, dst, proto, length) + header + data (RFC 768).
  std::uint32_t acc = sum16(ip + 12, 8);
  acc += 17u + ulen;
  acc = sum16(udp, ulen, acc);
  std::uint16_t c = fold(acc);
  be16(udp + 6, c == 0 ? 0xFFFF : c);
  return len;
}

FrameStatus parse_udp_frame(std::span<const std::uint8_t> f, UdpEndpoints& ep, std::span<const std::uint8_t>& payload) {
  if (f.size() < kEthHeader) return FrameStatus::kTruncated;
  std::size_t off = 12;
  std::uint16_t type = rd16(f.data() + off);
  if (type == 0x8100) {  // one 802.1Q tag
    if (f.size() < kEthHeader + 4) return FrameStatus::kTruncated;
    off += 4;
    type = rd16(f.data() + off);
  }
  if (type != 0x0800) return FrameStatus::kNotIpv4;
  off += 2;
  if (f.size() < off + kIpv4Header) return FrameStatus::kTruncated;
  const std::uint8_t* ip = f.data() + off;
  if ((ip[0] >> 4) != 4) return FrameStatus::kNotIpv4;
  const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0x0F) * 4;
  if (ihl < kIpv4Header || f.size() < off + ihl) return FrameStatus::kTruncated;
  if (fold(sum16(ip, ihl)) != 0) return FrameStatus::kBadIpChecksum;
  if (ip[9] != 17) return FrameStatus::kNotUdp;
  if ((rd16(ip + 6) & 0x3FFF) != 0) return FrameStatus::kFragment;  // MF set or offset != 0
  const std::size_t total = rd16(ip + 2);
  if (total < ihl + kUdpHeader || f.size() < off + total) return FrameStatus::kTruncated;
  const std::uint8_t* udp = ip + ihl;
  const std::size_t ulen = rd16(udp + 4);
  if (ulen < kUdpHeader || ulen > total - ihl) return FrameStatus::kTruncated;
  std::memcpy(ep.dst_mac.data(), f.data(), 6);
  std::memcpy(ep.src_mac.data(), f.data() + 6, 6);
  ep.src_ip = rd32(ip + 12);
  ep.dst_ip = rd32(ip + 16);
  ep.src_port = rd16(udp);
  ep.dst_port = rd16(udp + 2);
  payload = std::span<const std::uint8_t>(udp + kUdpHeader, ulen - kUdpHeader);
  return FrameStatus::kOk;
}

bool parse_ipv4(const char* text, std::uint32_t& out) {
  unsigned a, b, c, d;
  char tail;
  if (text == nullptr || std::sscanf(text, "%u.%u.%u.%u%c", &a, &b, &c, &d, &tail) != 4) return false;
  if (a > 255 || b > 255 || c > 255 || d > 255) return false;
  out = a << 24 | b << 16 | c << 8 | d;
  return true;
}

}  // namespace irbl::hal::replay
