#pragma once
// Decoded MID-360 point/IMU packets (fact sheet A2, A3) and the raw on-wire point records the
// encoder takes. Plain data, fixed size: a ParsedPacket holds at most one packet's 96 points (or
// 48 dual-return shots, two returns each).
#include <array>
#include <cstdint>

#include "irbl/hal/livox/protocol.hpp"

namespace irbl::hal::livox {

/// The 36-byte header, field by field (A2).
struct PacketHeader {
  std::uint8_t version = 0;
  std::uint16_t length = 0;
  std::uint16_t time_interval = 0;  ///< 0.1 us units
  std::uint16_t dot_num = 0;
  std::uint16_t udp_cnt = 0;
  std::uint8_t frame_cnt = 0;
  std::uint8_t data_type = 0;
  std::uint8_t time_type = 0;
  std::uint32_t crc32 = 0;
  std::uint64_t timestamp_ns = 0;
};

/// One return in the sensor frame, metres, with its own sensor-clock time.
struct Point {
  float x = 0, y = 0, z = 0;
  std::uint8_t reflectivity = 0;
  std::uint8_t tag = 0;
  std::int64_t t_ns = 0;
};

/// IMU record in SI units: gyro rad/s (A3: already rad/s), accel m/s^2 (A3: sent in g).
struct ImuRecord {
  std::int64_t t_ns = 0;
  std::array<float, 3> gyro{};
  std::array<float, 3> accel{};
};

/// What the CRC check did with this packet.
enum class CrcOutcome : std::uint8_t { kVerified = 0, kZeroAccepted, kNotChecked };

struct ParsedPacket {
  PacketHeader header;
  CrcOutcome crc = CrcOutcome::kNotChecked;
  std::uint16_t count = 0;  ///< points in `points` (0 for IMU packets; 2 x dot_num for dual return)
  std::array<Point, kPointsPerPacket> points{};
  ImuRecord imu{};          ///< valid when header.data_type == 0
  [[nodiscard]] bool is_imu() const { return header.data_type == static_cast<std::uint8_t>(DataType::kImu); }
};

// --- raw on-wire records (A3), what the encoder writes -----------------------------------------
struct CartesianHighRaw {  ///< data_type 1: mm
  std::int32_t x = 0, y = 0, z = 0;
  std::uint8_t reflectivity = 0, tag = 0;
};
struct CartesianLowRaw {  ///< data_type 2: 10 mm
  std::int16_t x = 0, y = 0, z = 0;
  std::uint8_t reflectivity = 0, tag = 0;
};
struct SphericalRaw {  ///< data_type 3: depth mm, theta zenith / phi azimuth in 0.01 deg
  std::uint32_t depth = 0;
  std::uint16_t theta = 0, phi = 0;
  std::uint8_t reflectivity = 0, tag = 0;
};
struct DualReturnRaw {  ///< data_type 0x11: the shot's two returns, each laid out as type 1
  CartesianHighRaw first, second;
};
struct ImuRaw {  ///< data_type 0: gyro rad/s, accel g
  std::array<float, 3> gyro{};
  std::array<float, 3> accel_g{};
};

}  // namespace irbl::hal::livox
