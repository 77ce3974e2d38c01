#pragma once
// Livox MID-360 (SDK2 Ethernet protocol) constants. Every number here comes from the fact sheet
// ../shared/specs/lidar-and-can-protocols.md, section A (subsection given per constant).
#include <cstddef>
#include <cstdint>

namespace irbl::hal::livox {

// --- A1: ports ------------------------------------------------------------------------------------
inline constexpr std::uint16_t kDiscoveryPort = 56000;       ///< A1: LiDAR listens for discovery
inline constexpr std::uint16_t kDiscoveryHostPort = 56001;   ///< A1: SDK2 kDetectionListenPort, defined but unused (SDK2 sends and listens on 56000)
inline constexpr std::uint16_t kLidarCmdPort = 56100;        ///< A1: control, LiDAR side
inline constexpr std::uint16_t kHostCmdPort = 56101;         ///< A1: control, host side
inline constexpr std::uint16_t kLidarPointPort = 56300;      ///< A1: point cloud, LiDAR side
inline constexpr std::uint16_t kHostPointPort = 56301;       ///< A1: point cloud, host side
inline constexpr std::uint16_t kLidarImuPort = 56400;        ///< A1: IMU, LiDAR side
inline constexpr std::uint16_t kHostImuPort = 56401;         ///< A1: IMU, host side

// --- A2: point / IMU packet header (little-endian, packed) ----------------------------------------
inline constexpr std::uint8_t kPacketVersion = 0;            ///< A2: "currently 0"
inline constexpr std::size_t kHeaderSize = 36;               ///< A2: header = 36 bytes
inline constexpr std::size_t kOffVersion = 0;                ///< A2 offsets
inline constexpr std::size_t kOffLength = 1;
inline constexpr std::size_t kOffTimeInterval = 3;           ///< unit 0.1 us
inline constexpr std::size_t kOffDotNum = 5;
inline constexpr std::size_t kOffUdpCnt = 7;
inline constexpr std::size_t kOffFrameCnt = 9;
inline constexpr std::size_t kOffDataType = 10;
inline constexpr std::size_t kOffTimeType = 11;
inline constexpr std::size_t kOffReserved = 12;              ///< 12 bytes reserved
inline constexpr std::size_t kOffCrc32 = 24;                 ///< CRC-32 over timestamp + data
inline constexpr std::size_t kOffTimestamp = 28;             ///< uint64 ns of the first point
inline constexpr std::int64_t kTimeIntervalUnitNs = 100;     ///< A2: time_interval unit 0.1 us

/// A2/A3 data_type values; 0x11 is dual return (A3 "double echo", Livox-SDK2 kLivoxLidarDoubleEchoData).
enum class DataType : std::uint8_t { kImu = 0, kCartesianHigh = 1, kCartesianLow = 2, kSpherical = 3, kDualReturn = 0x11 };

// --- A3: point formats ----------------------------------------------------------------------------
inline constexpr std::size_t kImuRecordSize = 24;            ///< A3: 6 x float32
inline constexpr std::size_t kCartesianHighSize = 14;        ///< A3: 3 x int32 mm + refl + tag
inline constexpr std::size_t kCartesianLowSize = 8;          ///< A3: 3 x int16 10 mm + refl + tag
inline constexpr std::size_t kSphericalSize = 10;            ///< A3: u32 mm, u16, u16 0.01 deg, refl, tag
inline constexpr std::size_t kPointsPerPacket = 96;          ///< A3: N = 96
/// A3 0x11 (LivoxLidarDoubleEchoRawPoint): per shot two {x, y, z int32 mm, refl, tag} returns.
inline constexpr std::size_t kDualReturnSize = 28;
/// Dual-return shots taken per packet: their 96 returns fill one ParsedPacket, and 48 shots make
/// the largest packet of the single-return types (36 + 48 * 28 = 1380 bytes). A3 gives no N for 0x11.
inline constexpr std::size_t kDualReturnShotsPerPacket = kPointsPerPacket / 2;
/// Largest valid datagram: 36 + 96 * 14 = 1380 bytes (A2 "Derived").
inline constexpr std::size_t kMaxPacketSize = kHeaderSize + kPointsPerPacket * kCartesianHighSize;
inline constexpr std::size_t kImuPacketSize = kHeaderSize + kImuRecordSize;  ///< A2 "Derived": 60

/// Bytes per point (per shot for 0x11) of a data type, 0 for an unknown type (A3 table).
constexpr std::size_t point_size(std::uint8_t data_type) {
  switch (data_type) {
    case 0: return kImuRecordSize;
    case 1: return kCartesianHighSize;
    case 2: return kCartesianLowSize;
    case 3: return kSphericalSize;
    case 0x11: return kDualReturnSize;
    default: return 0;
  }
}

/// Standard gravity: A3 gives accelerations "in g"; the HAL wants m/s^2 (CGPM 1901 value).
inline constexpr double kStandardGravity = 9.80665;

// --- A2c: control command frame ------------------------------------------------------------------
inline constexpr std::uint8_t kCmdSof = 0xAA;                ///< A2c: sof
inline constexpr std::size_t kCmdHeaderSize = 24;            ///< A2c: data starts at offset 24
inline constexpr std::size_t kCmdMaxLength = 1400;           ///< A2c: "max 1400"
inline constexpr std::uint16_t kCmdDiscovery = 0x0000;       ///< A2c cmd_id
inline constexpr std::uint16_t kCmdParamConfig = 0x0100;     ///< A2c cmd_id
inline constexpr std::uint16_t kCmdQuery = 0x0101;           ///< A2c cmd_id
inline constexpr std::uint8_t kCmdTypeReq = 0;               ///< A2c cmd_type
inline constexpr std::uint8_t kCmdTypeAck = 1;
inline constexpr std::uint8_t kSenderHost = 0;               ///< A2c sender_type
inline constexpr std::uint8_t kSenderLidar = 1;

// Parameter keys of cmd 0x0100. NOT in the fact sheet's tables (A3 names only 0x0001 pattern_mode
// and 0x001C imu_data_en): taken from Livox-SDK2 include/livox_lidar_def.h (enum ParamKeyName)
// and the SDK samples that decode 0x0006/0x0007 as {ip[4], host_port u16, lidar_port u16}.
inline constexpr std::uint16_t kKeyPointHostIpCfg = 0x0006;  ///< kKeyLidarPointDataHostIpCfg
inline constexpr std::uint16_t kKeyImuHostIpCfg = 0x0007;    ///< kKeyLidarImuHostIpCfg
inline constexpr std::uint16_t kKeyWorkMode = 0x001A;        ///< kKeyWorkMode (SDK)
inline constexpr std::uint16_t kKeyImuDataEn = 0x001C;       ///< A3: key 0x001C imu_data_en
inline constexpr std::uint8_t kWorkModeSampling = 0x01;      ///< A3: work state 0x01 SAMPLING

}  // namespace irbl::hal::livox
