#pragma once
// MID-360 point/IMU datagram parser (fact sheet A2, A3): a pure function on a byte span that
// validates the header and converts the payload, plus a small stateful PacketDecoder that adds
// the per-stream udp_cnt sequence check and counts every reject reason. No allocation, no I/O.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/livox/packet.hpp"

namespace irbl::hal::livox {

enum class ParseStatus : std::uint8_t {
  kOk = 0,
  kBadLength,     ///< shorter than the header, or `length` != datagram size (truncated/oversized)
  kBadVersion,    ///< version != 0 (A2)
  kUnknownType,   ///< data_type not 0..3 or 0x11 (A2/A3)
  kBadDotNum,     ///< dot_num does not match data_type and length (A3: N <= 96, IMU 1; 0x11: N <= 48 shots)
  kBadCrc,        ///< CRC-32 over timestamp + data does not match (A2)
  kOutOfOrder,    ///< udp_cnt went backwards or repeated (PacketDecoder only)
  kBadTimestamp,  ///< timestamp >= kMaxTimestampNs: no clock (the per-point and frame times would overflow)
};

/// Largest packet timestamp taken (2^62 ns, 146 years; A2's field is a uint64 of ns). Above it the
/// per-point times and the assembler's window arithmetic would overflow int64, so such a packet
/// (a corrupted field where the CRC is not checked, or a sensor's clock gone wrong) is rejected.
inline constexpr std::uint64_t kMaxTimestampNs = std::uint64_t{1} << 62;
const char* to_string(ParseStatus s);

/// CRC-32 policy, per sensor: the SDK never checks it and firmware may leave it 0 (A2 note).
enum class CrcMode : std::uint8_t {
  kRequire = 0,  ///< every packet must carry a matching CRC
  kAllowZero,    ///< a zero field is accepted and counted (zero_crc); a non-zero one must match
  kIgnore,       ///< not checked
};

/// Parses one UDP payload. On kOk `out` holds the header and the converted points / IMU record.
/// Point i gets t = timestamp + i * time_interval * 100 ns / dot_num (A2: equally spaced). A
/// dual-return shot i gives two points, first then second return, both at shot i's time.
[[nodiscard]] ParseStatus parse_packet(std::span<const std::uint8_t> datagram, CrcMode crc, ParsedPacket& out);

/// Header fields only (no length/CRC validation beyond the 36 bytes being present).
[[nodiscard]] bool read_header(std::span<const std::uint8_t> datagram, PacketHeader& out);

struct ParserCounters {
  std::uint64_t datagrams = 0;
  std::uint64_t accepted = 0;
  std::uint64_t points = 0;        ///< points in accepted packets (both returns of a dual-return shot)
  std::uint64_t imu_records = 0;
  std::uint64_t bad_length = 0;
  std::uint64_t bad_version = 0;
  std::uint64_t unknown_type = 0;
  std::uint64_t bad_dot_num = 0;
  std::uint64_t bad_crc = 0;
  std::uint64_t bad_timestamp = 0;  ///< rejected: timestamp >= kMaxTimestampNs
  std::uint64_t zero_crc = 0;      ///< accepted with a zero CRC field (CrcMode::kAllowZero)
  std::uint64_t out_of_order = 0;  ///< rejected: udp_cnt behind or equal to the last one, and not newer
  std::uint64_t gaps = 0;          ///< accepted after packets were missed (udp_cnt jumped)
  /// Packets never seen: the forward jumps, and the first packets of a frame whose udp_cnt 0 was
  /// missed (the lost end of the frame before cannot be counted from udp_cnt: a lower bound).
  std::uint64_t lost_packets = 0;
  std::uint64_t restarts = 0;      ///< udp_cnt back to 0 or below the last (A2: "reset to 0 at start of a frame")
  [[nodiscard]] std::uint64_t rejected() const {
    return bad_length + bad_version + unknown_type + bad_dot_num + bad_crc + bad_timestamp + out_of_order;
  }
};

/// parse_packet + udp_cnt tracking (separately for the point and the IMU stream) + counters.
/// A jump forward is a gap (the packet is kept, the missing ones counted); back to 0, or back
/// with a newer timestamp, is a new frame (kept); any other step back or a repeat is out of
/// order (rejected: duplicates and stale packets never reach a frame).
class PacketDecoder {
 public:
  explicit PacketDecoder(CrcMode crc = CrcMode::kAllowZero) : crc_(crc) {}
  [[nodiscard]] ParseStatus decode(std::span<const std::uint8_t> datagram, ParsedPacket& out);
  [[nodiscard]] const ParserCounters& counters() const { return counters_; }
  [[nodiscard]] CrcMode crc_mode() const { return crc_; }
  void reset_sequence() { seq_[0].seen = seq_[1].seen = false; }

 private:
  struct Sequence {
    bool seen = false;
    std::uint16_t last = 0;
    std::uint64_t last_ts = 0;  ///< timestamp of the last accepted packet
  };
  static constexpr std::uint64_t kClockRestartNs = 1'000'000'000;  ///< as the assembler's time reset
  CrcMode crc_;
  ParserCounters counters_{};
  Sequence seq_[2]{};  // [0] points, [1] IMU
};

}  // namespace irbl::hal::livox
