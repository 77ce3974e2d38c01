#include "livox_discovery.hpp"

namespace irbl::app::preflight::livox {
namespace {
std::uint16_t le16(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | (p[1] << 8)); }
std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}
void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
}  // namespace

std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> data) {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : data) {
    crc = static_cast<std::uint16_t>(crc ^ (b << 8));
    for (int i = 0; i < 8; ++i) {
      crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    }
  }
  return crc;
}

std::uint32_t crc32_ieee(std::span<const std::uint8_t> data) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (std::uint8_t b : data) {
    crc ^= b;
    for (int i = 0; i < 8; ++i) crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

void build_discovery_request(std::uint32_t seq, std::span<std::uint8_t, kHeaderSize> out) {
  for (auto& b : out) b = 0;
  out[0] = 0xAA;                                    // sof
  out[1] = 0;                                       // version
  put16(&out[2], static_cast<std::uint16_t>(kHeaderSize));
  put32(&out[4], seq);
  put16(&out[8], 0x0000);                           // cmd_id: discovery
  out[10] = 0;                                      // REQ
  out[11] = 0;                                      // sender: host
  put16(&out[18], crc16_ccitt_false(std::span<const std::uint8_t>(out.data(), 18)));
  put32(&out[20], 0);                               // no data: crc32 field is 0
}

const char* to_string(AckError e) {
  switch (e) {
    case AckError::kOk: return "ok";
    case AckError::kTruncated: return "truncated";
    case AckError::kBadSof: return "bad sof";
    case AckError::kBadLength: return "bad length";
    case AckError::kBadHeaderCrc: return "bad header crc16";
    case AckError::kBadDataCrc: return "bad data crc32";
    case AckError::kNotDiscovery: return "not a discovery command";
    case AckError::kNotAck: return "not an ACK";
  }
  return "?";
}

AckError parse_discovery_ack(std::span<const std::uint8_t> f, DiscoveryAck& out) {
  if (f.size() < kHeaderSize) return AckError::kTruncated;
  if (f[0] != 0xAA) return AckError::kBadSof;
  const std::size_t len = le16(&f[2]);
  if (len < kHeaderSize || len > kMaxFrame || len > f.size()) return AckError::kBadLength;
  if (crc16_ccitt_false(f.first(18)) != le16(&f[18])) return AckError::kBadHeaderCrc;
  const std::size_t data_len = len - kHeaderSize;
  const std::uint32_t want = data_len == 0 ? 0u : crc32_ieee(f.subspan(kHeaderSize, data_len));
  if (want != le32(&f[20])) return AckError::kBadDataCrc;
  if (le16(&f[8]) != 0x0000) return AckError::kNotDiscovery;
  if (f[10] != 1) return AckError::kNotAck;
  out.seq = le32(&f[4]);
  out.sender_type = f[11];
  out.data_len = data_len;
  return AckError::kOk;
}

}  // namespace irbl::app::preflight::livox
