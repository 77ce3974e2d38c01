#pragma once
// MID-360 point/IMU datagram encoder, the inverse of parse_packet (fact sheet A2, A3). Used by
// the capture synthesiser and the fake sensor. Pure, allocation-free: writes into a caller span.
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/livox/packet.hpp"

namespace irbl::hal::livox {

/// Header fields the caller chooses; version, length, dot_num, data_type and crc32 are derived.
struct EncodeHeader {
  std::uint16_t time_interval = 0;  ///< 0.1 us units (A2)
  std::uint16_t udp_cnt = 0;
  std::uint8_t frame_cnt = 0;
  std::uint8_t time_type = 0;       ///< A2: 0 no sync, 1 PTP, 2 GPS
  std::uint64_t timestamp_ns = 0;
  bool write_crc = true;            ///< false leaves crc32 = 0 (firmware that does not fill it)
};

/// Each returns the datagram size written, or 0 when `out` is too small or there are 0 or more
/// than 96 points (A3).
std::size_t encode_cartesian_high(const EncodeHeader& h, std::span<const CartesianHighRaw> pts, std::span<std::uint8_t> out);
std::size_t encode_cartesian_low(const EncodeHeader& h, std::span<const CartesianLowRaw> pts, std::span<std::uint8_t> out);
std::size_t encode_spherical(const EncodeHeader& h, std::span<const SphericalRaw> pts, std::span<std::uint8_t> out);
std::size_t encode_imu(const EncodeHeader& h, const ImuRaw& imu, std::span<std::uint8_t> out);
/// Dual return (0x11): 1 to 48 shots (kDualReturnShotsPerPacket), else 0.
std::size_t encode_dual_return(const EncodeHeader& h, std::span<const DualReturnRaw> shots, std::span<std::uint8_t> out);

/// Metres to the type-1 record (round to the nearest mm, saturating at the int32 range).
CartesianHighRaw to_cartesian_high(double x, double y, double z, std::uint8_t reflectivity, std::uint8_t tag);

}  // namespace irbl::hal::livox
