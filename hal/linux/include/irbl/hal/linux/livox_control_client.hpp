#pragma once
// MID-360 control client: discovery to port 56000 as Livox-SDK2 does it (from the host address's
// port 56000, repeated every second until a sensor answers or the timeout), then the parameter
// commands (cmd 0x0100) that set the host address/ports of the point and IMU streams and start
// sampling. Control frames per fact sheet A2c (hal/livox/control_frame.hpp). Init-time only
// (blocking with a timeout); every failure is a typed ControlError, never a hang.
#include <array>
#include <cstdint>
#include <string>

#include "irbl/hal/livox/protocol.hpp"

namespace irbl::hal::linux_backend {

enum class ControlError : std::uint8_t {
  kOk = 0,
  kSocket,    ///< socket/bind/send failed (errno text in the message)
  kNoAnswer,  ///< nothing valid came back before the timeout: sensor off, wrong address or subnet
  kBadReply,  ///< answers came, none a valid ACK of our request (counted in bad_replies)
  kRefused,   ///< the sensor acknowledged with a non-zero return code
};
const char* to_string(ControlError e);

/// A discovery ACK: its source address, and its DetectionData {ret_code u8, dev_type u8, sn[16],
/// lidar_ip[4], cmd_port u16} (Livox-SDK2 sdk_core/comm/define.h).
struct DiscoveredSensor {
  std::uint32_t ip = 0;        ///< source address of the discovery ACK (host order)
  std::uint8_t ret_code = 0xFF;
  std::uint8_t dev_type = 0;   ///< 9 = MID-360
  std::string sn;              ///< serial number (up to the first NUL)
  std::uint32_t lidar_ip = 0;  ///< the address the sensor reports (host order)
  std::uint16_t cmd_port = 0;  ///< the command port it reports (SDK2 sends its configuration there)
  int requests = 0;            ///< discovery requests sent before it answered
  int waited_ms = 0;           ///< from the first request to the ACK
};

struct ControlPorts {             ///< fact sheet A1 defaults; tests move them
  std::uint16_t discovery = 56000;       ///< LiDAR side
  std::uint16_t discovery_host = 56000;  ///< host side: SDK2 sends and listens on kDetectionPort
  std::uint16_t lidar_cmd = 56100;
  std::uint16_t host_cmd = 56101;
};

class LivoxControlClient {
 public:
  LivoxControlClient() = default;
  ~LivoxControlClient();
  LivoxControlClient(const LivoxControlClient&) = delete;
  LivoxControlClient& operator=(const LivoxControlClient&) = delete;

  /// Binds the host command and discovery sockets on host_ip (host order, 0 = any) and, when
  /// `interface` is given, to that interface (SO_BINDTODEVICE, needs CAP_NET_RAW); plus a socket
  /// on 255.255.255.255 for broadcast ACKs. No route is needed: a limited broadcast from a bound
  /// address leaves on that address's interface. A second open() closes the first one's sockets.
  ControlError open(std::uint32_t host_ip, const ControlPorts& ports, std::string* message,
                    const std::string& interface = {});
  void close();
  /// Sends discovery to `target` (255.255.255.255 or a subnet broadcast, or a unicast address)
  /// every `resend_ms` until a LiDAR answers (from `expect_ip` when not 0; others are counted in
  /// other_sensors()) or `timeout_ms` passes. A send that fails (interface down) is retried at
  /// the next period; kSocket only when none went out.
  ControlError discover(std::uint32_t target, int timeout_ms, DiscoveredSensor& out, std::string* message,
                        std::uint32_t expect_ip = 0, int resend_ms = 1000);
  /// Keys 0x0006 / 0x0007: where the sensor sends points and IMU (host ports), and from which of
  /// its ports (the receiver accepts only those).
  ControlError set_host(std::uint32_t sensor_ip, std::uint32_t host_ip, std::uint16_t point_port, std::uint16_t imu_port,
                        int timeout_ms, std::string* message, std::uint16_t lidar_point_port = livox::kLidarPointPort,
                        std::uint16_t lidar_imu_port = livox::kLidarImuPort);
  /// Key 0x001A (work mode) = 0x01 sampling.
  ControlError start_sampling(std::uint32_t sensor_ip, int timeout_ms, std::string* message);
  [[nodiscard]] std::uint64_t bad_replies() const { return bad_replies_; }
  /// Replies from the sensor's address but not from its command port (dropped, as SDK2 does).
  [[nodiscard]] std::uint64_t wrong_port_replies() const { return wrong_port_replies_; }
  /// Command replies from another address than the sensor's (dropped).
  [[nodiscard]] std::uint64_t foreign_replies() const { return foreign_replies_; }
  /// Discovery ACKs from a sensor other than the one asked for.
  [[nodiscard]] std::uint64_t other_sensors() const { return other_sensors_; }
  /// The first distinct addresses of those sensors (host order; 0 = unused slot).
  [[nodiscard]] const std::array<std::uint32_t, 4>& other_sensor_ips() const { return other_ips_; }

 private:
  ControlError request(std::uint32_t sensor_ip, std::uint16_t cmd_id, const std::uint8_t* data, std::size_t len,
                       int timeout_ms, std::string* message);
  int fd_cmd_ = -1, fd_disc_ = -1, fd_bcast_ = -1;
  ControlPorts ports_{};
  std::uint32_t seq_ = 1;
  std::uint64_t bad_replies_ = 0;
  std::uint64_t wrong_port_replies_ = 0;
  std::uint64_t other_sensors_ = 0;
  std::uint64_t foreign_replies_ = 0;
  std::array<std::uint32_t, 4> other_ips_{};
};

}  // namespace irbl::hal::linux_backend
