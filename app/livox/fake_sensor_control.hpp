#pragma once
// The fake MID-360's control port as a pure state machine: each received frame (discovery 0x0000,
// parameter configuration 0x0100, parameter inquire 0x0101, reboot 0x0200) gives the ACK frame the
// sensor sends back, and push() gives its 0x0102 information push. No sockets and no clock (the
// caller passes the sensor's local time), so the socket loop of fake_sensor.cpp and the tests drive
// it alike. Frame and key layouts: docs/protocols.md, "The control exchange as Livox-SDK2 performs it".
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbl/hal/livox/protocol.hpp"

namespace irbl::app {

/// Keys of the MID-360 key/value list the fake knows (Livox MID-360 protocol, "key_value_list").
namespace key {
inline constexpr std::uint16_t kPclDataType = 0x0000, kPatternMode = 0x0001, kLidarIpCfg = 0x0004,
                               kStateInfoHostIpCfg = 0x0005, kPointHostIpCfg = 0x0006, kImuHostIpCfg = 0x0007,
                               kInstallAttitude = 0x0012, kFovCfg0 = 0x0015, kFovCfg1 = 0x0016, kFovCfgEn = 0x0017,
                               kDetectMode = 0x0018, kFuncIoCfg = 0x0019, kWorkTgtMode = 0x001A, kImuDataEn = 0x001C,
                               kEscMode = 0x0021, kSn = 0x8000, kProductInfo = 0x8001, kVersionApp = 0x8002,
                               kVersionLoader = 0x8003, kVersionHardware = 0x8004, kMac = 0x8005,
                               kCurWorkState = 0x8006, kCoreTemp = 0x8007, kPowerUpCnt = 0x8008,
                               kLocalTimeNow = 0x8009, kLastSyncTime = 0x800A, kTimeOffset = 0x800B,
                               kTimeSyncType = 0x800C, kLidarDiagStatus = 0x800E, kFwType = 0x8010, kHmsCode = 0x8011;
}  // namespace key

/// ACK return codes (MID-360 protocol, "Return Code Description").
namespace ret {
inline constexpr std::uint8_t kSuccess = 0x00, kFailure = 0x01, kOutOfRange = 0x03, kParamNotSupport = 0x20,
                              kParamReadOnly = 0x22, kParamInvalidLen = 0x23, kParamKeyNumErr = 0x24;
}  // namespace ret

/// pcl_data_type values: 1-3 per the MID-360 protocol, 0x11 dual return as Livox-SDK2 sets it.
inline constexpr std::uint8_t kPclDualReturn = 0x11;
/// Working states (MID-360 protocol, "LiDAR Working Status") a host may ask for with key 0x001A.
inline constexpr std::uint8_t kStateSampling = 0x01, kStateIdle = 0x02, kStateReady = 0x09;
/// Key 0x8010: 1 = application firmware (0 = loader; Livox-SDK2 configures only the former).
inline constexpr std::uint8_t kFwTypeApplication = 1;

/// Keys 0x0005/0x0006/0x0007: where the sensor sends pushes / points / IMU (ip[4] then two u16).
struct HostIpCfg {
  std::uint32_t ip = 0;  ///< host order
  std::uint16_t host_port = 0, lidar_port = 0;
};

/// What the sensor is (read-only keys and the discovery ACK).
struct FakeSensorIdentity {
  std::array<char, 16> sn{'I', 'R', 'B', 'L', 'F', 'A', 'K', 'E', '0', '0', '0', '0', '0', '1'};  ///< NUL padded
  std::uint32_t ip = 0;                          ///< host order; the discovery ACK's lidar_ip
  std::uint32_t netmask = 0xFFFFFF00, gateway = 0;
  std::uint16_t cmd_port = hal::livox::kLidarCmdPort;  ///< the discovery ACK's cmd_port
  std::array<std::uint8_t, 6> mac{0x02, 0x00, 0x49, 0x52, 0x42, 0x4C};  // locally administered
  std::array<std::uint8_t, 4> version_app{1, 0, 0, 0}, version_loader{1, 0, 0, 0}, version_hardware{1, 0, 0, 0};
};

/// What 0x0100 writes and 0x0101 / 0x0102 report.
struct FakeSensorParams {
  std::uint8_t pcl_data_type = 1, pattern_mode = 0;
  HostIpCfg push{0, 56201, 56200}, point{0, hal::livox::kHostPointPort, hal::livox::kLidarPointPort},
      imu{0, hal::livox::kHostImuPort, hal::livox::kLidarImuPort};
  std::array<std::uint8_t, 24> install_attitude{};
  std::array<std::uint8_t, 20> fov_cfg0{}, fov_cfg1{};
  std::uint8_t fov_cfg_en = 0, detect_mode = 0;
  std::array<std::uint8_t, 4> func_io_cfg{};
  std::uint8_t work_tgt_mode = kStateIdle, imu_data_en = 1, esc_mode = 0;
  std::uint8_t cur_work_state = kStateIdle;  ///< follows work_tgt_mode at once (no motor start-up)
};

struct FakeControlCounters {
  std::uint64_t discovery = 0, param_config = 0, query = 0, other = 0, refused = 0, bad_frames = 0, pushes = 0;
};

class FakeSensorControl {
 public:
  explicit FakeSensorControl(const FakeSensorIdentity& id = {}, const FakeSensorParams& initial = {});

  /// The ACK to one received datagram, written into `reply`; 0 = no reply (not a valid host REQ,
  /// or `reply` too small). `now_ns` is the sensor's local time (key 0x8009).
  std::size_t handle(std::span<const std::uint8_t> request, std::uint64_t now_ns, std::span<std::uint8_t> reply);
  /// The next 0x0102 push (REQ from the sensor, its own sequence number): every key it knows.
  std::size_t push(std::uint64_t now_ns, std::span<std::uint8_t> out);

  /// The value of a known key (0 when unknown or `out` is too small).
  std::size_t value_of(std::uint16_t k, std::uint64_t now_ns, std::span<std::uint8_t> out) const;
  [[nodiscard]] const FakeSensorParams& params() const { return params_; }
  [[nodiscard]] const FakeSensorIdentity& identity() const { return id_; }
  [[nodiscard]] const FakeControlCounters& counters() const { return counters_; }
  void set_ip(std::uint32_t ip) { id_.ip = ip; }  ///< when bound to the wildcard address
  void set_streaming(bool on);                    ///< as if key 0x001A had been set to sampling / idle

 private:
  std::size_t param_config(std::span<const std::uint8_t> body, std::uint8_t* ack);
  std::size_t query(std::span<const std::uint8_t> body, std::uint64_t now_ns, std::span<std::uint8_t> ack) const;
  [[nodiscard]] std::uint8_t check(std::uint16_t k, std::span<const std::uint8_t> v) const;
  void apply(std::uint16_t k, std::span<const std::uint8_t> v);

  FakeSensorIdentity id_;
  FakeSensorParams params_;
  FakeControlCounters counters_;
  std::uint32_t push_seq_ = 0;
  std::uint32_t powerup_cnt_ = 1;
};

}  // namespace irbl::app
