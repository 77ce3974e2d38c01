#pragma once
// External odometry message: what a LiDAR-inertial odometry process (Point-LIO on the
// real robots) sends to irbl-flight over UDP, one datagram per estimate. Our own format, defined
// here; all fields little-endian, no padding, 172 bytes:
//
//   off size type        field
//     0    4 u32         magic 0x4F425249 ("IRBO" on the wire)
//     4    1 u8          version = 1
//     5    1 u8          flags: bit 0 = covariance valid, bit 1 = signed; other bits must be 0
//     6    2 u16         length = 172, or 196 when signed (whole datagram)
//     8    4 u32         sequence, +1 per message (wraps)
//    12    8 i64         stamp_ns: time of the estimate, CLOCK_MONOTONIC of the flight computer
//                        (a remote sender must be clock-synchronised, e.g. PTP)
//    20   24 f64[3]      position, m, mission (world) frame
//    44   12 f32[3]      velocity, m/s, world frame
//    56   16 f32[4]      attitude quaternion w, x, y, z, body to world, unit norm
//    72   12 f32[3]      angular rate, rad/s, body frame
//    84   84 f32[21]     pose covariance (x, y, z, roll, pitch, yaw), upper triangle row by row
//   168    4 u32         CRC-32 (IEEE 802.3 / zlib: reflected 0x04C11DB7, init and xorout
//                        0xFFFFFFFF) of bytes 0..167
//
// A signed message (flag bit 1, length 196) appends, as MAVLink 2 signing does:
//   172    8 u64         counter: strictly increasing per key (the receiver refuses replays)
//   180   16 u8[16]      tag: HMAC-SHA256 of bytes 0..179 under the shared key, first 16 bytes
// The MAC itself is in odometry_auth.hpp (libsodium); this file only frames it. An unsigned
// message is the version-1 datagram unchanged, so old senders still decode.
//
// Pure functions on byte spans: no OS headers, no allocation (tests label "core").
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbl::hal::odometry_udp {

inline constexpr std::uint32_t kMagic = 0x4F425249u;
inline constexpr std::uint8_t kVersion = 1;
inline constexpr std::size_t kMessageSize = 172;
inline constexpr std::size_t kCrcOffset = 168;
inline constexpr std::uint8_t kFlagCovariance = 0x01;
inline constexpr std::uint8_t kFlagSigned = 0x02;
inline constexpr std::size_t kHeaderSize = 8;
inline constexpr std::size_t kCounterOffset = 172;
inline constexpr std::size_t kTagOffset = 180;  ///< the MAC covers bytes [0, kTagOffset)
inline constexpr std::size_t kTagSize = 16;
inline constexpr std::size_t kSignedMessageSize = 196;

struct OdometryMessage {
  std::uint32_t sequence = 0;
  std::int64_t stamp_ns = 0;
  std::array<double, 3> position{};
  std::array<float, 3> velocity{};
  std::array<float, 4> attitude{1.0f, 0.0f, 0.0f, 0.0f};  ///< w, x, y, z
  std::array<float, 3> angular_rate{};
  std::array<float, 21> covariance{};
  bool covariance_valid = false;
};

enum class DecodeError : std::uint8_t {
  kOk = 0,
  kTruncated,       ///< shorter than the header or than its length field
  kBadMagic,
  kBadVersion,
  kBadLength,       ///< length field is not 172 (196 signed), or the datagram is longer than it says
  kBadFlags,        ///< reserved flag bits set
  kBadCrc,
  kNotFinite,       ///< NaN or infinity in any number
  kBadQuaternion,   ///< norm not within 1 +- 1e-3
  kBadCovariance,   ///< a variance (diagonal) is negative
};
const char* to_string(DecodeError e);

/// CRC-32 IEEE (check value of "123456789": 0xCBF43926).
std::uint32_t crc32(std::span<const std::uint8_t> data);

/// How a decoded datagram was framed.
struct Framing {
  bool is_signed = false;
  std::uint64_t counter = 0;  ///< signed only (not verified here: see OdometryAuthenticator)
};

/// Writes the 172-byte datagram. Does not validate (the sender tool writes bad ones on purpose).
void encode(const OdometryMessage& m, std::span<std::uint8_t, kMessageSize> out);
/// Writes the 196-byte signed layout with `counter` and a zero tag: seal() adds the tag.
void encode_unsealed(const OdometryMessage& m, std::uint64_t counter, std::span<std::uint8_t, kSignedMessageSize> out);
/// Decodes and validates one datagram (the whole UDP payload), unsigned or signed. The tag of a
/// signed one is not checked here.
DecodeError decode(std::span<const std::uint8_t> datagram, OdometryMessage& out, Framing* framing = nullptr);

}  // namespace irbl::hal::odometry_udp
