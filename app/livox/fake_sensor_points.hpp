#pragma once
// The fake MID-360's point stream in the data type the host configured (key 0x0000): a capture's
// Cartesian 32-bit packet (data type 1, 96 points) is sent as is, as data type 2 (cm) or 3
// (spherical), or as dual-return packets (data type 0x11, Livox-SDK2's LivoxLidarDoubleEchoRawPoint:
// two {x, y, z int32 mm, reflectivity, tag} per shot). A dual-return packet holds 48 shots, so
// one capture packet becomes two of 1380 bytes (the single-return size, within one Ethernet
// frame); the capture has one return per shot, so both returns carry it. Pure.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/livox/protocol.hpp"

namespace irbl::app {

inline constexpr std::size_t kDualReturnSize = 28;          ///< LivoxLidarDoubleEchoRawPoint
inline constexpr std::size_t kDualReturnPerPacket = 48;     ///< 36 + 48 * 28 = 1380 bytes

struct StreamPackets {
  std::array<std::array<std::uint8_t, hal::livox::kMaxPacketSize>, 2> buf{};
  std::array<std::size_t, 2> len{};
  int count = 0;
};

/// Re-encodes one point packet of data type 1 as `pcl_data_type` (1, 2, 3 or 0x11) into `out`.
/// Returns out.count (0: not a valid type-1 packet, or an unknown pcl_data_type). The header's
/// time, udp_cnt (doubled for dual return: 2k, 2k + 1), frame_cnt and time_type carry over; a
/// zero CRC field stays zero.
int reencode_points(std::span<const std::uint8_t> packet, std::uint8_t pcl_data_type, StreamPackets& out);

}  // namespace irbl::app
