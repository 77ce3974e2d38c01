#pragma once
// Minimal Livox SDK2 discovery frames for the preflight probe (not the LiDAR driver): build the
// broadcast request and recognise an answer. Frame layout from shared/specs/lidar-and-can-protocols.md
// A2c (livox_eth_protocol_mid360.md "Frame Format"): sof 0xAA @0, version @1, length u16 LE @2
// (sof to end of data), seq u32 @4, cmd_id u16 @8 (0x0000 = discovery), cmd_type @10 (0 REQ, 1 ACK),
// sender_type @11 (0 host, 1 lidar), 6 reserved @12, crc16 @18 (CRC-16/CCITT-FALSE over bytes 0..17),
// crc32 @20 (CRC-32 over data, 0 when there is none), data @24. Ports (A1): the LiDAR listens on
// 56000 for discovery, the host on 56001; the answer is broadcast.
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::app::preflight::livox {

inline constexpr std::uint16_t kDiscoveryPort = 56000;      ///< A1: kDetectionPort
inline constexpr std::uint16_t kDiscoveryListenPort = 56001;///< A1: kDetectionListenPort
inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kMaxFrame = 1400;              ///< A2c: length max 1400

/// CRC-16/CCITT-FALSE (A2b: poly 0x1021, init 0xFFFF, no reflection; check 0x29B1).
std::uint16_t crc16_ccitt_false(std::span<const std::uint8_t> data);
/// CRC-32 IEEE (A2b: reflected 0x04C11DB7, init and xorout 0xFFFFFFFF; check 0xCBF43926).
std::uint32_t crc32_ieee(std::span<const std::uint8_t> data);

/// Writes the 24-byte discovery request (no data) into `out`.
void build_discovery_request(std::uint32_t seq, std::span<std::uint8_t, kHeaderSize> out);

enum class AckError { kOk, kTruncated, kBadSof, kBadLength, kBadHeaderCrc, kBadDataCrc, kNotDiscovery, kNotAck };
const char* to_string(AckError e);

struct DiscoveryAck {
  std::uint32_t seq = 0;
  std::uint8_t sender_type = 0;
  std::size_t data_len = 0;
};

/// Checks that `frame` is a well-formed discovery ACK (both CRCs, cmd 0x0000, type ACK).
AckError parse_discovery_ack(std::span<const std::uint8_t> frame, DiscoveryAck& out);

}  // namespace irbl::app::preflight::livox
